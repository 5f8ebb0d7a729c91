"""Play one match of the whole graph: start every node, supervise, record, report (no ROS launch).

    scripts/match.py [--config FILE] [--half-length-s S] [--opponents chaser] [--seed N] ...

Starts the simulator, camera, referee, opponents, vision, MAPS, RF and the five robot nodes as
separate processes on one ROS domain (localhost-only discovery), serves the Foxglove live view
(live.py: ws://127.0.0.1:8765 unless --live-port or --no-live), waits until every node is up (exit
code 2 if the graph never comes up), prints the match clock and score as it goes and a warning line
when a robot misses its loop rates, restarts any node that dies (one that exits right after
starting five times in a row is given up, and the match ends as failed: exit 2 during start-up, 1
during play), and ends at full time. Ctrl-C or SIGTERM stops it cleanly (every node stopped, the
MCAP closed, the report written, no process or hardware block left behind) with exit code 130 or
143; signals during that stop are ignored. If the recording stops (the monitor thread died or the
recorder failed: no clock, no score, a truncated MCAP) the match ends at once with exit code 1. A
failed or stopped match's reason is logged and heads summary.md. The output folder gets match.mcap,
summary.md/json, score.txt, trails.png, flood_fill.png, camera.mp4 (the camera view with the
overlay, H.264), goal_highlight.gif (around the first goal, if any), processes.json and logs/.
"""
import argparse
import logging
import os
import signal
import sys
import time
from pathlib import Path

from roboroos_bringup import hang_watch, variants
from roboroos_bringup.flag_types import at_least, within
from roboroos_bringup.live import (
    DEFAULT_PORT,
    SCENE_RATE_HZ,
    LivePortBusy,
    LiveServer,
    ScenePublisher,
    start_live_server,
)
from roboroos_bringup.match_config import (
    FLAGS,
    MatchConfigError,
    add_flag,
    build_node_specs,
    default_config_path,
    flag_defaults,
    load_config,
    name_the_flags,
    validate_nodes,
    with_overrides,
)
from roboroos_bringup.monitor import MonitorThread, stage_name
from roboroos_bringup.recorder import McapRecorder
from roboroos_bringup.report import write_report
from roboroos_bringup.summary import format_table
from roboroos_bringup.supervisor import Supervisor
from roboroos_bringup.video import VIDEO_NAME, Mp4Writer
from roboroos_common import allocator
from roboroos_common.vocabulary import Stage

LOG = logging.getLogger('roboroos.match')
MIN_COGNITIVE_RATE_HZ = 20.0   # 25 Hz packets less the injected losses and dropped frames
MIN_SCHEMA_RATE_HZ = 950.0
MIN_VISION_RATE_HZ = 22.0
MIN_REAL_TIME_FACTOR = 0.99
STATUS_SILENCE_S = 1.0
MAX_DOMAIN_ID = 232    # the DDS port arithmetic's limit (ROS 2 docs: 0..101 is always safe)


