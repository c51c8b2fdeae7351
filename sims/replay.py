"""``python sims/replay.py ...``: pool trials replayed on a model, as ``uvms replay ...``."""

from __future__ import annotations

import sys
from collections.abc import Sequence

from uvms_pin.cli import main as uvms_main


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``uvms replay`` with these arguments (default: the script's)."""
    return uvms_main(["replay", *(sys.argv[1:] if argv is None else argv)])


if __name__ == "__main__":
    sys.exit(main())
