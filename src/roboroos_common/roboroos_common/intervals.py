"""The mean of a sample and its 95 % confidence interval: Student's t, and a seeded percentile
bootstrap of any statistic (the mean by default, the median for the studies' efficiencies) that
assumes no normal distribution (no scipy).

The interval is mean ± t(0.975, n - 1) · s / √n, s the sample standard deviation. t comes from
the table of two-sided 95 % quantiles for 1..30 degrees of freedom and, beyond, from the
Cornish-Fisher expansion of t in the normal quantile z (Abramowitz & Stegun 26.7.5), which agrees
with the table to 1e-4 at 30 degrees of freedom and gets closer as they grow.

The bootstrap (Efron & Tibshirani, An Introduction to the Bootstrap, ch. 13) resamples the values
with replacement BOOTSTRAP_RESAMPLES times and takes the 2.5 % and 97.5 % quantiles of the
resamples' statistics; for two independent samples (one study on two engines) it resamples each
and takes the quantiles of the statistics' differences. Its only random source is
random.Random(seed).random(), whose sequence for a given integer seed Python guarantees across
versions, so the interval is a pure function of the values and the seed.
"""
import math
import random
import statistics
from collections.abc import Callable
from dataclasses import dataclass

T_975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
         2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
         2.060, 2.056, 2.052, 2.048, 2.045, 2.042)
Z_975 = 1.959963984540054   # the standard normal's 0.975 quantile
BOOTSTRAP_RESAMPLES = 2000  # Efron & Tibshirani ask for 1000 or more for a percentile interval


def t_quantile_975(dof: int) -> float:
    """Student's t 0.975 quantile for dof >= 1 degrees of freedom.

    Raises:
        ValueError: dof < 1.
    """
    if dof < 1:
        raise ValueError(f'degrees of freedom {dof} must be >= 1')
    if dof <= len(T_975):
        return T_975[dof - 1]
    z = Z_975
    return (z + (z ** 3 + z) / (4 * dof)
            + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * dof ** 2)
            + (3 * z ** 7 + 19 * z ** 5 + 17 * z ** 3 - 15 * z) / (384 * dof ** 3))


@dataclass(frozen=True)
class MeanInterval:
    """A sample's mean and the half width of its 95 % interval (None below two values)."""

    mean: float
    half_width: float | None
    count: int

    @property
    def low(self) -> float | None:
        return None if self.half_width is None else self.mean - self.half_width

    @property
    def high(self) -> float | None:
        return None if self.half_width is None else self.mean + self.half_width

    def text(self, digits: int = 2) -> str:
        """'1.25 ± 0.40', or the mean alone when there is no interval."""
        if self.half_width is None:
            return f'{self.mean:.{digits}f}'
        return f'{self.mean:.{digits}f} ± {self.half_width:.{digits}f}'


def mean_interval(values) -> MeanInterval | None:
    """The mean and 95 % t interval of the finite values among values (None: there are none)."""
    finite = _finite(values)
    if not finite:
        return None
    mean = statistics.fmean(finite)
    if len(finite) < 2:
        return MeanInterval(mean, None, 1)
    half = t_quantile_975(len(finite) - 1) * statistics.stdev(finite) / math.sqrt(len(finite))
    return MeanInterval(mean, half, len(finite))


@dataclass(frozen=True)
class BootstrapInterval:
    """The 95 % percentile bootstrap interval of a statistic of a sample (its mean unless
    bootstrap_interval was given another)."""

    low: float
    high: float
    count: int
    resamples: int
    seed: int

    def text(self, digits: int = 2) -> str:
        """'[0.50, 2.17]'."""
        return f'[{self.low:.{digits}f}, {self.high:.{digits}f}]'


def fsum_mean(values: list[float]) -> float:
    """The mean as math.fsum / count: bootstrap_interval's default statistic (exact sum, so
    a resample's mean does not depend on the order of its values)."""
    return math.fsum(values) / len(values)


def bootstrap_interval(values, seed: int, resamples: int = BOOTSTRAP_RESAMPLES,
                       statistic: Callable[[list[float]], float] = fsum_mean
                       ) -> BootstrapInterval | None:
    """The 95 % percentile bootstrap interval of statistic (a function of a list of floats:
    the mean by default, statistics.median for a median) of the finite values among values,
    in their order (None below two: one value has no spread to resample).

    Raises:
        ValueError: resamples < 2.
    """
    _check_resamples(resamples)
    finite = _finite(values)
    if len(finite) < 2:
        return None
    draw = random.Random(seed).random
    count = len(finite)
    estimates = [statistic([finite[int(draw() * count)] for _ in range(count)])
                 for _ in range(resamples)]
    return _percentile_interval(estimates, count, resamples, seed)


def difference_interval(first, second, seed: int, resamples: int = BOOTSTRAP_RESAMPLES,
                        statistic: Callable[[list[float]], float] = fsum_mean
                        ) -> BootstrapInterval | None:
    """The 95 % percentile bootstrap interval of statistic(first) - statistic(second), two
    independent samples (the finite values of each, in their order) each resampled with
    replacement; None when either has fewer than two. count is the smaller sample's size.

    Raises:
        ValueError: resamples < 2.
    """
    _check_resamples(resamples)
    samples = [_finite(first), _finite(second)]
    count = min(len(values) for values in samples)
    if count < 2:
        return None
    draw = random.Random(seed).random

    def resampled(values: list[float]) -> float:
        return statistic([values[int(draw() * len(values))] for _ in values])

    estimates = [resampled(samples[0]) - resampled(samples[1]) for _ in range(resamples)]
    return _percentile_interval(estimates, count, resamples, seed)


def _check_resamples(resamples: int) -> None:
    if resamples < 2:
        raise ValueError(f'resamples {resamples} must be >= 2')


def _finite(values) -> list[float]:
    """The finite values among values (None and nan left out), as floats, in their order."""
    return [float(v) for v in values if v is not None and math.isfinite(v)]


def _percentile_interval(estimates: list[float], count: int, resamples: int,
                         seed: int) -> BootstrapInterval:
    """The 2.5 % and 97.5 % quantiles of the resamples' estimates."""
    # 39 cut points at 2.5 % steps; 'inclusive' interpolates between order statistics (type 7)
    cuts = statistics.quantiles(estimates, n=40, method='inclusive')
    return BootstrapInterval(cuts[0], cuts[-1], count, resamples, seed)
