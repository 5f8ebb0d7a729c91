"""One study run twice (the arena and the graph, issue 13 item 4), side by side.

The studies write results.json (scripts/eval_navigation.py, scripts/eval_kicking.py); this
reads two or more of them and gives, per suite and variant, each run's statistics as the study
prints them (tables.quantile) and the 95 % bootstrap interval of their difference from the
first (intervals.difference_interval). Ten crossings pin a median only to about ±0.07
(docs/results.md, "Fidelity again"): the interval says whether a gap between the engines is
more than the samples' spread.
"""
import json
import math
import statistics
from pathlib import Path

from roboroos_common import intervals

from . import tables

NAVIGATION, KICKING = 'navigation', 'kicking'
NAVIGATION_HEADERS = ['suite', 'variant', 'run', 'engine', 'crossings', 'reached',
                      'efficiency median', 'median 95 % CI', 'efficiency p5',
                      'contacts (ours)', 'aligns/run', 'twitches/run',
                      'median minus the first [95 %]']
KICKING_HEADERS = ['variant', 'run', 'engine', 'kicks', 'success', '|error| median deg',
                   '|error| p95 deg', 'p95 95 % CI', 'median minus the first [95 %]',
                   'p95 minus the first [95 %]']


class StudyError(ValueError):
    """A results.json that is missing, malformed or of another study than the others."""


def load(folder: Path) -> dict:
    """The results of one study run (folder/results.json), with its kind.

    Raises:
        StudyError: no such file, not JSON, or no runs of either study.
    """
    path = Path(folder) / 'results.json'
    try:
        results = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as error:
        raise StudyError(f'{path}: {error}') from None
    runs = results.get('runs') if isinstance(results, dict) else None
    if not runs or not isinstance(runs, list) or not all(isinstance(r, dict) for r in runs):
        raise StudyError(f'{path}: no "runs" list (a navigation or kicking study results.json)')
    if all('efficiency' in r and 'suite' in r for r in runs):
        kind = NAVIGATION
    elif all('error_deg' in r and 'kicked' in r for r in runs):
        kind = KICKING
    else:
        raise StudyError(f'{path}: runs are neither navigation (efficiency, suite) nor '
                         f'kicking (error_deg, kicked) results')
    return {'kind': kind, 'engine': results.get('engine', '?'), 'runs': runs,
            'label': str(folder)}


def _p95(values: list[float]) -> float:
    return tables.quantile(values, 95)


def _difference(values, first, seed: int, statistic) -> str:
    interval = intervals.difference_interval(values, first, seed, statistic=statistic)
    if interval is None:
        return '–'
    return f'{statistic(_finite(values)) - statistic(_finite(first)):+.3f} {interval.text(3)}'


def _finite(values) -> list[float]:
    return [float(v) for v in values if v is not None and math.isfinite(v)]


def _groups(studies: list[dict], key) -> list:
    """The groups (key of a run) in the order the studies first hold them."""
    seen = []
    for study in studies:
        for run in study['runs']:
            if key(run) not in seen:
                seen.append(key(run))
    return seen


def rows(studies: list[dict], seed: int = 1) -> tuple[list[str], list[list]]:
    """(headers, rows) of the studies side by side; the first is the one the others are
    measured against.

    Raises:
        StudyError: the studies are not all of one kind.
    """
    kinds = {study['kind'] for study in studies}
    if len(kinds) != 1:
        raise StudyError('the results are of different studies: '
                         + ', '.join(f'{s["label"]} ({s["kind"]})' for s in studies))
    if kinds == {NAVIGATION}:
        return NAVIGATION_HEADERS, _navigation_rows(studies, seed)
    return KICKING_HEADERS, _kicking_rows(studies, seed)


def _navigation_rows(studies: list[dict], seed: int) -> list[list]:
    table = []
    for suite, variant in _groups(studies, lambda r: (r['suite'], r['variant'])):
        first = None
        for study in studies:
            runs = [r for r in study['runs'] if (r['suite'], r['variant']) == (suite, variant)]
            if not runs:
                continue
            efficiencies = [r['efficiency'] for r in runs]
            first = efficiencies if first is None else first
            table.append([
                suite, variant, study['label'], study['engine'], len(runs),
                sum(bool(r['reached']) for r in runs), tables.quantile(efficiencies, 50),
                tables.median_interval(efficiencies, seed), tables.quantile(efficiencies, 5),
                f'{sum(r["collisions"] for r in runs)} ({sum(r["collisions_ours"] for r in runs)})',
                sum(r['aligns'] for r in runs) / len(runs),
                sum(r['twitches'] for r in runs) / len(runs),
                '' if efficiencies is first else _difference(efficiencies, first, seed,
                                                             statistics.median)])
    return table


def _kicking_rows(studies: list[dict], seed: int) -> list[list]:
    table = []
    for variant in _groups(studies, lambda r: r['variant']):
        first = None
        for study in studies:
            runs = [r for r in study['runs'] if r['variant'] == variant]
            if not runs:
                continue
            errors = [abs(r['error_deg']) for r in runs if r['kicked']]
            first = errors if first is None else first
            p95 = intervals.bootstrap_interval(errors, seed, statistic=_p95)
            table.append([
                variant, study['label'], study['engine'], len(runs),
                sum(bool(r['kicked']) for r in runs) / len(runs), tables.quantile(errors, 50),
                tables.quantile(errors, 95), '–' if p95 is None else p95.text(2),
                '' if errors is first else _difference(errors, first, seed, statistics.median),
                '' if errors is first else _difference(errors, first, seed, _p95)])
    return table