def build_parser() -> argparse.ArgumentParser:
    """scripts/match.py's flags, each with its unit, range and default in the help."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--config', type=Path, default=default_config_path(),
                        help='match config file (YAML); default the match.yaml of make match')
    parser.add_argument('--out', type=Path, help='output folder; default out/match_<time>')
    parser.add_argument('--variant', help=variants.VARIANT_HELP)
    parser.add_argument('--domain-id', type=within(int, 0, MAX_DOMAIN_ID),
                        help=f'ROS domain of the match (no unit, 0..{MAX_DOMAIN_ID}); default '
                             '1 + the process id modulo 100')
    parser.add_argument('--wall-limit-s', type=at_least(float, 1.0),
                        help='stop after this long whatever the referee says (s, >= 1); '
                             'default 3x the playing time + 120 s')
    parser.add_argument('--live', action=argparse.BooleanOptionalAction, default=True,
                        help='serve the Foxglove live view (ws://127.0.0.1:<port>); default '
                             'on, --no-live for none')
    parser.add_argument('--live-port', type=within(int, 0, 65535),
                        help=f'TCP port of the live view (no unit, 0..65535; 0: any free '
                             f'port); default {DEFAULT_PORT}, or a free port if that one is '
                             'taken')
    settings = parser.add_argument_group(
        'settings', 'each overrides the config file; unset, the file (or the node default) '
        "holds: the defaults shown are the default config's")
    defaults = flag_defaults(load_config(default_config_path()))
    for flag in FLAGS:
        add_flag(settings, flag.name, flag.kind, flag.help, defaults.get(flag.name))
    return parser


def parse_args(argv):
    return build_parser().parse_args(argv)


class StopSignals:
    """SIGINT and SIGTERM only note that the match must stop; the loops poll `requested`.

    No exception is ever raised into whatever the main thread is doing (rclpy, the supervisor
    stopping nodes, a finally block): a KeyboardInterrupt from a second Ctrl-C in the middle of
    the stop used to end match.py halfway through it, with nodes left running, the monitor's
    executor never shut down (Fatal Python error: Aborted at exit) and the MCAP never closed.
    A signal before the stop begins stops the match; any signal once it has begun (a second
    Ctrl-C, or a first one after full time) is noted and ignored, the stop under way being bounded
    by itself (Supervisor.stop_all). The handler only stores numbers: logging or printing from it
    could re-enter a stream the main thread is writing.
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self, started_monotonic_s: float):
        self._started_s = started_monotonic_s
        self.signum: int | None = None
        self.at_s: float | None = None            # seconds after started_monotonic_s
        self.ignored: list[tuple[int, float]] = []
        self._stopping = False
        self._previous = {signum: signal.signal(signum, self._on_signal)
                          for signum in self.SIGNALS}

    def _on_signal(self, signum, frame) -> None:
        at_s = time.monotonic() - self._started_s
        if self.signum is None and not self._stopping:
            self.signum, self.at_s = signum, at_s
        else:
            self.ignored.append((signum, at_s))

    @property
    def requested(self) -> bool:
        return self.signum is not None

    def begin_stop(self) -> None:
        """From now on signals are ignored (the stop is under way)."""
        self._stopping = True

    def exit_code(self) -> int:
        """The shell's code for a process ended by the signal: 128 + its number (130, 143)."""
        return 128 + self.signum

    def reason(self, phase: str) -> str:
        return f'stopped by {signal.Signals(self.signum).name} at {self.at_s:.1f} s ({phase})'

    def restore(self) -> None:
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)


def main(argv=None) -> int:
    started_s = time.monotonic()
    allocator.keep_freed_blocks()        # the monitor's images and video frames (allocator.py)
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        config = with_overrides(variants.with_variant(load_config(args.config),
                                                      variants.load_variant(args.variant)
                                                      if args.variant else {}),
                                {flag.name: getattr(args, flag.name)
                                 for flag in FLAGS})
        specs = validate_nodes(build_node_specs(config, run_id='m'))
    except variants.VariantError as error:
        print(f'match: --variant: {error}', file=sys.stderr)
        return 2
    except MatchConfigError as error:
        print(f'match: {name_the_flags(str(error))}', file=sys.stderr)
        return 2
    domain_id = args.domain_id if args.domain_id is not None else 1 + os.getpid() % 100
    out_dir = args.out or Path('out') / time.strftime('match_%Y%m%d_%H%M%S')
    out_dir.mkdir(parents=True, exist_ok=True)
    logging.basicConfig(level=logging.INFO, format='%(asctime)s %(message)s', datefmt='%H:%M:%S',
                        handlers=[logging.StreamHandler(sys.stdout),
                                  logging.FileHandler(out_dir / 'match.log')])
    os.environ['ROS_DOMAIN_ID'] = str(domain_id)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    specs = validate_nodes(build_node_specs(config, run_id=f'm{domain_id}'))
    playing_s = config.param('referee', 'half_length_s') * config.param('referee', 'halves')
    wall_limit_s = args.wall_limit_s or (playing_s * 3 + 120)
    LOG.info('match on ROS domain %d, %d nodes, output %s', domain_id, len(specs), out_dir)
    LOG.info('settings: %s', config.settings)
    for spec in specs:
        LOG.info('%s: %s', spec.key, spec.params)
    server = None
    if args.live:
        try:
            server = start_live_server(args.live_port)
        except LivePortBusy as error:
            print(f'match: --live-port {args.live_port}: {error} (another match? --live-port 0 '
                  'takes a free port, --no-live serves none)', file=sys.stderr)
            return 2
        LOG.info('live view: %s (Foxglove: Open connection, Foxglove WebSocket; layout '
                 'docs/foxglove_layout.json)', server.url)

    stop = StopSignals(started_s)
    try:
        return _run(config, specs, domain_id, out_dir, wall_limit_s, stop, server)
    finally:
        stop.restore()
        if server is not None:
            server.stop()


