"""Tournaments: our team variants against the scripted opponents or another roboroos team over
many seeded arena matches, and the per-pairing table of what they did (no ROS, no Dask:
tournament_dask.py runs the matches).

A pairing is 'VARIANT:OPPONENT': a variant of roboroos_bringup.variants.VARIANTS ('paper',
'improved') or a YAML file of the same shape (node key -> that node's parameters),
against one of the opponents' strategies (roboroos_sim.opponents.STRATEGIES) or, team against
team, a second roboroos team of a variant ('improved:paper'; docs/arena.md, "Team against
team"). Each match of a pairing is a MatchSpec, the default match config (match.yaml) with the
variant's parameters, the opponent and
the tournament's half length, halves and vision mode, and a seed derived from the tournament seed,
the pairing and the match's index, so the list of matches, and with it the table, is a pure
function of the settings; a pairing's first matches are the same whatever the match count.

run_match plays one spec (engine.Arena, in this process) and returns its row: the score and the
MatchSummary's numbers (match_metrics.summarise over the messages the engine publishes, the same
numbers the match folder's summary.json has), or the error that stopped it. aggregate turns rows
into the table: wins, draws and losses, and the mean of goals for, against, goal difference,
shots, kick error and contacts with the 95 % t interval of each mean, and for the goal difference
also a seeded bootstrap interval (roboroos_common.intervals). The table is written as results.md,
results.json, results.csv and the plot results.png.
"""
import csv
import dataclasses
import io
import json
import math
import re
import socket
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

from roboroos_bringup.match_config import default_config_path, load_config, with_overrides
from roboroos_bringup.match_metrics import MatchSummary, summarise
from roboroos_bringup.variants import (
    VARIANTS,
    VariantError,
    is_variant_name,
    load_variant,
    with_variant,
)
from roboroos_common import allocator, collector, intervals, topics
from roboroos_common.vocabulary import Stage
from roboroos_sim.opponents import STRATEGIES

from .config import VISION_MODES, ArenaConfig, ArenaSettings, arena_config
from .engine import Arena
from .teams import derived_seed

# Row fields that describe the machine, not the match: kept in the row files, left out of
# results.json so that it is the same on every machine.
MACHINE_FIELDS = ('cpu_s', 'wall_s', 'host', 'worker', 'traceback')
OK, ERROR, TIMEOUT = 'ok', 'error', 'timeout'


class TournamentError(ValueError):
    """A tournament setting is invalid; the message names it."""


class MatchTimedOut(RuntimeError):
    """A match ran past its wall-clock timeout."""


@dataclass(frozen=True)
class Pairing:
    """Our variant (a VARIANTS name or a YAML path, as given) against a scripted opponent or,
    team against team, a second roboroos team of a variant (a name or a path)."""

    variant: str
    opponent: str

    @property
    def label(self) -> str:
        return f'{self.variant}:{self.opponent}'

    @property
    def team_against_team(self) -> bool:
        return self.opponent not in STRATEGIES


def _opponent_kind(name: str) -> str | None:
    """'strategy', 'variant' or None (neither)."""
    if name in STRATEGIES:
        return 'strategy'
    return 'variant' if is_variant_name(name) else None


def parse_pairing(text: str) -> Pairing:
    """'improved:chaser' or 'improved:paper' -> Pairing. Either side may be a YAML path, with
    ':' in it too: the pairing is split at the one ':' that leaves a variant on the left and a
    strategy or a variant on the right.

    Raises:
        TournamentError: no such split, or more than one (the pairing is ambiguous).
    """
    splits = []
    for at in (i for i, char in enumerate(text) if char == ':'):
        variant, opponent = text[:at], text[at + 1:]
        if is_variant_name(variant) and _opponent_kind(opponent) is not None:
            splits.append(Pairing(variant, opponent))
    if len(splits) > 1:
        raise TournamentError(f'pairings: {text!r} is ambiguous: it splits as '
                              + ' or as '.join(f'{p.variant!r} against {p.opponent!r}'
                                               for p in splits)
                              + '; rename a file')
    if splits:
        return splits[0]
    variant, colon, opponent = text.rpartition(':')
    if not colon or not variant:
        raise TournamentError(f"pairings: {text!r} is not VARIANT:OPPONENT (improved:chaser, "
                              f"improved:paper)")
    if not is_variant_name(variant):
        raise TournamentError(f'pairings: {text!r}: variant {variant!r} is not '
                              f'{", ".join(VARIANTS)} or a .yaml file')
    raise TournamentError(f'pairings: {text!r}: opponent {opponent!r} is not a scripted '
                          f'strategy ({", ".join(STRATEGIES)}), nor a variant for team against '
                          f'team ({", ".join(VARIANTS)} or a .yaml file)')


