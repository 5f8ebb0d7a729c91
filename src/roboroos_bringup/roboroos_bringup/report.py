"""What a match leaves behind: summary, trail plots, a flood-fill contour and the match video.

Everything except CPU use and restarts is computed from the MCAP recording, read back with the
mcap_ros2 decoder, so a report that exists proves the recording reads back. Field frame, metres.
"""
import json
import math
from collections import defaultdict
from dataclasses import asdict, dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mcap.reader import make_reader  # noqa: E402
from mcap_ros2.decoder import DecoderFactory  # noqa: E402
from PIL import Image as PilImage  # noqa: E402

from roboroos_bringup.match_config import GRID_ROBOT_ID  # noqa: E402
from roboroos_common import field as geometry  # noqa: E402
from roboroos_common import topics  # noqa: E402
from roboroos_msgs.msg import PlannerCommand, RobotObservation  # noqa: E402

# Messages decoded from MCAP are plain objects without the message constants: use the classes'.
TEAM_OURS = RobotObservation.TEAM_OURS
TEAM_THEIRS = RobotObservation.TEAM_THEIRS

KICK_CASE_TRAVERSE = 1          # RobotStatus.kick_case of the paper's first case: the kick itself
CONTACT_DISTANCE_M = geometry.ROBOT_WIDTH_M + 0.01
KICK_DIRECTION_DELAY_S = 0.3    # ball direction is taken this long after a kick starts


@dataclass
class MatchSummary:
    score_ours: int = 0
    score_theirs: int = 0
    goals: list[str] = field(default_factory=list)
    final_stage: int = 0
    shots: int = 0
    kick_error_deg_median: float | None = None
    kick_error_deg_p95: float | None = None
    collisions_with_opponents: int = 0
    packets_transmitted: int = 0
    packets_received: dict[str, int] = field(default_factory=dict)
    packet_loss_ratio: dict[str, float] = field(default_factory=dict)
    frame_age_ms_median: float | None = None
    frame_age_ms_p95: float | None = None
    cognitive_rate_hz_median: dict[str, float] = field(default_factory=dict)
    schema_rate_hz_median: dict[str, float] = field(default_factory=dict)
    node_cpu_percent: dict[str, float] = field(default_factory=dict)
    total_cpu_percent: float = 0.0
    restarts: dict[str, int] = field(default_factory=dict)
    supervisor_events: list[str] = field(default_factory=list)
    recorded_messages: int = 0
    ball_path_m: float = 0.0
    camera_images: int = 0
    vision_frames: int = 0
    vision_processed_ratio: float | None = None
    sim_real_time_factor_median: float | None = None


def read_recording(path: Path) -> dict[str, list[tuple[int, object]]]:
    """topic -> [(log time ns, decoded message)] in recording order."""
    by_topic = defaultdict(list)
    with open(path, 'rb') as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _, channel, message, decoded in reader.iter_decoded_messages():
            by_topic[channel.topic].append((message.log_time, decoded))
    return by_topic


def stamp_s(stamp) -> float:
    """builtin_interfaces/Time in seconds."""
    return stamp.sec + stamp.nanosec * 1e-9


def _percentile(values, q) -> float | None:
    return float(np.percentile(values, q)) if len(values) else None