def _run(config, specs, domain_id: int, out_dir: Path, wall_limit_s: float,
         stop: StopSignals, server: LiveServer | None) -> int:
    """Start, supervise and stop the match, then write its report; returns the exit code."""
    settings = config.settings
    robot_count = sum(1 for s in specs if s.package == 'roboroos_robot')
    supervisor = Supervisor(specs, domain_id, out_dir)
    recorder = McapRecorder(out_dir / 'match.mcap')
    monitor = None
    code = 0
    failure = None
    phase = 'during start-up'
    try:
        supervisor.start_all()
        scene = (ScenePublisher(recorder if settings.record_scene else None, server,
                                SCENE_RATE_HZ)
                 if settings.record_scene or server is not None else None)
        monitor = MonitorThread(domain_id, recorder, robot_count, settings.record_images,
                                Mp4Writer(out_dir / VIDEO_NAME, settings.video_rate_hz), scene)
        failure = _wait_for_graph(monitor, supervisor, specs, settings.startup_timeout_s, stop)
        if failure is not None:
            code = 2
        elif not stop.requested:
            phase = 'during play'
            failure = _play(monitor, supervisor, wall_limit_s, stop,
                            hang_watch.pipeline(robot_count))
    finally:
        stop.begin_stop()
        stopped = failure is None and stop.requested
        if stopped:
            failure = stop.reason(phase)
            code = stop.exit_code()
            LOG.warning('%s: stopping every node', failure)
        recording_failure = monitor.failure if monitor is not None else None
        if recording_failure is not None and (failure is None or stopped):
            failure = '; '.join(filter(None, (failure, f'recording stopped: {recording_failure}')))
        cpu = supervisor.stop_all()
        video_path, highlight_at_s, camera_images = None, None, 0
        if monitor:
            monitor.close()
            video_path, highlight_at_s = monitor.node.recording.close_video()
            camera_images = monitor.node.recording.camera_images_seen
        recorder.close()
        supervisor.remove_dds_leftovers()    # every participant of the match is gone now
    for signum, at_s in stop.ignored:
        LOG.info('%s at %.1f s ignored: the match was already stopping',
                 signal.Signals(signum).name, at_s)
    if failure is not None:
        code = code or 1
        LOG.error('match failed: %s', failure)
    summary = write_report(out_dir, recorder.path, robot_count, cpu, supervisor.restarts(),
                           supervisor.events, video_path, highlight_at_s, camera_images,
                           f'roboroos match, seed {settings.seed}, opponents '
                           f'{config.param("opponents", "strategy")}', failure)
    print(format_table(summary))
    LOG.info('report in %s', out_dir)
    return code


def _wait_for_graph(monitor, supervisor, specs, timeout_s: float,
                    stop: StopSignals) -> str | None:
    """None once every node is up or a stop was asked for; otherwise why the match cannot
    start."""
    expected = {s.fully_qualified_name for s in specs}
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if stop.requested:
            return None
        supervisor.poll()
        if supervisor.failure is not None:
            return f'a node could not start: {supervisor.failure}'
        if monitor.failure is not None:
            return f'recording stopped during start-up: {monitor.failure}'
        missing = expected - monitor.node_names()
        if not missing:
            LOG.info('all %d nodes are up', len(expected))
            return None
        time.sleep(0.5)
    return (f'graph did not come up in {timeout_s:.0f} s; missing nodes: '
            + ', '.join(sorted(missing)))