@dataclass(frozen=True)
class TournamentSettings:
    """What scripts/tournament.py plays: every pairing, matches times, with these settings."""

    pairings: tuple[Pairing, ...]
    matches: int = 20
    half_length_s: float = 60.0
    halves: int = 2
    seed: int = 1
    vision: str = 'render'
    timeout_s: float | None = None    # wall-clock seconds per match; None: default_timeout_s

    def validate(self) -> list[str]:
        errors = []
        if not self.pairings:
            errors.append('pairings: at least one is needed')
        labels = [p.label for p in self.pairings]
        twice = sorted({label for label in labels if labels.count(label) > 1})
        if twice:
            errors.append(f'pairings: {", ".join(twice)} given twice')
        if self.matches < 1:
            errors.append(f'matches: {self.matches} must be >= 1')
        if not (math.isfinite(self.half_length_s) and self.half_length_s > 0):
            errors.append(f'half_length_s: {self.half_length_s} must be finite and > 0')
        if self.halves < 1:
            errors.append(f'halves: {self.halves} must be >= 1')
        if self.seed < 0:
            errors.append(f'seed: {self.seed} must be >= 0')
        if self.vision not in VISION_MODES:
            errors.append(f"vision: {self.vision!r} is not 'render' or 'model'")
        if self.timeout_s is not None and not (math.isfinite(self.timeout_s)
                                               and self.timeout_s > 0):
            errors.append(f'timeout_s: {self.timeout_s} must be finite and > 0')
        return errors

    @property
    def default_timeout_s(self) -> float:
        """120 s plus 5 wall seconds per played second: a rendered match takes about 0.7 CPU
        seconds per simulated second (docs/arena.md, "Speed"), so this leaves a slow host 7x."""
        return 120.0 + 5.0 * self.half_length_s * self.halves

    @property
    def name(self) -> str:
        """The default folder's name: what every match of every pairing shares (a pairing's rows
        are reused by a tournament with more matches or other pairings)."""
        return f'tournament_seed{self.seed}_{self.halves}x{self.half_length_s:g}s_{self.vision}'


def match_seed(tournament_seed: int, pairing: str, index: int) -> int:
    """The seed of a pairing's index-th match: SHA-256 of the three, so it is the same on every
    machine and Python (hash() is salted per process) and independent of the other matches."""
    return derived_seed(tournament_seed, pairing, index)


def bootstrap_seed(tournament_seed: int, pairing: str) -> int:
    """The seed of a pairing's bootstrap interval, derived as match_seed derives a match's (a
    suffix no match index gives), so the table is a pure function of the seed and the rows."""
    return derived_seed(tournament_seed, pairing, 'bootstrap')


@dataclass(frozen=True)
class MatchSpec:
    """One match of a tournament: everything that decides it, and how to run it."""

    pairing: str
    variant: str
    variant_params: dict
    opponent: str
    index: int
    seed: int
    half_length_s: float
    halves: int
    vision: str
    timeout_s: float = math.inf
    match_folder: str | None = None   # also write the match folder (cli.play) there
    opponent_params: dict | None = None   # team against team: the second team's variant

    @property
    def key(self) -> str:
        """The row's file name: the pairing's characters safe in a path, and the index."""
        return f"{re.sub(r'[^A-Za-z0-9._-]+', '_', self.pairing)}-{self.index:03d}"

    def identity(self) -> dict:
        """What decides the match's outcome (not how it is run), as JSON would give it back."""
        fields = ('pairing', 'variant', 'variant_params', 'opponent', 'opponent_params',
                  'index', 'seed', 'half_length_s', 'halves', 'vision')
        return json.loads(json.dumps({name: getattr(self, name) for name in fields}))

    def kept_row(self, path: Path) -> dict | None:
        """The row kept at path if it is this very match's final row (not a timeout); None when
        there is none, it is unreadable, or it was played with other parameters (a variant
        file changed since, or a variant redefined) under the same name."""
        try:
            row = json.loads(path.read_text())
        except (OSError, ValueError):
            return None
        final = (isinstance(row, dict) and row.get('status') != TIMEOUT
                 and all(row.get(name) == value for name, value in self.identity().items()))
        return row if final else None