def summarise(recording: dict, robot_count: int) -> MatchSummary:
    summary = MatchSummary()
    summary.recorded_messages = sum(len(v) for v in recording.values())
    referee = [m for _, m in recording.get(topics.REFEREE_STATE, [])]
    if referee:
        last = referee[-1]
        summary.score_ours, summary.score_theirs = last.score_ours, last.score_theirs
        summary.final_stage = last.stage
        previous = (0, 0)
        for state in referee:
            if (state.score_ours, state.score_theirs) != previous:
                previous = (state.score_ours, state.score_theirs)
                summary.goals.append(f'half {state.half}, {state.time_left.sec} s left: '
                                     f'{state.last_event} ({previous[0]}:{previous[1]})')

    summary.vision_frames = len(recording.get(topics.VISION_FRAME, []))
    factors = [float(value.value) for _, array in recording.get(topics.DIAGNOSTICS, [])
               for status in array.status for value in status.values
               if value.key == 'real_time_factor']
    summary.sim_real_time_factor_median = _percentile(factors, 50)

    truth = [m for _, m in recording.get(topics.GROUND_TRUTH, [])]
    summary.collisions_with_opponents = _count_contacts(truth)
    balls = np.array([(m.ball.x, m.ball.y) for m in truth]) if truth else np.zeros((0, 2))
    if len(balls) > 1:
        summary.ball_path_m = float(np.sum(np.linalg.norm(np.diff(balls, axis=0), axis=1)))

    sequences = set()
    ages_ms = []
    for robot_id in range(robot_count):
        namespace = topics.robot_namespace(robot_id)
        packets = [m for _, m in recording.get(f'{namespace}/{topics.RF_PACKET}', [])]
        summary.packets_received[namespace] = len(packets)
        sequences.update(p.sequence for p in packets)
        ages_ms.extend(p.frame_age.sec * 1e3 + p.frame_age.nanosec * 1e-6 for p in packets)
        statuses = [m for _, m in recording.get(f'{namespace}/{topics.ROBOT_STATUS}', [])]
        if statuses:
            summary.cognitive_rate_hz_median[namespace] = float(
                np.median([s.cognitive_rate_hz for s in statuses]))
            summary.schema_rate_hz_median[namespace] = float(
                np.median([s.schema_rate_hz for s in statuses]))
    if sequences:
        summary.packets_transmitted = max(sequences) - min(sequences) + 1
        for namespace, count in summary.packets_received.items():
            summary.packet_loss_ratio[namespace] = 1.0 - count / summary.packets_transmitted
    summary.frame_age_ms_median = _percentile(ages_ms, 50)
    summary.frame_age_ms_p95 = _percentile(ages_ms, 95)

    errors = _kick_errors_deg(recording, truth, robot_count)
    summary.shots = len(errors)
    summary.kick_error_deg_median = _percentile(errors, 50)
    summary.kick_error_deg_p95 = _percentile(errors, 95)
    return summary


def _count_contacts(truth: list) -> int:
    """Onsets of contact between one of ours and one of theirs (centre distance)."""
    touching = set()
    onsets = 0
    for frame in truth:
        ours = [r for r in frame.robots if r.team == TEAM_OURS]
        theirs = [r for r in frame.robots if r.team == TEAM_THEIRS]
        now = {(a.id, b.id) for a in ours for b in theirs
               if math.hypot(a.x - b.x, a.y - b.y) < CONTACT_DISTANCE_M}
        onsets += len(now - touching)
        touching = now
    return onsets


def _kick_errors_deg(recording: dict, truth: list, robot_count: int) -> list[float]:
    """Per kick: angle between the ball's direction after the kick and the commanded target."""
    if not truth:
        return []
    truth_times = np.array([stamp_s(m.header.stamp) for m in truth])
    commands = [m for _, m in recording.get(topics.MAPS_COMMANDS, [])]
    command_times = np.array([stamp_s(m.header.stamp) for m in commands])
    errors = []
    for robot_id in range(robot_count):
        statuses = [m for _, m in recording.get(
            f'{topics.robot_namespace(robot_id)}/{topics.ROBOT_STATUS}', [])]
        previous_case = 0
        for status in statuses:
            if status.kick_case == KICK_CASE_TRAVERSE and previous_case != KICK_CASE_TRAVERSE:
                error = _one_kick_error(stamp_s(status.header.stamp), robot_id, truth, truth_times,
                                        commands, command_times)
                if error is not None:
                    errors.append(error)
            previous_case = status.kick_case
    return errors


def _one_kick_error(kick_s, robot_id, truth, truth_times, commands, command_times):
    if not len(command_times):
        return None
    command_list = commands[int(np.clip(np.searchsorted(command_times, kick_s), 0,
                                        len(commands) - 1))]
    target = next(((c.x, c.y) for c in command_list.commands
                   if c.robot_id == robot_id and c.command == PlannerCommand.KICK), None)
    start = int(np.searchsorted(truth_times, kick_s))
    end = int(np.searchsorted(truth_times, kick_s + KICK_DIRECTION_DELAY_S))
    if target is None or end >= len(truth) or start >= end:
        return None
    before, after = truth[start].ball, truth[end].ball
    moved = math.hypot(after.x - before.x, after.y - before.y)
    if moved < 0.05:
        return None   # the ball was not hit
    ball_direction = math.atan2(after.y - before.y, after.x - before.x)
    target_direction = math.atan2(target[1] - before.y, target[0] - before.x)
    return abs(math.degrees(geometry.wrap_angle(ball_direction - target_direction)))


