"""``cablerobot reproduce continuum --out DIR``: the continuum study (Bousbia et al. 2022)."""

from __future__ import annotations

import json
import sys

import click


@click.command("continuum")
@click.option(
    "--out",
    "out",
    default="results/continuum",
    show_default=True,
    help="Output folder for report.html and metrics.json.",
)
def command(out: str) -> None:
    """Bousbia et al., ICEE 2022: IKM/FKM check, constant curvature vs Cosserat, friction."""
    from cablerobot.continuum import reproduce

    with click.progressbar(
        length=reproduce.PROGRESS_TOTAL, label="continuum study", file=sys.stderr
    ) as bar:

        def advance(steps: int) -> None:
            bar.update(steps)

        metrics = reproduce.run(out, progress=advance)
    summary = {k: metrics[k] for k in ("ikm_fkm", "cc_vs_cosserat", "friction")}
    click.echo(json.dumps(summary, indent=2))
    click.echo(f"wrote {out}/report.html and {out}/metrics.json", err=True)
