"""The headline job run by ``make demo`` (``cablerobot demo``)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path


def run_demo(out: Path) -> Iterator[str]:
    """Run the reproductions, writing into ``out``; yields one progress line per finished part."""
    from cablerobot.parallel.lengths_demo import write_trajectory_lengths

    yield from write_trajectory_lengths(out / "caroca-lengths")