def _play(monitor, supervisor, wall_limit_s: float, stop: StopSignals,
          watched: tuple[hang_watch.Watched, ...]) -> str | None:
    """Supervise until full time, the wall-clock limit or a stop signal, killing the watched
    nodes that hang; a reason if the match cannot go on (the monitor stopped recording: no
    clock, no score, a truncated MCAP)."""
    started = time.monotonic()
    next_progress = started
    hang_kills: dict[str, int] = {}
    while time.monotonic() - started < wall_limit_s:
        if stop.requested:
            return None
        supervisor.poll()
        if supervisor.failure is not None:
            return f'a node could not stay up: {supervisor.failure}'
        if monitor.failure is not None:
            return f'recording stopped: {monitor.failure}'
        view = monitor.node.snapshot()
        now = time.monotonic()
        _kill_hung(watched, view, supervisor, hang_kills, now)
        if now >= next_progress:
            next_progress = now + 1.0
            _print_progress(now - started, view)
        if view.referee is not None and view.referee.stage == Stage.FULL_TIME:
            LOG.info('full time')
            return None
        time.sleep(0.2)
    LOG.warning('wall-clock limit of %.0f s reached before full time', wall_limit_s)
    return None


def _kill_hung(watched, view, supervisor, kills: dict, now_s: float) -> None:
    """Each watched node running but silent while its input flows: killed, the supervisor
    restarts it (hang_watch.py says why); kills counts them per node."""
    for entry, quiet_s in list(hang_watch.hung_nodes(watched, view.heard_s,
                                                     supervisor.started_at, kills, now_s)):
        kills[entry.node] = kills.get(entry.node, 0) + 1
        supervisor.kill(entry.node, f'sent no {entry.what} for {quiet_s:.1f} s while its input '
                        f'{entry.input_topic} came (kill {kills[entry.node]} of at most '
                        f'{hang_watch.MAX_KILLS})')


def _print_progress(elapsed_s: float, view) -> None:
    referee = view.referee
    if referee is None:
        LOG.info('[%6.1f s] waiting for the referee', elapsed_s)
    else:
        LOG.info('[%6.1f s] half %d  %3d s left  %-9s ours %d : %d theirs', elapsed_s,
                 referee.half, referee.time_left.sec, stage_name(referee.stage),
                 referee.score_ours, referee.score_theirs)
    problems = []
    now = time.monotonic()
    for robot_id, status in sorted(view.status.items()):
        if now - view.status_time[robot_id] > STATUS_SILENCE_S:
            problems.append(f'robot_{robot_id} silent for {now - view.status_time[robot_id]:.1f} s')
        elif status.cognitive_rate_hz < MIN_COGNITIVE_RATE_HZ:
            problems.append(f'robot_{robot_id} cognitive {status.cognitive_rate_hz:.1f} Hz')
        elif status.schema_rate_hz < MIN_SCHEMA_RATE_HZ:
            problems.append(f'robot_{robot_id} schema {status.schema_rate_hz:.0f} Hz')
    if referee is not None and len(view.vision_arrivals) > 1:
        span_s = view.vision_arrivals[-1] - view.vision_arrivals[0]
        vision_hz = (len(view.vision_arrivals) - 1) / span_s if span_s > 0 else 0.0
        if now - view.vision_arrivals[-1] > STATUS_SILENCE_S:
            problems.append(f'vision silent for {now - view.vision_arrivals[-1]:.1f} s')
        elif span_s > 1.5 and vision_hz < MIN_VISION_RATE_HZ:
            problems.append(f'vision {vision_hz:.1f} frames/s')
    if view.sim_real_time_factor is not None and \
            view.sim_real_time_factor < MIN_REAL_TIME_FACTOR:
        problems.append(f'simulator real-time factor {view.sim_real_time_factor:.3f}')
    if problems:
        LOG.warning('WARNING rates: %s', '; '.join(problems))


if __name__ == '__main__':
    sys.exit(main())
