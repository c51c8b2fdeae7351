"""The commands' tables: columns as wide as their content, file text escaped."""

from __future__ import annotations

from collections.abc import Sequence

from uvms_pin._text import printable

__all__ = ["print_table"]


def print_table(header: Sequence[str] | None, rows: Sequence[Sequence[str]],
                right: Sequence[bool] = ()) -> None:
    """Print an indented table: each column as wide as its widest cell, two spaces apart.

    Args:
        header: Column titles, or None for a table without a title row.
        rows: The cells, one sequence per row, as many as ``header``.
        right: Per column, True to align it right (numbers); default left.
    """
    # names read from a file reach the terminal: bidirectional overrides and other
    # control characters are shown escaped (uvms_pin._text.printable)
    lines = ([] if header is None else [tuple(header)]) + [tuple(map(printable, r))
                                                           for r in rows]
    if not lines:
        return
    widths = [max(len(line[i]) for line in lines) for i in range(len(lines[0]))]
    for line in lines:
        cells = [f"{cell:>{w}}" if i < len(right) and right[i] else f"{cell:<{w}}"
                 for i, (cell, w) in enumerate(zip(line, widths))]
        print(("  " + "  ".join(cells)).rstrip())
