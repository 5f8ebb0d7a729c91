"""scripts/arena.py: one match in simulated time, the same settings and output as a match.

    scripts/arena.py [--config FILE] [--seed N] [--opponents chaser] [--half-length-s S] ...
    scripts/arena.py --opponent-team paper --vision model    # team against team

Takes the match's config file and flags (roboroos_bringup.match_config: every scripts/match.py
setting) plus the arena's own (config.ArenaSettings), refuses a bad value before anything runs
(exit 2, the node and field named), plays the match (engine.Arena) with a progress line every 5
simulated seconds, and leaves the folder scripts/match.py leaves: match.mcap, summary.md/json,
score.txt, trails.png, flood_fill.png, camera.mp4, goal_highlight.gif (with a goal);
summary.json also carries the ground truth's SHA-256 (identical for the same config and seed on
any machine) and arena.json the simulated and CPU seconds.
"""
import argparse
import dataclasses
import json
import logging
import sys
import time
from collections.abc import Callable
from pathlib import Path

from roboroos_bringup.flag_types import within
from roboroos_bringup.live import LivePortBusy, LiveServer
from roboroos_bringup.match_config import (
    FLAGS,
    MatchConfigError,
    add_flag,
    default_config_path,
    flag_defaults,
    load_config,
    name_the_flags,
    with_overrides,
)
from roboroos_bringup.monitor import stage_name
from roboroos_bringup.report import write_report
from roboroos_bringup.summary import format_table
from roboroos_bringup.variants import VARIANT_HELP, VariantError, load_variant, with_variant
from roboroos_bringup.video import VIDEO_NAME, Mp4Writer
from roboroos_common import allocator, collector

from .config import ARENA_FLAGS, ArenaSettings, arena_config
from .engine import Arena
from .recording import ArenaRecording
from .teams import TEAM_NODES

LOG = logging.getLogger('roboroos.arena')
PROGRESS_PERIOD_S = 5.0
ARENA_NAMES = tuple(f.name for f in ARENA_FLAGS)