def match_specs(settings: TournamentSettings, folders: Path | None = None) -> list[MatchSpec]:
    """Every match of the tournament, index by index (each index across the pairings in their
    order, so a tournament cut short has played every pairing about equally).

    folders: write each match's folder under folders/<key>.
    Raises:
        TournamentError: a variant is neither known nor a valid YAML file, or two pairings
            would share row files (their labels differ only in characters a file name drops).
    """
    names = [p.variant for p in settings.pairings] + [p.opponent for p in settings.pairings
                                                       if p.team_against_team]
    try:
        variants = {name: load_variant(name) for name in names}
    except VariantError as error:
        raise TournamentError(f'pairings: {error}') from error
    timeout_s = settings.timeout_s or settings.default_timeout_s
    specs = []
    for index in range(settings.matches):
        for pairing in settings.pairings:
            spec = MatchSpec(pairing.label, pairing.variant, variants[pairing.variant],
                             pairing.opponent, index,
                             match_seed(settings.seed, pairing.label, index),
                             settings.half_length_s, settings.halves, settings.vision, timeout_s,
                             opponent_params=(variants[pairing.opponent]
                                              if pairing.team_against_team else None))
            if folders is not None:
                spec = dataclasses.replace(spec, match_folder=str(folders / spec.key))
            specs.append(spec)
    keys = [spec.key for spec in specs[:len(settings.pairings)]]
    if len(set(keys)) != len(keys):
        raise TournamentError(f'pairings: {", ".join(p.label for p in settings.pairings)} give '
                              f'the same row file names; rename a variant file')
    return specs


def spec_config(spec: MatchSpec) -> ArenaConfig:
    """The arena config of a spec: match.yaml with the variant, opponent (a scripted strategy,
    or the second team's variant) and match settings.

    Raises:
        MatchConfigError: a value is refused (the node and the field named).
    """
    team_against_team = spec.opponent_params is not None
    match = with_overrides(load_config(default_config_path()), {
        'seed': spec.seed, 'half_length_s': spec.half_length_s, 'halves': spec.halves,
        'opponents': None if team_against_team else spec.opponent})
    return arena_config(with_variant(match, spec.variant_params),
                        ArenaSettings(vision=spec.vision), second_team=spec.opponent_params)


def run_match(spec: MatchSpec) -> dict:
    """Play one match here and return its row (status ok, error or timeout); never raises."""
    allocator.keep_freed_blocks()        # in this process, a Dask worker's too (allocator.py)
    collector.fewer_collections()        # as scripts/arena.py (collector.py)
    started_wall_s, started_cpu_s = time.monotonic(), time.thread_time()
    row = spec.identity() | {'key': spec.key, 'status': OK, 'error': None}
    try:
        row |= _play(spec, started_wall_s)
    except MatchTimedOut as error:
        row |= {'status': TIMEOUT, 'error': str(error)}
    except Exception as error:  # noqa: BLE001 - any failure of a match is its row, not fatal
        row |= {'status': ERROR, 'error': f'{type(error).__name__}: {error}',
                'traceback': traceback.format_exc(limit=-4)}
    return row | {'cpu_s': round(time.thread_time() - started_cpu_s, 3),
                  'wall_s': round(time.monotonic() - started_wall_s, 3),
                  'host': socket.gethostname()}


def _play(spec: MatchSpec, started_wall_s: float) -> dict:
    config = spec_config(spec)
    if spec.match_folder is not None:
        # cli.play records the MCAP through rclpy's serialiser (recording.py), so it is imported
        # only when a folder is asked for; its summary is read back from that MCAP.
        # It takes no progress hook, so the timeout is not checked on this path.
        from .cli import play
        summary, result, _ = play(config, Path(spec.match_folder), progress=False)
    else:
        summary, result = _play_in_memory(config, started_wall_s + spec.timeout_s,
                                          spec.timeout_s)
    if result.final_stage != Stage.FULL_TIME:
        raise RuntimeError(f'the match did not reach full time: stopped in stage '
                           f'{Stage(result.final_stage).name} at {result.simulated_s:.1f} s '
                           f'simulated')
    return result_fields(summary) | {'simulated_s': round(result.simulated_s, 3),
                                     'ground_truth_sha256': result.trail_sha256}


