"""bootstrap_interval's statistic (roboroos_common.intervals): the mean by default, as the
tournament tables had it, and the median for the studies' efficiencies (tables.median_interval),
from the same seeded resamples."""
import statistics

from roboroos_common import intervals
from roboroos_eval import tables

VALUES = [1.5, -2.0, 0.25, 3.0, 1.0, 0.0, 2.0]


def test_the_default_statistic_is_the_mean_and_its_interval_is_unchanged():
    default = intervals.bootstrap_interval(VALUES, 11)
    assert default == intervals.bootstrap_interval(VALUES, 11, statistic=intervals.fsum_mean)
    # printed by the implementation before the statistic parameter (a7ccc92)
    assert (default.low, default.high) == (-0.32142857142857145, 1.8928571428571428)


def test_the_median_interval_ignores_a_few_outliers_that_move_the_mean():
    values = [1.0] * 20 + [100.0] * 4       # median 1; 13 or more outliers in 24 draws: ~1e-5
    median = intervals.bootstrap_interval(values, 3, statistic=statistics.median)
    mean = intervals.bootstrap_interval(values, 3)
    assert (median.low, median.high) == (1.0, 1.0)
    assert mean.low > 1.0                   # a resample without outliers: (5/6)^24 = 1.3 %


def test_the_studies_median_interval_is_the_bootstrap_of_the_median():
    values = [0.61, 0.93, 0.42, 0.88, 0.75, 0.97, 0.55, 0.81, 0.69, 0.9]
    expected = intervals.bootstrap_interval(values, 1, statistic=statistics.median)
    assert tables.median_interval(values) == expected.text(digits=3)
    assert tables.median_interval(values, seed=2) != tables.median_interval(values)


def test_the_difference_interval_covers_the_shift_between_two_samples():
    """Two samples of 30, the second the first shifted by 0.2: the interval of the medians'
    difference holds 0.2 and not 0, and the same sample twice holds 0; seeded, so repeatable."""
    first = [0.5 + 0.01 * ((7 * k) % 30) for k in range(30)]
    shifted = [v - 0.2 for v in first]
    difference = intervals.difference_interval(first, shifted, 1, statistic=statistics.median)
    assert difference.low < 0.2 < difference.high and difference.low > 0.0
    same = intervals.difference_interval(first, first, 1, statistic=statistics.median)
    assert same.low < 0.0 < same.high
    assert difference == intervals.difference_interval(first, shifted, 1,
                                                       statistic=statistics.median)
    assert intervals.difference_interval([1.0], first, 1) is None
    assert intervals.difference_interval(first + [float('nan')], shifted, 1,
                                         statistic=statistics.median) == difference