def build_parser() -> argparse.ArgumentParser:
    """scripts/arena.py's flags: scripts/match.py's settings and the arena's own, each with its
    unit and default in the help."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--config', type=Path, default=default_config_path(),
                        help='match config file (YAML); default the match.yaml of make match')
    parser.add_argument('--out', type=Path, help='output folder; default out/arena_<time>')
    parser.add_argument('--quiet', action='store_true', help='no progress lines')
    parser.add_argument('--variant', help=VARIANT_HELP)
    parser.add_argument('--opponent-team', metavar='VARIANT',
                        help="team against team: a second roboroos team plays theirs instead of "
                             "the scripted opponents, with this variant ('paper', 'improved' or "
                             f"a YAML file of {', '.join(TEAM_NODES)} parameters; docs/arena.md); "
                             'default none')
    parser.add_argument('--live-port', type=within(int, 0, 65535),
                        help='serve the Foxglove live view on ws://127.0.0.1:<port> as the match '
                             'plays, at the arena\'s pace (no unit, 0..65535; 0: any free port); '
                             'default none')
    settings = parser.add_argument_group(
        'match settings', 'each overrides the config file; unset, the file (or the node '
        "default) holds: the defaults shown are the default config's")
    defaults = flag_defaults(load_config(default_config_path()))
    for flag in FLAGS:
        add_flag(settings, flag.name, flag.kind, flag.help, defaults.get(flag.name))
    arena = parser.add_argument_group('arena settings', 'the latencies the graph incurs for '
                                      'real, and the vision mode (docs/arena.md)')
    for f in ARENA_FLAGS:
        add_flag(arena, f.name, type(f.default), f.metadata['help'], f.default)
    return parser


def parse_args(argv):
    return build_parser().parse_args(argv)


def build_config(args):
    """The ArenaConfig of parsed arguments. Raises MatchConfigError naming the bad value."""
    try:
        ours = load_variant(args.variant) if args.variant is not None else {}
    except VariantError as error:
        raise MatchConfigError(f'arena: variant: {error}') from error
    match = with_overrides(with_variant(load_config(args.config), ours),
                           {flag.name: getattr(args, flag.name) for flag in FLAGS})
    changes = {f.name: getattr(args, f.name) for f in ARENA_FLAGS
               if getattr(args, f.name) is not None}
    second_team = None
    if args.opponent_team is not None:
        if args.opponents is not None:
            raise MatchConfigError('arena: opponent_team: the second team plays theirs; '
                                   '--opponents (a scripted strategy) cannot be given with it')
        try:
            second_team = load_variant(args.opponent_team)
        except VariantError as error:
            raise MatchConfigError(f'arena: opponent_team: {error}') from error
    return arena_config(match, dataclasses.replace(ArenaSettings(), **changes),
                        second_team=second_team)


def opponents_label(config) -> str:
    """Who theirs are: the scripted strategy, or the second team."""
    if config.second_team is not None:
        return 'a second roboroos team'
    return config.nodes.opponents.strategy if config.nodes.opponents is not None else 'none'


def play(config, out_dir: Path, progress: bool = True, server: LiveServer | None = None,
         each_second: Callable[[float], None] | None = None):
    """Play one match into out_dir (server: the live view to send the scene to, or None;
    each_second: called with the simulated seconds once a simulated second, as scripts/
    bench_arena.py's speed probe is); returns (summary, engine result, cpu seconds)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    settings = config.match.settings
    recording = ArenaRecording(out_dir / 'match.mcap', len(config.nodes.robots),
                               settings.record_images,
                               Mp4Writer(out_dir / VIDEO_NAME, settings.video_rate_hz),
                               settings.record_scene, server)
    started_cpu_s, started_wall_s = time.process_time(), time.monotonic()
    next_line = [0.0]

    def on_progress(simulated_s: float, state) -> None:
        if each_second is not None:
            each_second(simulated_s)
        if not progress or simulated_s < next_line[0]:
            return
        next_line[0] = simulated_s + PROGRESS_PERIOD_S
        wall_s = time.monotonic() - started_wall_s
        LOG.info('[%6.1f s simulated, %5.1f s wall, %4.1fx] half %d  %5.1f s left  %-9s '
                 'ours %d : %d theirs', simulated_s, wall_s, simulated_s / max(wall_s, 1e-9),
                 state.half, state.time_left_s, stage_name(state.stage), state.score_ours,
                 state.score_theirs)

    try:
        result = Arena(config, recording.publish, on_progress).run()
    finally:
        recording.close()
        video_path, highlight_at_s = recording.recording.close_video()
    cpu_s = time.process_time() - started_cpu_s
    opponents = opponents_label(config)
    summary = write_report(out_dir, recording.recorder.path, len(config.nodes.robots), {}, {},
                           [], video_path, highlight_at_s,
                           recording.recording.camera_images_seen,
                           f'roboroos arena match, seed {config.seed}, opponents {opponents}',
                           extra={'ground_truth_sha256': result.trail_sha256},
                           messages=recording.messages)
    (out_dir / 'arena.json').write_text(json.dumps({
        'simulated_s': result.simulated_s, 'cpu_s': round(cpu_s, 3),
        'real_time_factor_per_cpu_s': round(result.simulated_s / max(cpu_s, 1e-9), 2),
        'vision': config.settings.vision, 'events': list(result.events)}, indent=2))
    return summary, result, cpu_s


def main(argv=None) -> int:
    allocator.keep_freed_blocks()        # rendered images and the tracker's arrays (allocator.py)
    collector.fewer_collections()        # simulated time: longer collector pauses are free
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        config = build_config(args)
    except MatchConfigError as error:
        print(f'arena: {name_the_flags(str(error), ARENA_NAMES + ("opponent_team", "variant"))}',
              file=sys.stderr)
        return 2
    out_dir = args.out or Path('out') / time.strftime('arena_%Y%m%d_%H%M%S')
    logging.basicConfig(level=logging.INFO, format='%(asctime)s %(message)s', datefmt='%H:%M:%S',
                        stream=sys.stdout)
    LOG.info('arena match, seed %d, output %s', config.seed, out_dir)
    server = None
    if args.live_port is not None:
        try:
            server = LiveServer(args.live_port)
        except LivePortBusy as error:
            print(f'arena: --live-port {args.live_port}: {error}', file=sys.stderr)
            return 2
        LOG.info('live view: %s', server.url)
    try:
        summary, result, cpu_s = play(config, out_dir, progress=not args.quiet, server=server)
    finally:
        if server is not None:
            server.stop()
    print(format_table(summary))
    LOG.info('%.1f s simulated in %.1f s of CPU (%.1fx real time); report in %s',
             result.simulated_s, cpu_s, result.simulated_s / max(cpu_s, 1e-9), out_dir)
    return 0
