"""The headline job run by ``make demo`` (``cablerobot demo``)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path


def run_demo(out: Path) -> Iterator[str]:
    """Run the reproductions, writing into ``out``; yields one progress line per finished part."""
    from cablerobot.parallel.lengths_demo import write_trajectory_lengths

    yield from write_trajectory_lengths(out / "caroca-lengths")
    yield from _continuum(out / "continuum")


def _continuum(out: Path) -> Iterator[str]:
    """The continuum study (Bousbia 2022): ``reproduce continuum`` into ``out``."""
    from cablerobot.continuum.reproduce import run

    m = run(out)
    yield (
        f"continuum study: CC vs Cosserat {m['ikm_fkm']['position_max_mm']:.3g} mm, friction "
        f"moves the tip by up to {m['friction']['trajectory_max_difference_mm']:.0f} mm "
        f"(paper: 0.4 mm, 150 mm) → {out}/report.html, metrics.json"
    )
