"""The progress bar of a simulate loop: simulated seconds on stderr (tqdm)."""

from __future__ import annotations

from tqdm import tqdm

__all__ = ["progress_bar"]


def progress_bar(duration: float, show: bool) -> tqdm:
    """A bar from 0 to ``duration`` [s], hidden unless ``show``; a context manager."""
    return tqdm(total=duration, unit="s", desc="simulate", disable=not show, leave=False,
                bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s [{elapsed}<{remaining}]")