def _play_in_memory(config: ArenaConfig, deadline_s: float, timeout_s: float):
    """The match with its messages kept in memory (camera images only counted, as a match
    without record_images records them), summarised as report.write_report does."""
    recording: dict[str, list] = {}
    images = [0]

    def publish(topic: str, msg, time_ns: int) -> None:
        if topic == topics.CAMERA_IMAGE:
            images[0] += 1
        else:
            recording.setdefault(topic, []).append((time_ns, msg))

    def check_deadline(simulated_s: float, state) -> None:   # every simulated second
        if time.monotonic() > deadline_s:
            raise MatchTimedOut(f'ran past the timeout of {timeout_s:g} s (wall clock), at '
                                f'{simulated_s:.0f} s simulated')

    result = Arena(config, publish, check_deadline).run()
    summary = summarise(recording, len(config.nodes.robots), images[0])
    return summary, result


def result_fields(summary: MatchSummary) -> dict:
    """The row's numbers of a match's summary (ours first: goals for are ours)."""
    losses = list(summary.packet_loss_ratio.values())
    return {'goals_for': summary.score_ours, 'goals_against': summary.score_theirs,
            'goals': list(summary.goals), 'shots': summary.shots,
            'kick_error_deg_median': summary.kick_error_deg_median,
            'kick_error_deg_p95': summary.kick_error_deg_p95,
            'kicks_hit': summary.kicks_hit,
            'kick_hit_error_deg_median': summary.kick_hit_error_deg_median,
            'kick_hit_error_deg_p95': summary.kick_hit_error_deg_p95,
            'kicks_contested': summary.kicks_contested, 'kicks_missed': summary.kicks_missed,
            'kicks_pinned': summary.kicks_pinned, 'keeper_clears': summary.keeper_clears,
            'contacts': summary.collisions_with_opponents,
            'contacts_caused_by_ours': summary.contacts_caused_by_ours,
            'hard_contacts_caused_by_ours': summary.hard_contacts_caused_by_ours,
            'robot_contacts': summary.robot_contacts,
            'own_goals': summary.own_goals,
            'frame_age_ms_median': summary.frame_age_ms_median,
            'packet_loss_ratio_mean': sum(losses) / len(losses) if losses else None,
            'ball_path_m': summary.ball_path_m}


def failed_row(spec: MatchSpec, status: str, error: str) -> dict:
    """The row of a match that left no row of its own (its worker died, its task was lost)."""
    return spec.identity() | {'key': spec.key, 'status': status, 'error': error}


# --- the table ------------------------------------------------------------------------------
@dataclass(frozen=True)
class PairingResult:
    """One line of the table: counts over the pairing's matches, means with 95 % intervals
    over those that were played (None: no match gave a value)."""

    pairing: str
    matches: int
    played: int
    failed: int
    wins: int
    draws: int
    losses: int
    goals_for: intervals.MeanInterval | None
    goals_against: intervals.MeanInterval | None
    goal_difference: intervals.MeanInterval | None
    shots: intervals.MeanInterval | None
    kick_error_deg_median: intervals.MeanInterval | None
    kick_error_deg_p95: intervals.MeanInterval | None
    kick_hit_error_deg_median: intervals.MeanInterval | None   # at the hit (docs/tournaments.md)
    kick_hit_error_deg_p95: intervals.MeanInterval | None
    contacts: intervals.MeanInterval | None
    contacts_caused_by_ours: intervals.MeanInterval | None
    hard_contacts_caused_by_ours: intervals.MeanInterval | None
    own_goals: intervals.MeanInterval | None
    goal_difference_bootstrap: intervals.BootstrapInterval | None   # None below two played


MEAN_COLUMNS = (('goals_for', 'goals for'), ('goals_against', 'goals against'),
                ('goal_difference', 'goal difference'), ('shots', 'shots'),
                ('kick_error_deg_median', 'kick error median (deg)'),
                ('kick_error_deg_p95', 'kick error p95 (deg)'),
                ('kick_hit_error_deg_median', 'kick error at the hit median (deg)'),
                ('kick_hit_error_deg_p95', 'kick error at the hit p95 (deg)'),
                ('contacts', 'contacts'), ('contacts_caused_by_ours', 'contacts caused by ours'),
                ('hard_contacts_caused_by_ours', 'of them > 0.5 m/s'), ('own_goals', 'own goals'))
