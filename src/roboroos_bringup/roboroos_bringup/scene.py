"""The match as Foxglove messages: the 3D scene, the robot's flood-fill grid and the plottable
series. One implementation for the live view, the match's MCAP and the arena's (live.py sends
what this builds; monitor.MatchRecording feeds it in both engines). No ROS: it takes plain poses
and numbers, and returns foxglove.messages objects and JSON-able dicts.

Frame 'field' (REP 103): origin at the field centre, x toward the opponent goal, z up from the
table, metres and radians. The scene holds the field (table, walls, goals, defence areas,
centre line), every vision track (ours blue, theirs yellow, a box along the heading with an
arrow and its id; a track vision did not see this frame is drawn faint), each of our robots'
frame-age-compensated pose from its status (a red arrow beside the vision pose), the ball, each
robot's MAPS command (a line to a GOTO cell's centre, an arrow to a KICK target) and a ring
around the kicker (the robot with the KICK command: "at any one time there is only one kicking
player", paper 2.3).
"""
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from foxglove import messages as fm

from roboroos_bringup.video import OverlayCommand, command_target_m
from roboroos_common import field as geometry
from roboroos_common.vocabulary import CommandKind, Team

FRAME_ID = 'field'
ROBOT_HEIGHT_M = 0.08
_OURS_RGB = (0.15, 0.35, 0.95)
_THEIRS_RGB = (0.95, 0.85, 0.1)
_COMPENSATED = fm.Color(r=0.9, g=0.1, b=0.1, a=0.9)
_BALL = fm.Color(r=1.0, g=0.45, b=0.0, a=1.0)
_WHITE = fm.Color(r=1.0, g=1.0, b=1.0, a=1.0)
_GOTO = fm.Color(r=0.8, g=0.8, b=0.8, a=0.9)
_KICK = fm.Color(r=1.0, g=0.0, b=1.0, a=1.0)


@dataclass(frozen=True)
class Track:
    """One robot as vision tracks it: seen False when not detected in this frame."""

    team: Team
    robot_id: int
    x_m: float
    y_m: float
    heading_rad: float
    seen: bool = True


@dataclass(frozen=True)
class SceneState:
    """What the scene shows at one moment.

    compensated: our robot id -> (x m, y m, heading rad) its status reports (vision pose
    moved forward over the frame age, paper 3.3).
    """

    tracks: Sequence[Track]
    ball_xy_m: tuple[float, float] | None
    commands: Sequence[OverlayCommand]
    compensated: Mapping[int, tuple[float, float, float]]


def timestamp(time_ns: int) -> fm.Timestamp:
    return fm.Timestamp(sec=time_ns // 1_000_000_000, nsec=time_ns % 1_000_000_000)


def _pose(x_m: float, y_m: float, z_m: float = 0.0, yaw_rad: float = 0.0) -> fm.Pose:
    return fm.Pose(position=fm.Vector3(x=x_m, y=y_m, z=z_m),
                   orientation=fm.Quaternion(x=0.0, y=0.0, z=math.sin(yaw_rad / 2),
                                             w=math.cos(yaw_rad / 2)))


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) and abs(v) < 100.0 for v in values)


def _box(x_m, y_m, length_m, width_m, height_m, colour, z_m=None) -> fm.CubePrimitive:
    return fm.CubePrimitive(pose=_pose(x_m, y_m, height_m / 2 if z_m is None else z_m),
                            size=fm.Vector3(x=length_m, y=width_m, z=height_m), color=colour)


def _line(points: Sequence[tuple[float, float]], colour, loop: bool = False,
          thickness_px: float = 2.0) -> fm.LinePrimitive:
    kind = fm.LinePrimitiveLineType.LineLoop if loop else fm.LinePrimitiveLineType.LineStrip
    return fm.LinePrimitive(type=kind, pose=_pose(0.0, 0.0), thickness=thickness_px,
                            scale_invariant=True, color=colour,
                            points=[fm.Point3(x=x, y=y, z=0.002) for x, y in points])


