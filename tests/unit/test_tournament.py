"""Tournaments without Dask (roboroos_arena.tournament): seeds and specs are a pure function of the
settings, the table's counts and intervals on hand-made rows (t and seeded bootstrap), its CSV and
its plot, a match's row equals its match folder's summary, a failing or slow match is a row, and
every bad setting is refused (exit 2) before anything runs. Matches here are one 1 s half with
the vision model (~1 s of CPU each).
"""
import csv
import dataclasses
import io
import json
import math
import struct

import pytest

from roboroos_arena import tournament, tournament_cli
from roboroos_arena.tournament import TournamentSettings
from roboroos_common import intervals

TINY = dict(half_length_s=1.0, halves=1, vision='model')


def settings(*labels: str, matches: int = 3, **changes) -> TournamentSettings:
    pairings = tuple(tournament.parse_pairing(label) for label in labels)
    return TournamentSettings(pairings, matches, **(TINY | changes))


# --- seeds and specs ------------------------------------------------------------------------
def test_specs_are_the_same_for_the_same_settings_and_seeds_are_pinned():
    first = tournament.match_specs(settings('improved:chaser', 'paper:wander'))
    assert first == tournament.match_specs(settings('improved:chaser', 'paper:wander'))
    # the derivation is part of every row on disk: changing it would orphan them
    assert tournament.match_seed(1, 'improved:chaser', 0) == 1946883830
    assert [(s.pairing, s.index) for s in first[:3]] == [
        ('improved:chaser', 0), ('paper:wander', 0), ('improved:chaser', 1)]
    assert len({s.seed for s in first}) == len(first) == 6
    assert len({s.key for s in first}) == 6
    assert all(0 <= s.seed < 2 ** 31 for s in first)


def test_a_match_seed_depends_on_the_tournament_seed_pairing_and_index_only():
    few = tournament.match_specs(settings('improved:chaser', matches=2))
    more = tournament.match_specs(settings('paper:static', 'improved:chaser', matches=5))
    assert few == [s for s in more if s.pairing == 'improved:chaser'][:2]
    other = tournament.match_specs(settings('improved:chaser', matches=2, seed=2))
    assert {s.seed for s in few}.isdisjoint(s.seed for s in other)


def test_a_variant_is_a_preset_or_a_yaml_file_of_the_same_shape(tmp_path):
    path = tmp_path / 'mine.yaml'
    path.write_text('robot: {motion_mode: curve, look_ahead_cells: 2}\n')
    spec = tournament.match_specs(settings(f'{path}:static', matches=1))[0]
    assert spec.variant_params == {'robot': {'motion_mode': 'curve', 'look_ahead_cells': 2}}
    robots = tournament.spec_config(spec).nodes.robots
    assert [r.look_ahead_cells for r in robots] == [2] * 5
    assert robots[0].motion_mode == 'curve'
    paper = tournament.spec_config(tournament.match_specs(settings('paper:chaser'))[0])
    assert paper.nodes.robots[0].motion_mode == 'paper'
    assert paper.nodes.opponents.strategy == 'chaser'
    assert paper.nodes.referee.half_length_s == 1.0 and paper.nodes.referee.halves == 1


# --- the table ------------------------------------------------------------------------------
def row(spec, goals_for, goals_against, status='ok', **numbers):
    base = {'shots': 2, 'kick_error_deg_median': 4.0, 'kick_error_deg_p95': 9.0, 'contacts': 1,
            'contacts_caused_by_ours': 0, 'hard_contacts_caused_by_ours': 0, 'own_goals': 0}
    return spec.identity() | {'key': spec.key, 'status': status, 'error': None,
                              'goals_for': goals_for, 'goals_against': goals_against} \
        | base | numbers


def hand_made():
    """(specs, rows) of two pairings of 5 matches: improved played 4 and failed 1, paper played
    1 (without a kick error) and has no row for the other 4."""
    specs = tournament.match_specs(settings('improved:chaser', 'paper:chaser', matches=5))
    a = [s for s in specs if s.pairing == 'improved:chaser']
    b = [s for s in specs if s.pairing == 'paper:chaser']
    rows = [row(a[0], 1, 0), row(a[1], 2, 2), row(a[2], 3, 1),
            row(a[3], 4, 5, shots=6, own_goals=2),
            a[4].identity() | {'key': a[4].key, 'status': 'error', 'error': 'Boom: x'},
            row(b[0], 0, 1, kick_error_deg_median=None, kick_error_deg_p95=None)]   # b[1:]: none
    return specs, rows