MEAN_NAMES = tuple(name for name, _ in MEAN_COLUMNS)


def aggregate(specs: list[MatchSpec], rows: list[dict], seed: int) -> list[PairingResult]:
    """The table: one PairingResult per pairing, in the order the specs first name them; a
    spec without a row counts as failed.

    seed: the tournament's; each pairing's bootstrap seed derives from it (bootstrap_seed).
    """
    by_key = {row['key']: row for row in rows}
    pairings = list(dict.fromkeys(spec.pairing for spec in specs))
    table = []
    for pairing in pairings:
        mine = [by_key.get(spec.key) for spec in specs if spec.pairing == pairing]
        played = [row for row in mine if row is not None and row['status'] == OK]
        difference = [r['goals_for'] - r['goals_against'] for r in played]
        means = {name: intervals.mean_interval([row.get(name) for row in played])
                 for name in MEAN_NAMES if name != 'goal_difference'}
        table.append(PairingResult(
            pairing, len(mine), len(played), len(mine) - len(played),
            sum(d > 0 for d in difference), sum(d == 0 for d in difference),
            sum(d < 0 for d in difference),
            goal_difference=intervals.mean_interval(difference),
            goal_difference_bootstrap=intervals.bootstrap_interval(
                difference, bootstrap_seed(seed, pairing)),
            **means))
    return table


def failures(specs: list[MatchSpec], rows: list[dict]) -> list[dict]:
    """Every match that did not finish: pairing, index, seed, status and error."""
    by_key = {row['key']: row for row in rows}
    listed = []
    for spec in specs:
        row = by_key.get(spec.key) or failed_row(spec, ERROR, 'no row')
        if row['status'] != OK:
            listed.append({'pairing': spec.pairing, 'index': spec.index, 'seed': spec.seed,
                           'status': row['status'], 'error': row['error']})
    return listed


BOOTSTRAP_COLUMN = ('goal_difference_bootstrap', 'goal difference bootstrap 95 %')


def _with_bootstrap(means: list, bootstrap) -> list:
    """The mean columns with the bootstrap one right after the goal difference's."""
    at = MEAN_NAMES.index('goal_difference') + 1
    return [*means[:at], bootstrap, *means[at:]]


def results_markdown(settings: TournamentSettings, table: list[PairingResult],
                     failed: list[dict]) -> str:
    """results.md: what was played, the table, and each failure with its seed."""
    lines = [f'# Tournament: {settings.matches} matches per pairing, {settings.halves} x '
             f'{settings.half_length_s:g} s, vision {settings.vision}, seed {settings.seed}',
             '',
             'W-D-L counts the matches played; every other cell is the mean over them ± the '
             'half width of its 95 % confidence interval (Student\'s t), and the goal '
             'difference\'s 95 % bootstrap interval [low, high] is next to it. Goals for are '
             'ours.',
             '',
             '| pairing | played | W-D-L | '
             + ' | '.join(h for _, h in _with_bootstrap(MEAN_COLUMNS, BOOTSTRAP_COLUMN))
             + ' | failed |',
             '|---|---|---|' + '---|' * (len(MEAN_COLUMNS) + 1) + '---|']
    for line in table:
        cells = _with_bootstrap([getattr(line, name) for name in MEAN_NAMES],
                                line.goal_difference_bootstrap)
        lines.append(f'| {line.pairing} | {line.played}/{line.matches} | {line.wins}-'
                     f'{line.draws}-{line.losses} | '
                     + ' | '.join('-' if c is None else c.text() for c in cells)
                     + f' | {line.failed} |')
    if failed:
        lines += ['', '## Failed matches', '']
        lines += [f"- {f['pairing']} #{f['index']} (seed {f['seed']}): {f['status']}: "
                  f"{f['error']}" for f in failed]
    return '\n'.join(lines) + '\n'


