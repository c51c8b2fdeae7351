"""``python -m uvms_pin.benchmarks``: the benchmark suite, the same as ``uvms bench``."""

from __future__ import annotations

import sys
from collections.abc import Sequence


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``uvms bench`` with these arguments (same options, checks and exit codes)."""
    from uvms_pin.cli import main as uvms_main

    return uvms_main(["bench", *(argv if argv is not None else sys.argv[1:])])


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
