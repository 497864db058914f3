"""``cablerobot reproduce caroca --out DIR``: the CAROCA study (Picard et al. 2018) end to end."""

from __future__ import annotations

import sys
from typing import Any

import click

from cablerobot.parallel.study import RunSpec, reproduce, study_runs


@click.command("caroca")
@click.option(
    "--out",
    "out",
    type=click.Path(file_okay=False),
    required=True,
    help="Output folder for report.html and metrics.json (written whole or not at all).",
)
@click.option(
    "--duration",
    type=click.FloatRange(min=1.0),
    default=None,
    help="Shorten every run to this many seconds (a quick check; default the full scenarios).",
)
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=None,
    help="Processes to run the simulations in (default: 2, or the number of CPUs if fewer).",
)
def command(out: str, duration: float | None, workers: int | None) -> None:
    """Reproduce Picard et al. (ASME IDETC 2018): PD, PDFF, PDFFRT, PDFF+ with 366, 488 and
    615 kg on the test trajectory, the rotation test and the sudden drop of M2; beyond the study,
    PDFFRT on a pulley-aware model and the plant's pulley-reference sensitivity (PDFFRT, 615 kg).

    Writes DIR/report.html (self-contained, figures embedded) and DIR/metrics.json.
    """
    runs = study_runs(duration)
    bar: Any
    with click.progressbar(
        length=len(runs), label="simulating the CAROCA study", file=sys.stderr
    ) as bar:

        def advance(_spec: RunSpec) -> None:
            bar.update(1)

        summary = reproduce(out, duration=duration, workers=workers, progress=advance)
    met = [t for t in summary["targets"] if t["met"] is True]
    missed = [t for t in summary["targets"] if t["met"] is False]
    click.echo(f"wrote {out}/report.html and {out}/metrics.json in {summary['wall_time_s']:.1f} s")
    click.echo(f"targets met: {len(met)}, not met: {len(missed)} (reasons in the report)")
    for t in missed:
        click.echo(f"  not met: {t['target']}: {t['value']} (target {t['goal']})")
