"""Command-line value types with a range, for argparse: a value outside it is refused by argparse
itself ("argument --trials: 0 is not in [1, inf)"), so a script stops before anything starts.

Used by scripts/match.py, scripts/arena.py, the studies (scripts/eval_*.py) and
scripts/bench_yardstick.py; the unit of each flag is in its help text, the range here.
"""
import argparse
import math


class Bounded:
    """An int or float type accepting finite values in [minimum, maximum]."""

    def __init__(self, kind: type, minimum: float = -math.inf, maximum: float = math.inf):
        self.kind = kind
        self.minimum = minimum
        self.maximum = maximum
        self.__name__ = kind.__name__           # argparse names the type in its messages

    def range_text(self) -> str:
        low = '(-inf' if self.minimum == -math.inf else f'[{self.minimum:g}'
        high = 'inf)' if self.maximum == math.inf else f'{self.maximum:g}]'
        return f'{low}, {high}'

    def __call__(self, text: str):
        try:
            value = self.kind(text)
        except ValueError as error:
            raise argparse.ArgumentTypeError(f'{text!r} is not a{"n" if self.kind is int else ""}'
                                             f' {self.kind.__name__}') from error
        if not (math.isfinite(value) and self.minimum <= value <= self.maximum):
            raise argparse.ArgumentTypeError(f'{text} is not in {self.range_text()}')
        return value


def at_least(kind: type, minimum: float) -> Bounded:
    """kind values >= minimum (finite)."""
    return Bounded(kind, minimum)


def within(kind: type, minimum: float, maximum: float) -> Bounded:
    """kind values in [minimum, maximum]."""
    return Bounded(kind, minimum, maximum)