def results_document(settings: TournamentSettings, specs: list[MatchSpec], rows: list[dict],
                     table: list[PairingResult], failed: list[dict]) -> dict:
    """results.json: the settings, the table, the failures and every match's row without its
    machine fields, so it is the same for the same command on any machine."""
    by_key = {row['key']: row for row in rows}

    def interval(value):
        if value is None:
            return None
        return {'mean': value.mean, 'half_width_95': value.half_width, 'count': value.count}

    def cell(line: PairingResult, name: str):
        value = getattr(line, name)
        if name in MEAN_NAMES:
            return interval(value)
        if name == BOOTSTRAP_COLUMN[0]:
            return None if value is None else dataclasses.asdict(value)
        return value

    return {
        'settings': {'pairings': [p.label for p in settings.pairings],
                     'matches': settings.matches, 'half_length_s': settings.half_length_s,
                     'halves': settings.halves, 'seed': settings.seed,
                     'vision': settings.vision},
        'table': [{f.name: cell(line, f.name) for f in dataclasses.fields(line)}
                  for line in table],
        'failures': failed,
        'matches': [{k: v for k, v in by_key[spec.key].items() if k not in MACHINE_FIELDS}
                    for spec in specs if spec.key in by_key],
    }


def results_csv(table: list[PairingResult]) -> str:
    """results.csv: the table's columns, one row per pairing, as plain numbers: played and
    matches, wins, draws and losses apart, each mean and its t half width apart, the bootstrap's
    low and high; an empty cell where the table has '-' or no ±. Floats are written as Python's
    shortest exact repr, so the file is the same wherever the table is."""
    header = ['pairing', 'played', 'matches', 'wins', 'draws', 'losses']
    for name in _with_bootstrap(list(MEAN_NAMES), BOOTSTRAP_COLUMN[0]):
        header += ([f'{name}_low', f'{name}_high'] if name == BOOTSTRAP_COLUMN[0]
                   else [f'{name}_mean', f'{name}_half_width_95'])
    header.append('failed')
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator='\n')
    writer.writerow(header)
    for line in table:
        cells = [line.pairing, line.played, line.matches, line.wins, line.draws, line.losses]
        for value in _with_bootstrap([getattr(line, name) for name in MEAN_NAMES],
                                     line.goal_difference_bootstrap):
            if value is None:
                cells += [None, None]
            elif isinstance(value, intervals.BootstrapInterval):
                cells += [value.low, value.high]
            else:
                cells += [value.mean, value.half_width]
        cells.append(line.failed)
        writer.writerow(['' if c is None else c for c in cells])
    return buffer.getvalue()


def results_plot(settings: TournamentSettings, table: list[PairingResult], path: Path) -> None:
    """results.png: per pairing, the mean goals for and against with their 95 % t intervals
    (left), and the mean goal difference with its t interval and its bootstrap interval (right);
    a mean without an interval is a point without a bar, a pairing that played none, none."""
    # Imported here only: the workers that import this module to play need no matplotlib. A
    # bare Figure saves through Agg by the file's suffix, without pyplot's global backend.
    from matplotlib.figure import Figure

    figure = Figure(figsize=(max(8.0, 3.2 * len(table) + 3.0), 4.5), layout='constrained')
    goals, difference = figure.subplots(1, 2)
    positions = list(range(len(table)))
    labels = [f'{line.pairing}\n({line.played} played)' for line in table]

    def points(axes, values, offset, colour, label):
        means = [math.nan if v is None else v.mean for v in values]
        errors = [0.0 if v is None or v.half_width is None else v.half_width for v in values]
        axes.errorbar([p + offset for p in positions], means, yerr=errors, fmt='o', capsize=4,
                      color=colour, label=label)

    points(goals, [line.goals_for for line in table], -0.12, 'tab:blue', 'goals for (ours)')
    points(goals, [line.goals_against for line in table], 0.12, 'tab:red', 'goals against')
    goals.set_ylabel('goals per match (mean ± 95 % t interval)')
    points(difference, [line.goal_difference for line in table], -0.1, 'tab:purple',
           'mean ± 95 % t interval')
    for position, line in enumerate(table):
        interval = line.goal_difference_bootstrap
        if interval is not None:
            difference.vlines(position + 0.1, interval.low, interval.high, colors='tab:green',
                              linewidth=4, label='95 % bootstrap' if position == 0 else None)
    difference.axhline(0.0, color='grey', linewidth=0.8)
    difference.set_ylabel('goal difference per match (ours - theirs)')
    for axes in (goals, difference):
        axes.set_xticks(positions, labels)
        axes.set_xlim(-0.5, len(table) - 0.5)
        axes.grid(axis='y', alpha=0.3)
        axes.legend()
    figure.suptitle(f'{settings.matches} matches per pairing, {settings.halves} x '
                    f'{settings.half_length_s:g} s, vision {settings.vision}, '
                    f'seed {settings.seed}')
    figure.savefig(path, dpi=100)