def test_aggregate_counts_results_and_gives_t_intervals():
    specs, rows = hand_made()
    a = [s for s in specs if s.pairing == 'improved:chaser']
    b = [s for s in specs if s.pairing == 'paper:chaser']
    improved, paper = tournament.aggregate(specs, rows, 1)
    assert (improved.matches, improved.played, improved.failed) == (5, 4, 1)
    assert (improved.wins, improved.draws, improved.losses) == (2, 1, 1)
    # goals for 1, 2, 3, 4: mean 2.5, s = sqrt(5/3), t(0.975, 3) = 3.182
    assert improved.goals_for.mean == 2.5
    assert improved.goals_for.half_width == pytest.approx(3.182 * math.sqrt(5 / 3) / 2)
    assert improved.goal_difference.mean == pytest.approx((1 + 0 + 2 - 1) / 4)
    assert improved.shots.mean == 3.0 and improved.contacts.mean == 1.0
    assert improved.own_goals.mean == 0.5 and improved.contacts_caused_by_ours.mean == 0.0
    assert (paper.played, paper.failed, paper.losses) == (1, 4, 1)
    assert paper.goals_against.mean == 1.0 and paper.goals_against.half_width is None
    assert paper.kick_error_deg_median is None
    failed = tournament.failures(specs, rows)
    assert sorted((f['pairing'], f['index'], f['seed']) for f in failed) == \
        [('improved:chaser', 4, a[4].seed)] + [('paper:chaser', s.index, s.seed) for s in b[1:]]
    errors = {(f['pairing'], f['index']): f['error'] for f in failed}
    assert errors[('improved:chaser', 4)] == 'Boom: x' and errors[('paper:chaser', 1)] == 'no row'
    text = tournament.results_markdown(settings('improved:chaser', 'paper:chaser', matches=5),
                                       [improved, paper], failed)
    assert '| improved:chaser | 4/5 | 2-1-1 | 2.50 ± 2.05 |' in text
    # the bootstrap cell right after the goal difference's; '-' for paper's single match
    assert '| 0.50 ± 2.05 | [-0.50, 1.50] | 3.00 ± 3.18 |' in text
    assert '| -1.00 | - | 2.00 |' in text
    assert f'- improved:chaser #4 (seed {a[4].seed}): error: Boom: x' in text


def test_t_quantiles_from_the_table_and_the_expansion():
    assert intervals.t_quantile_975(1) == 12.706 and intervals.t_quantile_975(30) == 2.042
    # Student's t 0.975 quantiles beyond the table (published values)
    for dof, expected in ((31, 2.0395), (40, 2.0211), (60, 2.0003), (120, 1.9799),
                          (10_000, 1.9602)):
        assert intervals.t_quantile_975(dof) == pytest.approx(expected, abs=2e-4)
    with pytest.raises(ValueError, match='degrees of freedom'):
        intervals.t_quantile_975(0)
    assert intervals.mean_interval([]) is None
    assert intervals.mean_interval([3.0, None, math.nan]).text() == '3.00'
    interval = intervals.mean_interval([1.0, 3.0])
    assert (interval.low, interval.high) == pytest.approx((2 - 12.706, 2 + 12.706))


def test_the_bootstrap_is_seeded_from_the_tournament_seed_and_a_pure_function_of_the_rows():
    specs, rows = hand_made()
    improved = tournament.aggregate(specs, rows, 1)[0]
    assert tournament.aggregate(specs, list(reversed(rows)), 1)[0] == improved
    seed = tournament.bootstrap_seed(1, 'improved:chaser')
    assert seed == improved.goal_difference_bootstrap.seed != tournament.bootstrap_seed(
        2, 'improved:chaser')
    assert seed not in {s.seed for s in specs}
    # goal differences in index order: 1, 0, 2, -1
    assert improved.goal_difference_bootstrap == intervals.bootstrap_interval([1, 0, 2, -1],
                                                                              seed)
    assert tournament.aggregate(specs, rows, 2)[0].goal_difference_bootstrap == \
        intervals.bootstrap_interval([1, 0, 2, -1], tournament.bootstrap_seed(2, 'improved:chaser'))


