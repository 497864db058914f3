"""``cablerobot demo --out DIR``: run every study reproduction into ``DIR/<study>``.

(Minimal version written on the continuum branch so that the CLI imports; the lead's version on
main supersedes it.)
"""

from __future__ import annotations

import click


@click.command()
@click.option("--out", "out", default="results", show_default=True, help="Output folder.")
@click.pass_context
def demo(ctx: click.Context, out: str) -> None:
    """Reproduce every study (``cablerobot reproduce STUDY --out DIR/STUDY``)."""
    from cablerobot.cli.reproduce import reproduce

    for name, command in sorted(reproduce.commands.items()):
        click.echo(f"== reproduce {name}", err=True)
        ctx.invoke(command, out=f"{out}/{name}")


def register(group: click.Group) -> None:
    """Add ``demo`` to the ``cablerobot`` group."""
    group.add_command(demo)