def field_entity(stamp: fm.Timestamp) -> fm.SceneEntity:
    """The table, its walls, the goals, the defence areas and the centre line."""
    half_l, half_w = geometry.HALF_LENGTH_M, geometry.HALF_WIDTH_M
    wall_t, wall_h = geometry.WALL_THICKNESS_M, geometry.WALL_HEIGHT_M
    goal_w, goal_d = geometry.GOAL_WIDTH_M, geometry.GOAL_DEPTH_M
    wall = fm.Color(r=0.9, g=0.9, b=0.9, a=1.0)
    cubes = [_box(0.0, 0.0, 2 * half_l, 2 * half_w, 0.004, fm.Color(r=0.1, g=0.45, b=0.2, a=1.0),
                  z_m=-0.002)]
    for sign in (-1, 1):
        cubes.append(_box(0.0, sign * (half_w + wall_t / 2), 2 * half_l + 2 * wall_t, wall_t,
                          wall_h, wall))
        side_w = half_w - goal_w / 2               # end wall beside each goal post
        for post in (-1, 1):
            cubes.append(_box(sign * (half_l + wall_t / 2), post * (goal_w / 2 + side_w / 2),
                              wall_t, side_w, wall_h, wall))
        cubes.append(_box(sign * (half_l + goal_d / 2), 0.0, goal_d, goal_w, 0.004,
                          fm.Color(r=0.45, g=0.45, b=0.45, a=1.0)))
        cubes.append(_box(sign * (half_l + goal_d + wall_t / 2), 0.0, wall_t, goal_w, wall_h,
                          wall))
    lines = [_line([(0.0, -half_w), (0.0, half_w)], _WHITE)]
    depth, width = geometry.DEFENCE_AREA_DEPTH_M, geometry.DEFENCE_AREA_WIDTH_M
    for sign in (-1, 1):
        inner = sign * (half_l - depth)
        lines.append(_line([(sign * half_l, -width / 2), (inner, -width / 2),
                            (inner, width / 2), (sign * half_l, width / 2)], _WHITE))
    return fm.SceneEntity(timestamp=stamp, frame_id=FRAME_ID, id='field', cubes=cubes,
                          lines=lines)


def _robot_entity(track: Track, stamp: fm.Timestamp) -> fm.SceneEntity:
    red, green, blue = _OURS_RGB if track.team == Team.OURS else _THEIRS_RGB
    colour = fm.Color(r=red, g=green, b=blue, a=1.0 if track.seen else 0.3)
    name = f'{"ours" if track.team == Team.OURS else "theirs"} {track.robot_id}'
    heading = track.heading_rad if math.isfinite(track.heading_rad) else 0.0
    box = fm.CubePrimitive(pose=_pose(track.x_m, track.y_m, ROBOT_HEIGHT_M / 2, heading),
                           size=fm.Vector3(x=geometry.ROBOT_LENGTH_M, y=geometry.ROBOT_WIDTH_M,
                                           z=ROBOT_HEIGHT_M), color=colour)
    arrow = fm.ArrowPrimitive(pose=_pose(track.x_m, track.y_m, ROBOT_HEIGHT_M + 0.01, heading),
                              shaft_length=0.09, shaft_diameter=0.012, head_length=0.04,
                              head_diameter=0.03, color=_WHITE)
    label = fm.TextPrimitive(pose=_pose(track.x_m, track.y_m, ROBOT_HEIGHT_M + 0.08),
                             billboard=True, font_size=14.0, scale_invariant=True, color=_WHITE,
                             text=name if track.seen else f'{name} (not seen)')
    return fm.SceneEntity(timestamp=stamp, frame_id=FRAME_ID, id=f'robot {name}',
                          cubes=[box], arrows=[arrow], texts=[label],
                          metadata=[fm.KeyValuePair(key='seen', value=str(track.seen))])


def build_scene(state: SceneState, time_ns: int) -> fm.SceneUpdate:
    """Every entity of the scene at time_ns (the field too: a viewer that joins late, or a
    recording opened half way, shows it all from the first message it gets)."""
    stamp = timestamp(time_ns)
    entities = [field_entity(stamp)]
    ours = {}
    for track in state.tracks:
        if not _finite(track.x_m, track.y_m):
            continue
        entities.append(_robot_entity(track, stamp))
        if track.team == Team.OURS:
            ours[track.robot_id] = (track.x_m, track.y_m)
    arrows = [fm.ArrowPrimitive(pose=_pose(x_m, y_m, ROBOT_HEIGHT_M + 0.02, heading_rad),
                                shaft_length=0.07, shaft_diameter=0.008, head_length=0.03,
                                head_diameter=0.022, color=_COMPENSATED)
              for x_m, y_m, heading_rad in state.compensated.values()
              if _finite(x_m, y_m, heading_rad)]
    entities.append(fm.SceneEntity(timestamp=stamp, frame_id=FRAME_ID,
                                   id='compensated poses', arrows=arrows))
    spheres = []
    if state.ball_xy_m is not None and _finite(*state.ball_xy_m):
        size = geometry.BALL_DIAMETER_M
        spheres.append(fm.SpherePrimitive(pose=_pose(*state.ball_xy_m, size / 2),
                                          size=fm.Vector3(x=size, y=size, z=size), color=_BALL))
    entities.append(fm.SceneEntity(timestamp=stamp, frame_id=FRAME_ID, id='ball',
                                   spheres=spheres))
    entities.append(_commands_entity(state.commands, ours, stamp))
    return fm.SceneUpdate(entities=entities)


