"""A click option that takes a variable number of values: ``--lengths 3.1 3.2 … 3.8``.

click has no variadic options; this one takes every following token up to the next option of the
same command (so negative numbers such as ``-0.5`` are values, not options).
"""

from __future__ import annotations

import math
from typing import Any

import click
from click.parser import _OptionParser, _ParsingState


class VariadicOption(click.Option):
    """Option collecting one or more values; the callback receives a tuple of strings."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("type", click.UNPROCESSED)
        super().__init__(*args, **kwargs)

    def add_to_parser(self, parser: _OptionParser, ctx: click.Context) -> None:
        super().add_to_parser(parser, ctx)
        for name in self.opts:
            inner = parser._long_opt.get(name) or parser._short_opt.get(name)
            if inner is None:
                continue
            previous = inner.process

            def process(value: Any, state: _ParsingState, _prev: Any = previous) -> None:
                known = set(parser._long_opt) | set(parser._short_opt)
                values = [value]
                while state.rargs and state.rargs[0] not in known:
                    values.append(state.rargs.pop(0))
                _prev(tuple(values), state)

            inner.process = process  # type: ignore[method-assign]


def parse_floats(values: tuple[str, ...] | None, option: str) -> list[float]:
    """Convert the strings of a :class:`VariadicOption` to finite floats, naming the option on
    error."""
    out: list[float] = []
    for v in values or ():
        try:
            number = float(v)
        except ValueError as exc:
            raise click.BadParameter(f"{v!r} is not a number", param_hint=option) from exc
        if not math.isfinite(number):
            raise click.BadParameter(f"{v!r} is not a finite number", param_hint=option)
        out.append(number)
    return out