def test_bootstrap_intervals_are_deterministic_contain_the_mean_and_narrow_with_more_values():
    values = [1, 2, 0, 3, -1, 2, 5, 0, 1, 1]
    first = intervals.bootstrap_interval(values, 7)
    assert first == intervals.bootstrap_interval(values, 7)
    # pinned: random.Random(seed).random() is the same on every Python; a change shows here
    assert (first.low, first.high) == pytest.approx((0.5, 2.4))
    assert (first.count, first.resamples, first.seed) == (10, 2000, 7)
    other = intervals.bootstrap_interval(values, 8)
    assert (other.low, other.high) != (first.low, first.high)
    assert first.low < 1.4 < first.high            # the mean
    more = intervals.bootstrap_interval(values * 4, 7)
    assert more.low < 1.4 < more.high
    # four times the values: about half the width (1/sqrt(n)), as the t interval's
    assert more.high - more.low < 0.6 * (first.high - first.low)
    t = intervals.mean_interval(values * 4)
    assert more.high - more.low == pytest.approx(2 * t.half_width, rel=0.2)
    assert intervals.bootstrap_interval([2, 2, 2], 1) == intervals.BootstrapInterval(
        2.0, 2.0, 3, 2000, 1)
    assert intervals.bootstrap_interval([3.0, None, math.nan], 1) is None
    assert intervals.bootstrap_interval([1.0, None, 3.0], 1).count == 2
    with pytest.raises(ValueError, match='resamples 1'):
        intervals.bootstrap_interval(values, 1, resamples=1)


def test_results_csv_has_the_tables_columns_as_plain_numbers():
    specs, rows = hand_made()
    table = tournament.aggregate(specs, rows, 1)
    text = tournament.results_csv(table)
    assert text == tournament.results_csv(tournament.aggregate(specs, rows, 1))
    lines = list(csv.DictReader(io.StringIO(text)))
    assert list(lines[0]) == [
        'pairing', 'played', 'matches', 'wins', 'draws', 'losses',
        'goals_for_mean', 'goals_for_half_width_95',
        'goals_against_mean', 'goals_against_half_width_95',
        'goal_difference_mean', 'goal_difference_half_width_95',
        'goal_difference_bootstrap_low', 'goal_difference_bootstrap_high',
        'shots_mean', 'shots_half_width_95',
        'kick_error_deg_median_mean', 'kick_error_deg_median_half_width_95',
        'kick_error_deg_p95_mean', 'kick_error_deg_p95_half_width_95',
        'kick_hit_error_deg_median_mean', 'kick_hit_error_deg_median_half_width_95',
        'kick_hit_error_deg_p95_mean', 'kick_hit_error_deg_p95_half_width_95',
        'contacts_mean', 'contacts_half_width_95',
        'contacts_caused_by_ours_mean', 'contacts_caused_by_ours_half_width_95',
        'hard_contacts_caused_by_ours_mean', 'hard_contacts_caused_by_ours_half_width_95',
        'own_goals_mean', 'own_goals_half_width_95', 'failed']
    improved, paper = lines
    assert [improved[k] for k in ('pairing', 'played', 'matches', 'wins', 'draws', 'losses',
                                  'failed')] == ['improved:chaser', '4', '5', '2', '1', '1', '1']
    assert float(improved['goals_for_mean']) == 2.5
    assert float(improved['goals_for_half_width_95']) == table[0].goals_for.half_width
    assert float(improved['goal_difference_bootstrap_low']) == \
        table[0].goal_difference_bootstrap.low
    assert float(improved['goal_difference_bootstrap_high']) == \
        table[0].goal_difference_bootstrap.high
    assert float(improved['shots_mean']) == 3.0
    # one match played: a mean without a half width, no bootstrap; no kick error at all
    assert (paper['goals_against_mean'], paper['goals_against_half_width_95']) == ('1.0', '')
    assert paper['goal_difference_bootstrap_low'] == paper['goal_difference_bootstrap_high'] == ''
    assert paper['kick_error_deg_median_mean'] == ''
    assert text.count('\n') == 3 and '\r' not in text


def test_the_plot_is_written_one_column_pair_per_pairing(tmp_path):
    specs, rows = hand_made()
    table = tournament.aggregate(specs, rows, 1)
    nothing = dataclasses.replace(table[1], pairing='none:static', played=0, goals_for=None,
                                  goals_against=None)
    path = tmp_path / 'results.png'
    tournament.results_plot(settings('improved:chaser', 'paper:chaser', matches=5),
                            [*table, nothing], path)
    png = path.read_bytes()
    assert png.startswith(b'\x89PNG\r\n\x1a\n')
    width_px, height_px = struct.unpack('>II', png[16:24])     # the IHDR chunk
    assert (width_px, height_px) == (1260, 450)        # 3.2 in a pairing + 3.0, 100 dpi