def _commands_entity(commands: Sequence[OverlayCommand], ours: Mapping[int, tuple],
                     stamp: fm.Timestamp) -> fm.SceneEntity:
    lines, arrows, rings, texts = [], [], [], []
    for command in commands:
        start, target = ours.get(command.robot_id), command_target_m(command)
        if start is None or target is None or not _finite(*target):
            continue
        if command.kind == CommandKind.GOTO:
            lines.append(_line([start, target], _GOTO, thickness_px=1.5))
            continue
        length_m = math.dist(start, target)
        yaw_rad = math.atan2(target[1] - start[1], target[0] - start[0])
        arrows.append(fm.ArrowPrimitive(pose=_pose(*start, 0.01, yaw_rad),
                                        shaft_length=max(length_m - 0.05, 0.01),
                                        shaft_diameter=0.01, head_length=0.05,
                                        head_diameter=0.04, color=_KICK))
        rings.append(fm.CylinderPrimitive(pose=_pose(*start, 0.005),
                                          size=fm.Vector3(x=0.26, y=0.26, z=0.01),
                                          bottom_scale=1.0, top_scale=1.0,
                                          color=fm.Color(r=1.0, g=0.0, b=1.0, a=0.35)))
        texts.append(fm.TextPrimitive(pose=_pose(*start, ROBOT_HEIGHT_M + 0.16), billboard=True,
                                      font_size=14.0, scale_invariant=True, color=_KICK,
                                      text='kicker'))
    return fm.SceneEntity(timestamp=stamp, frame_id=FRAME_ID, id='commands', lines=lines,
                          arrows=arrows, cylinders=rings, texts=texts)


def grid_message(cells: Sequence[int], time_ns: int) -> fm.Grid | None:
    """A robot's occupancy grid message data (GRID_COLS x GRID_ROWS, row by row from -y; flood
    fill 0..99, obstacle 100, unreachable -1) as a Foxglove Grid on the table, one uint8 'value'
    per cell (unreachable 255); None when the data does not fill the grid."""
    if len(cells) != geometry.GRID_COLS * geometry.GRID_ROWS:
        return None
    data = bytes(value if 0 <= value <= 100 else 255 for value in cells)
    return fm.Grid(timestamp=timestamp(time_ns), frame_id=FRAME_ID,
                   pose=_pose(-geometry.HALF_LENGTH_M, -geometry.HALF_WIDTH_M, 0.001),
                   column_count=geometry.GRID_COLS,
                   cell_size=fm.Vector2(x=geometry.CELL_LENGTH_M, y=geometry.CELL_WIDTH_M),
                   row_stride=geometry.GRID_COLS, cell_stride=1,
                   fields=[fm.PackedElementField(name='value', offset=0,
                                                 type=fm.PackedElementFieldNumericType.Uint8)],
                   data=data)


def referee_series(stage: str, half: int, time_left_s: float, score_ours: int,
                   score_theirs: int, last_event: str) -> dict:
    """The referee's state as a JSON message (plottable: time_left_s, the scores)."""
    return {'stage': stage, 'half': half, 'time_left_s': _number(time_left_s),
            'score_ours': score_ours, 'score_theirs': score_theirs, 'last_event': last_event}


def rates_series(robots: Mapping[int, tuple[float, float, float]], vision_rate_hz: float | None,
                 sim_real_time_factor: float | None) -> dict:
    """Loop rates and frame ages as a JSON message: robots maps our robot id to (cognitive
    loop Hz, schema loop Hz, frame age s); plotted as /live/rates.robot_1.frame_age_s etc."""
    series = {f'robot_{robot_id}': {'cognitive_rate_hz': _number(cognitive),
                                    'schema_rate_hz': _number(schema),
                                    'frame_age_s': _number(frame_age)}
              for robot_id, (cognitive, schema, frame_age) in sorted(robots.items())}
    if vision_rate_hz is not None:
        series['vision_rate_hz'] = _number(vision_rate_hz)
    if sim_real_time_factor is not None:
        series['sim_real_time_factor'] = _number(sim_real_time_factor)
    return series


def _number(value: float) -> float | None:
    """value, or None (JSON null) for nan and inf, which JSON cannot carry."""
    return value if math.isfinite(value) else None