def _draw_field(axes) -> None:
    half_l, half_w = geometry.FIELD_LENGTH_M / 2, geometry.FIELD_WIDTH_M / 2
    axes.add_patch(plt.Rectangle((-half_l, -half_w), 2 * half_l, 2 * half_w,
                                 color=(0.13, 0.44, 0.2), zorder=0))
    for sign in (-1, 1):
        axes.add_patch(plt.Rectangle((sign * half_l if sign > 0 else -half_l -
                                      geometry.GOAL_DEPTH_M, -geometry.GOAL_WIDTH_M / 2),
                                     geometry.GOAL_DEPTH_M, geometry.GOAL_WIDTH_M,
                                     color='0.4', zorder=0))
        axes.add_patch(plt.Rectangle((sign * half_l - (geometry.DEFENCE_AREA_DEPTH_M
                                                       if sign > 0 else 0),
                                      -geometry.DEFENCE_AREA_WIDTH_M / 2),
                                     geometry.DEFENCE_AREA_DEPTH_M,
                                     geometry.DEFENCE_AREA_WIDTH_M, fill=False,
                                     edgecolor='white', zorder=1))
    axes.set_xlim(-half_l - 0.2, half_l + 0.2)
    axes.set_ylim(-half_w - 0.05, half_w + 0.05)
    axes.set_aspect('equal')
    axes.set_xlabel('x (m), toward the opponent goal')
    axes.set_ylabel('y (m)')


_OUR_COLOURS = ('tab:blue', 'tab:green', 'tab:red', 'tab:purple', 'tab:cyan')
_PLACEMENT_JUMP_M = 0.15   # farther than anything moves between two ground-truth samples


def _continuous_segments(points: np.ndarray) -> list[np.ndarray]:
    """Split a trail where an object was placed by hand (a jump), so no line crosses the field."""
    if len(points) < 2:
        return [points]
    jumps = np.nonzero(np.linalg.norm(np.diff(points, axis=0), axis=1) > _PLACEMENT_JUMP_M)[0]
    return [segment for segment in np.split(points, jumps + 1) if len(segment) > 1]


def plot_trails(recording: dict, path: Path, title: str) -> None:
    """Robot and ball trails over the field from ground truth (the paper's Figures 5 and 6)."""
    truth = [m for _, m in recording.get(topics.GROUND_TRUTH, [])]
    trails = defaultdict(list)
    for frame in truth:
        for robot in frame.robots:
            trails[(robot.team, robot.id)].append((robot.x, robot.y))
        trails['ball'].append((frame.ball.x, frame.ball.y))
    figure, axes = plt.subplots(figsize=(10, 6))
    _draw_field(axes)
    for key, points in sorted(trails.items(), key=str):
        if key == 'ball':
            style = {'color': 'orange', 'lw': 1.2, 'label': 'ball'}
        elif key[0] == TEAM_OURS:
            style = {'color': _OUR_COLOURS[key[1] % len(_OUR_COLOURS)], 'lw': 1.0,
                     'label': f'robot {key[1]}'}
        else:
            style = {'color': '0.85', 'lw': 0.6, 'ls': '--'}
        for segment in _continuous_segments(np.array(points)):
            axes.plot(segment[:, 0], segment[:, 1], **style)
            style.pop('label', None)
    axes.set_title(title)
    if trails:
        axes.legend(loc='upper right', fontsize=7)
    figure.savefig(path, dpi=110, bbox_inches='tight')
    plt.close(figure)