# --- one match ------------------------------------------------------------------------------
def test_a_row_is_the_summary_of_its_match_folder(tmp_path):
    # a 2 s half: the 1 s one of the other tests has no shot since improved's kicks stop short
    spec = tournament.match_specs(settings('improved:chaser', matches=1, half_length_s=2.0))[0]
    in_memory = tournament.run_match(spec)
    with_folder = tournament.run_match(dataclasses.replace(spec, match_folder=str(tmp_path)))
    assert in_memory['status'] == with_folder['status'] == 'ok', in_memory['error']
    machine = set(tournament.MACHINE_FIELDS)
    assert {k: v for k, v in in_memory.items() if k not in machine} == \
        {k: v for k, v in with_folder.items() if k not in machine}
    summary = json.loads((tmp_path / 'summary.json').read_text())
    assert in_memory['goals_for'] == summary['score_ours']
    assert in_memory['shots'] == summary['shots'] and in_memory['shots'] >= 1
    assert in_memory['kick_error_deg_median'] == summary['kick_error_deg_median']
    assert in_memory['ground_truth_sha256'] == summary['ground_truth_sha256']


def test_a_refused_value_and_a_timeout_are_rows_not_exceptions():
    spec = tournament.match_specs(settings('improved:chaser', matches=1))[0]
    bad = tournament.run_match(dataclasses.replace(spec, variant_params={
        'robot': {'look_ahead_cells': -1}}))
    assert bad['status'] == 'error' and bad['seed'] == spec.seed
    assert 'look_ahead_cells -1' in bad['error'] and 'MatchConfigError' in bad['error']
    slow = tournament.run_match(dataclasses.replace(spec, timeout_s=1e-6))
    assert slow['status'] == 'timeout' and 'timeout of 1e-06 s' in slow['error']
    assert slow['wall_s'] < 5.0


# --- the command line -----------------------------------------------------------------------
def run_cli(argv) -> int:
    try:
        return tournament_cli.main(argv)
    except SystemExit as stop:      # argparse's own refusals
        return stop.code


@pytest.mark.parametrize('flags, field', [
    (['--pairings', 'improved'], 'pairings'),
    (['--pairings', 'improved:papr'], "opponent 'papr'"),
    (['--pairings', 'a.yaml:b.yaml:c.yaml'], 'ambiguous'),
    (['--pairings', 'improved:{tmp}/bad.yaml'], 'second team: robot_0: look_ahead_cells -1'),
    (['--pairings', 'nosuch:chaser'], 'variant'),
    (['--pairings', 'improved:chaser', 'improved:chaser'], 'given twice'),
    (['--pairings', 'improved:chaser', '--matches', '0'], '--matches: 0 must be >= 1'),
    (['--pairings', 'improved:chaser', '--matches', 'x'], '--matches'),
    (['--pairings', 'improved:chaser', '--half-length-s', '-1'], '--half-length-s'),
    (['--pairings', 'improved:chaser', '--half-length-s', 'nan'], '--half-length-s'),
    (['--pairings', 'improved:chaser', '--halves', '0'], '--halves'),
    (['--pairings', 'improved:chaser', '--seed', '-3'], '--seed: -3 must be >= 0'),
    (['--pairings', 'improved:chaser', '--vision', 'psychic'], '--vision'),
    (['--pairings', 'improved:chaser', '--timeout-s', '0'], '--timeout-s'),
    (['--pairings', 'improved:chaser', '--workers', '0'], '--workers'),
    (['--pairings', 'improved:chaser', '--scheduler', 'localhost:8786'], '--scheduler'),
    (['--pairings', 'improved:chaser', '--scheduler', 'tcp://h:1', '--workers', '2'],
     'workers'),
    (['--pairings', '{tmp}/bad.yaml:chaser'], 'look_ahead_cells -1'),
    (['--pairings', '{tmp}/missing.yaml:chaser'], 'missing.yaml'),
    (['--pairings', '{tmp}/a b.yaml:chaser', '{tmp}/a_b.yaml:chaser'], 'same row file'),
])
def test_every_bad_value_is_refused_naming_it_before_anything_runs(tmp_path, capsys, flags,
                                                                   field):
    (tmp_path / 'bad.yaml').write_text('robot: {look_ahead_cells: -1}\n')
    for name in ('a b.yaml', 'a_b.yaml'):
        (tmp_path / name).write_text('robot: {look_ahead_cells: 1}\n')
    out = tmp_path / 'out'
    argv = [flag.replace('{tmp}', str(tmp_path)) for flag in flags]
    assert run_cli(argv + ['--out', str(out), '--quiet']) == 2
    assert field in capsys.readouterr().err
    assert not out.exists()