def plot_flood_fill(recording: dict, path: Path, robot_id: int = GRID_ROBOT_ID) -> bool:
    """Contour of one robot's flood-fill grid half way through the match (paper Figure 4)."""
    grids = [m for _, m in recording.get(
        f'{topics.robot_namespace(robot_id)}/{topics.ROBOT_GRID}', [])]
    if not grids:
        return False
    grid = grids[len(grids) // 2]
    values = np.array(grid.data, dtype=float).reshape(grid.info.height, grid.info.width)
    values[values < 0] = np.nan
    figure, axes = plt.subplots(figsize=(10, 6))
    xs = np.linspace(-geometry.FIELD_LENGTH_M / 2, geometry.FIELD_LENGTH_M / 2,
                     grid.info.width + 1)
    ys = np.linspace(-geometry.FIELD_WIDTH_M / 2, geometry.FIELD_WIDTH_M / 2,
                     grid.info.height + 1)
    mesh = axes.pcolormesh(xs, ys, values, cmap='viridis_r', shading='flat')
    centres_x, centres_y = (xs[:-1] + xs[1:]) / 2, (ys[:-1] + ys[1:]) / 2
    axes.contour(centres_x, centres_y, values, levels=12, colors='white', linewidths=0.5)
    figure.colorbar(mesh, ax=axes, label='flood-fill value (0 = goal cell, 100 = obstacle)')
    axes.set_aspect('equal')
    axes.set_title(f'robot {robot_id}: occupancy grid and flood fill (paper Figure 4)')
    figure.savefig(path, dpi=110, bbox_inches='tight')
    plt.close(figure)
    return True


def write_video(frames: list, path: Path, rate_hz: float) -> bool:
    if not frames:
        return False
    # a full palette per frame keeps the marker and ball colours a person tells robots apart by
    images = [PilImage.fromarray(f).quantize(colors=256, method=PilImage.Quantize.FASTOCTREE)
              for f in frames]
    images[0].save(path, save_all=True, append_images=images[1:],
                   duration=int(1000 / rate_hz), loop=0, optimize=False)
    return True


def format_table(summary: MatchSummary) -> str:
    """The summary as a Markdown table a person reads after the match."""
    rows = [('final score (ours : theirs)', f'{summary.score_ours} : {summary.score_theirs}'),
            ('goals', '; '.join(summary.goals) or 'none'),
            ('shots (kicks started)', summary.shots),
            ('kick direction error median / p95 (deg)',
             _fmt(summary.kick_error_deg_median) + ' / ' + _fmt(summary.kick_error_deg_p95)),
            ('collisions with opponents', summary.collisions_with_opponents),
            ('ball path length (m)', f'{summary.ball_path_m:.2f}'),
            ('packets transmitted', summary.packets_transmitted),
            ('packet loss per robot', ', '.join(f'{k} {v:.1%}' for k, v in
                                                sorted(summary.packet_loss_ratio.items()))),
            ('frame age in packets median / p95 (ms)',
             _fmt(summary.frame_age_ms_median) + ' / ' + _fmt(summary.frame_age_ms_p95)),
            ('vision frames / camera images', f'{summary.vision_frames} / '
             f'{summary.camera_images} ({_fmt_ratio(summary.vision_processed_ratio)})'),
            ('simulator real-time factor median', _fmt(summary.sim_real_time_factor_median, 3)),
            ('cognitive loop rate median (Hz)', _fmt_map(summary.cognitive_rate_hz_median)),
            ('schema loop rate median (Hz)', _fmt_map(summary.schema_rate_hz_median)),
            ('CPU per node (% of one core)', _fmt_map(summary.node_cpu_percent)),
            ('CPU of the graph (% of one core, 200 % = both)', f'{summary.total_cpu_percent:.0f}'),
            ('node restarts', _fmt_map(summary.restarts) or 'none'),
            ('messages recorded', summary.recorded_messages)]
    lines = ['| what | value |', '|---|---|']
    lines += [f'| {name} | {value} |' for name, value in rows]
    return '\n'.join(lines) + '\n'


def _fmt(value, digits: int = 1) -> str:
    return '-' if value is None else f'{value:.{digits}f}'


def _fmt_ratio(value) -> str:
    return '-' if value is None else f'{value:.1%}'


def _fmt_map(values: dict) -> str:
    return ', '.join(f'{k.strip("/")} {v:.0f}' if isinstance(v, float) else f'{k} {v}'
                     for k, v in sorted(values.items()))


def write_report(out_dir: Path, recording_path: Path, robot_count: int, cpu: dict,
                 restarts: dict, events: list, frames: list, video_rate_hz: float,
                 camera_images: int, title: str) -> MatchSummary:
    recording = read_recording(recording_path)
    summary = summarise(recording, robot_count)
    summary.camera_images = camera_images
    if camera_images:
        summary.vision_processed_ratio = summary.vision_frames / camera_images
    summary.node_cpu_percent = cpu
    summary.total_cpu_percent = float(sum(cpu.values()))
    summary.restarts = {k: v for k, v in restarts.items() if v}
    summary.supervisor_events = events
    (out_dir / 'summary.json').write_text(json.dumps(asdict(summary), indent=2))
    (out_dir / 'summary.md').write_text(f'# {title}\n\n' + format_table(summary))
    (out_dir / 'score.txt').write_text(f'{summary.score_ours} {summary.score_theirs}\n')
    plot_trails(recording, out_dir / 'trails.png', title)
    plot_flood_fill(recording, out_dir / 'flood_fill.png')
    write_video(frames, out_dir / 'camera.gif', video_rate_hz)
    return summary
