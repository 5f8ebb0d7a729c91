"""A whole match in simulated time, in one thread: the nodes' cores driven on a simulated clock.

Every decision is made by the code the nodes run (docs/architecture.md, "Shared words and
cores"); this module only says when each core runs and hands each one's output to the next,
through the same message conversions the nodes use, so the data a core sees is the data it would
get over DDS:

    every 1 ms    placements (referee), PWM in (hardware_server.HardwareServer over one
                  InProcessBlock per robot), world.step, encoders out; then each robot's
                  schema/servo tick (onboard.Onboard's SchemaLoop.tick, link watchdog first)
    every 10 ms   the opponents' control tick (opponents_core.OpponentsCore)
    ground truth  at sim's ground_truth_rate_hz: the referee (referee.Referee, placements into
                  the world's placements.PlacementQueue), the opponents, the camera's capture
                  grid (capture_grid.CaptureGrid); joint states at joint_state_rate_hz to vision
    each capture  after camera_delay_s the image (camera_render.render_frame, the camera's
                  lighting and seeded generator) through vision_core.VisionCore and the tracker
                  (or vision_model.VisionModel); after vision_delay_s the VisionFrame reaches
                  MAPS (maps_core.MapsCore) and RF (transmitter.Transmitter)
    each plan     after maps_delay_s the CommandList reaches RF, which draws the channel's delay
                  and losses (seeded, as rf_node); at the delivery time the packet is stamped
                  and, after receive_delay_s, each receiving robot's Onboard.receive runs
    25 Hz         robot status (and robot GRID_ROBOT_ID's grid at grid_rate_hz, the MAPS
                  field at field_rate_hz) when something records them

Time is an integer count of nanoseconds from EPOCH_NS, the one clock of every core here (the
graph's wall clock and monotonic clock are the same clock in the arena). Events are kept in a
heap ordered by (time, order of scheduling): nothing depends on dict or set order, no clock is
read and every random draw comes from a seeded generator, so a match is a pure function of its
config and seed. The messages of the recorded topics go to `publish(topic, msg, time_ns)` when
one is given (recording.py writes them to MCAP as the match's monitor does).

A team's own stack (vision, MAPS, RF, five robots) is one TeamStack. Team against team
(config.second_team) adds a second TeamStack in place of the opponents' core: it drives the
world's Team.THEIRS robots through their hardware blocks, they are drawn in their own appearance
(teams.APPEARANCE_OF), and what its vision reports (the tracker's frame in the camera's, the
world's, field frame; or the vision model's view) and the referee's state reach its MAPS and RF
turned by pi (mirror.py), so its cores play toward +x as ours do. Its messages are not recorded:
the match's topics and report are ours.
"""
import hashlib
import heapq
import math
import struct
from collections.abc import Callable
from dataclasses import dataclass

import cv2
import numpy as np

from roboroos_bringup.match_config import GRID_ROBOT_ID
from roboroos_common import hardware_interface, stamps, topics
from roboroos_common.camera_model import CameraModel
from roboroos_common.vocabulary import Stage, Team
from roboroos_maps import conversions as maps_conversions
from roboroos_maps.maps_core import MapsCore
from roboroos_maps.transmitter import Transmitter
from roboroos_robot import conversions as robot_conversions
from roboroos_robot.onboard import Onboard
from roboroos_sim import camera_render, opponent_conversions, placements, scenario, world
from roboroos_sim import conversions as sim_conversions
from roboroos_sim.capture_grid import CaptureGrid, Scene
from roboroos_sim.hardware_server import HardwareServer
from roboroos_sim.opponents_core import OpponentsCore
from roboroos_sim.referee import Referee, RefereeState
from roboroos_vision import conversions as vision_conversions
from roboroos_vision.tracker import BadImage
from roboroos_vision.vision_core import VisionCore

from . import mirror
from .config import ArenaConfig
from .teams import APPEARANCE_OF
from .vision_model import VisionModel

EPOCH_NS = 1_767_225_600 * 1_000_000_000   # 2026-01-01T00:00:00Z: stamps look like wall time
STEP_NS = 1_000_000                         # physics and schema/servo loops: 1 kHz
FULL_TIME_MARGIN_NS = 500_000_000           # played on after FULL_TIME so it is recorded
Publish = Callable[[str, object, int], None]


@dataclass(frozen=True)
class ArenaResult:
    """What a match left: the referee's last state, its events, counts and the trail's hash."""

    score_ours: int
    score_theirs: int
    final_stage: int
    simulated_s: float
    events: tuple[str, ...]
    camera_images: int
    vision_frames: int
    packets_sent: int
    trail_sha256: str


def _s(time_ns: int) -> float:
    return time_ns * 1e-9


class Arena:
    """One match. run() plays it to full time; every core is built here from config."""

    def __init__(self, config: ArenaConfig, publish: Publish | None = None,
                 on_progress: Callable[[float, object], None] | None = None,
                 command_source: Callable[[object], object] | None = None):
        nodes = config.nodes
        self.config = config
        self._publish = publish
        self._on_progress = on_progress
        self.now_ns = EPOCH_NS
        self._events: list = []
        self._order = 0
        # simulator
        sim = nodes.sim
        self.world = world.World(scenario.load_scenario(sim.scenario, sim.seed))
        self._blocks = {key: hardware_interface.InProcessBlock()
                        for key in self.world.robot_keys()}
        # encoder counts for the robots a team's stack drives (a second team's too), not for
        # the scripted opponents, which steer on ground truth
        self._hardware = HardwareServer(
            self.world, self._blocks, sim.pwm_timeout_s,
            {key for key in self._blocks
             if key[0] == Team.OURS or config.second_team is not None})
        self._placements = placements.PlacementQueue()
        self._truth_period_ns = round(1e9 / sim.ground_truth_rate_hz)
        self._joint_period_ns = round(1e9 / sim.joint_state_rate_hz)
        self._truth_frames = 0
        self._trail = hashlib.sha256()
        # camera
        camera = nodes.camera
        self._grid = CaptureGrid(camera.rate_hz, camera.max_gap_s)
        self._lighting = camera.lighting()
        self._camera_rng = np.random.default_rng(camera.seed)
        self._camera_model = CameraModel()
        self._images = 0
        # one core, as vision_node gives its worker: no OpenCV thread pool (process-wide)
        cv2.setNumThreads(1)
        self._delays_ns = {name: round(getattr(config.settings, name) * 1e9) for name in (
            'camera_delay_s', 'vision_delay_s', 'maps_delay_s', 'receive_delay_s')}
        # PC: referee; the opponents' core, or the second team
        self.referee = Referee(nodes.referee.core()) if nodes.referee is not None else None
        self._referee_period_ns = (round(1e9 / nodes.referee.publish_rate_hz)
                                   if nodes.referee is not None else None)
        self._published_referee = None
        self.opponents = OpponentsCore(nodes.opponents) if nodes.opponents is not None else None
        self._opponents_period_ns = (round(1e9 / nodes.opponents.control_rate_hz)
                                     if nodes.opponents is not None else None)
        # our team; without MAPS (an evaluation plays it) command_source plans:
        # VisionFrame msg -> CommandList msg or None
        self.ours = TeamStack(self, Team.OURS, nodes, config.seed, command_source)
        second = config.second_team
        self.second_team = (None if second is None
                            else TeamStack(self, Team.THEIRS, second, second.seed))
        self.teams = (self.ours,) if self.second_team is None else (self.ours, self.second_team)
        # every robot's schema/servo tick, team by team, bound once (step calls them each ms)
        self._loop_ticks = tuple(robot.loop.tick for team in self.teams
                                 for robot in team.robots.values())
        # the renderer's appearances: theirs wear the second team's with a second team
        self._appearances = (None if second is None
                             else {Team.THEIRS: APPEARANCE_OF[Team.THEIRS]})
        robot = nodes.robots[0]
        self._status_period_ns = round(1e9 / robot.status_rate_hz)
        self._grid_period_ns = round(1e9 / robot.grid_rate_hz)
        self._field_period_ns = (round(1e9 / nodes.maps.field_rate_hz)
                                 if nodes.maps is not None else None)
        self.events: list[str] = []
        self.latest_truth = None      # the newest ground-truth VisionFrame
        now = self.now_ns
        self._next = dict(truth=now, joints=now, opponents=now, status=now, referee=now,
                          grid=now, field=now, progress=now)
        self._full_time_ns: int | None = None

    @property
    def latest_vision(self):
        """The newest VisionFrame our MAPS and RF got."""
        return self.ours.latest_vision

    @property
    def time_s(self) -> float:
        """Simulated seconds since the start."""
        return _s(self.now_ns - EPOCH_NS)

    def _clock_ns(self) -> int:
        return self.now_ns

    # --- the event queue ------------------------------------------------------------------------
    def _at(self, time_ns: int, handler: Callable, *args) -> None:
        heapq.heappush(self._events, (time_ns, self._order, handler, args))
        self._order += 1

    def _run_due(self) -> None:
        events = self._events
        while events and events[0][0] <= self.now_ns:
            _, _, handler, args = heapq.heappop(events)
            handler(*args)

    def _emit(self, topic: str, msg) -> None:
        if self._publish is not None:
            self._publish(topic, msg, self.now_ns)

    # --- the match ------------------------------------------------------------------------------
    def run(self) -> ArenaResult:
        """Play until FULL_TIME (and FULL_TIME_MARGIN_NS more) or the time limit."""
        limit_s = self.config.settings.time_limit_s or 3.0 * self.config.playing_s + 30.0
        end_ns = EPOCH_NS + round(limit_s * 1e9)
        while self.now_ns < end_ns:
            self.step()
            if self._full_time_ns is not None \
                    and self.now_ns - self._full_time_ns >= FULL_TIME_MARGIN_NS:
                break
        return self.result()

    def result(self) -> ArenaResult:
        state = self.referee.state if self.referee is not None else None
        return ArenaResult(state.score_ours if state else 0, state.score_theirs if state else 0,
                           int(state.stage) if state else 0, self.time_s, tuple(self.events),
                           self._images, self.ours.vision_frames, self.ours.rf.sent,
                           self._trail.hexdigest())

    def run_until(self, condition: Callable[[], bool], timeout_s: float) -> bool:
        """Step until condition() holds (True) or timeout_s of simulated time passed (False)."""
        end_ns = self.now_ns + round(timeout_s * 1e9)
        while not condition():
            if self.now_ns >= end_ns:
                return False
            self.step()
        return True

    def step(self) -> None:
        """One millisecond of the match: due events, physics, then every loop that is due."""
        self._run_due()
        self._placements.apply_pending(self.world)
        self._hardware.read_commands(self.now_ns, self.now_ns)
        self.world.step(STEP_NS * 1e-9)
        self.now_ns += STEP_NS
        now, due = self.now_ns, self._next
        self._hardware.write_encoders(now)
        if now >= due['truth']:
            due['truth'] += self._truth_period_ns
            joints = now >= due['joints']
            if joints:
                due['joints'] += self._joint_period_ns
            self._ground_truth(joints)
        if self.opponents is not None and now >= due['opponents']:
            due['opponents'] += self._opponents_period_ns
            self._opponents_tick(self._opponents_period_ns * 1e-9)
        for tick in self._loop_ticks:
            tick(now)
        if self.referee is not None and now >= due['referee']:
            due['referee'] += self._referee_period_ns
            self._announce(force=True)
        if self._publish is not None:
            if now >= due['status']:
                due['status'] += self._status_period_ns
                grid = now >= due['grid']
                if grid:
                    due['grid'] += self._grid_period_ns
                self.ours.statuses(grid)
            maps = self.ours.maps
            if maps is not None and now >= due['field'] and maps.last_world is not None:
                due['field'] += self._field_period_ns
                self._emit(topics.MAPS_FIELD, maps_conversions.occupancy_grid_msg(
                    maps.field_grid(), self.config.nodes.maps.field_resolution_m,
                    stamps.time_msg(now)))
        if self.referee is not None and self._on_progress is not None \
                and now >= due['progress']:
            due['progress'] += 1_000_000_000
            self._on_progress(self.time_s, self.referee.state)

    def place(self, placement: placements.Placement) -> placements.PendingPlacement:
        """Move robots and the ball by hand (applied before the next physics step)."""
        return self._placements.submit(placement)

    def announce(self, stage: Stage) -> None:
        """Without a referee (an evaluation plays it): a referee state of this stage to vision
        and the opponents, as the evaluation process publishes it."""
        msg = opponent_conversions.referee_to_msg(
            RefereeState(stage=stage), stamps.time_msg(self.now_ns))
        self._referee_msg(msg)

    # --- simulator side -------------------------------------------------------------------------
    def _ground_truth(self, joints_due: bool) -> None:
        now = self.now_ns
        snapshot = self.world.snapshot()
        msg = sim_conversions.ground_truth_frame(snapshot, now, self._truth_frames)
        self._truth_frames += 1
        self._hash_trail(snapshot)
        self.latest_truth = msg
        self._emit(topics.GROUND_TRUTH, msg)
        now_s = _s(now)
        truth = opponent_conversions.world_from_frame(msg, time_s=now_s)
        if self.referee is not None:
            self._judge(truth)
        if self.opponents is not None:
            self.opponents.on_world(truth, now_s)
        robots, ball_xy = sim_conversions.render_inputs(msg)
        for capture in self._grid.offer(Scene(now_s, tuple(robots), ball_xy)):
            self._at(round(capture.stamp_s * 1e9) + self._delays_ns['camera_delay_s'],
                     self._image, capture)
        if joints_due:
            for state in snapshot.robots:
                for team in self.teams:
                    if state.team == team.world_team:
                        team.on_joint_state(state, now)

    def _hash_trail(self, snapshot: world.WorldSnapshot) -> None:
        values = [snapshot.ball.x_m, snapshot.ball.y_m]
        for state in snapshot.robots:
            values += (state.x_m, state.y_m, state.heading_rad)
        self._trail.update(struct.pack(f'<{len(values)}d', *values))

    def _judge(self, truth) -> None:
        """referee_node's step on one ground-truth state (auto_start, placements, events)."""
        if self.config.nodes.referee.auto_start and self.referee.state.stage == Stage.PRE_GAME:
            self.referee.start()
        output = self.referee.update(truth)
        state = output.state
        if self._full_time_ns is None and state.stage == Stage.FULL_TIME:
            self._full_time_ns = self.now_ns      # only the referee's update ends the match
        for event in output.events:
            self.events.append(f'{_s(self.now_ns - EPOCH_NS):.3f} s: {event}: half '
                               f'{state.half}, {state.score_ours}:{state.score_theirs}')
        if output.placement is not None:
            self._placements.submit(output.placement)
        self._announce(force=False)

    def _announce(self, force: bool) -> None:
        """The referee's state to its subscribers: on every change and each publish period."""
        state = self.referee.state
        if not force and self._published_referee is not None \
                and state.same_announcement(self._published_referee):
            return
        self._published_referee = state
        self._referee_msg(opponent_conversions.referee_to_msg(state, stamps.time_msg(self.now_ns)))

    def _referee_msg(self, msg) -> None:
        """A RefereeState message to its subscribers: each team's MAPS and vision, the
        opponents."""
        self._emit(topics.REFEREE_STATE, msg)
        for team in self.teams:
            team.on_referee(msg)
        if self.opponents is not None:
            self.opponents.on_referee(opponent_conversions.referee_from_msg(msg))

    def _opponents_tick(self, dt_s: float) -> None:
        output = self.opponents.tick(_s(self.now_ns), dt_s)
        for robot_id, pwm in output.commands.items():
            self._blocks[(Team.THEIRS, robot_id)].write_pwm(pwm.left, pwm.right, self.now_ns)

    # --- the camera -------------------------------------------------------------------------
    def _image(self, capture: Scene) -> None:
        """An image reaches vision: rendered once (unless every team models its vision), then
        each team's vision reports on it."""
        self._images += 1
        pixels = None
        if any(team.vision_model is None for team in self.teams):
            pixels = camera_render.render_frame(capture.robots, capture.ball_xy_m,
                                                self._lighting, self._camera_rng,
                                                appearances=self._appearances)
            if self._publish is not None:
                self._emit(topics.CAMERA_IMAGE, sim_conversions.image_msg(
                    pixels, stamps.time_msg_s(capture.stamp_s)))
        for team in self.teams:
            team.on_image(capture, pixels)


class TeamStack:
    """One roboroos team's own stack: vision (the tracker or its model), MAPS, RF and robots.

    world_team: the world's team it plays. Team.OURS sees the world as it is and its messages
    are published; Team.THEIRS (the second team) drives the world's robot mirror.robot_id(k) as
    its robot k and publishes nothing. Its VisionCore works in the world's frame and teams
    (world_team=THEIRS: named from the world's kickoff places, the referee's state and the
    wheel odometry as the world has them); its frames and the referee's state reach MAPS and RF
    turned by pi.
    """

    def __init__(self, arena: Arena, world_team: Team, nodes, seed: int,
                 command_source: Callable[[object], object] | None = None):
        self._arena = arena
        self.world_team = world_team
        self._turned = world_team != Team.OURS
        self._publish = not self._turned
        self._command_source = command_source
        settings = arena.config.settings
        self.vision = VisionCore(nodes.vision, arena._camera_model, world_team)
        self.vision_model = (VisionModel(seed, arena.config.nodes.camera.lighting_profile,
                                         1.0 / nodes.vision.camera_rate_hz)
                             if settings.vision == 'model' else None)
        self.maps = MapsCore(nodes.maps) if nodes.maps is not None else None
        self.rf = Transmitter(nodes.rf)
        self.robots: dict[int, Onboard] = {}
        for robot in nodes.robots:
            block = arena._blocks[(world_team, self._world_id(robot.robot_id))]
            self.robots[robot.robot_id] = Onboard(robot, lambda block=block: block,
                                                  arena._clock_ns)
        self.vision_frames = 0
        self.latest_vision = None     # the newest VisionFrame its MAPS and RF got

    def _world_id(self, robot_id: int) -> int:
        return mirror.robot_id(robot_id) if self._turned else robot_id

    def _emit(self, topic: str, msg) -> None:
        if self._publish:
            self._arena._emit(topic, msg)

    # --- inputs from the world ----------------------------------------------------------------
    def on_referee(self, msg) -> None:
        """A RefereeState message (as the world's referee has it) to vision, and to MAPS in
        the team's own frame."""
        self.vision.on_referee(msg.stage, msg.kickoff_side)
        if self.maps is not None:
            view, _ = maps_conversions.referee_from_msg(
                mirror.referee_msg(msg) if self._turned else msg)
            if view is not None:
                self.maps.referee = view

    def on_joint_state(self, state: world.RobotState, now_ns: int) -> None:
        """One of its robots' joint state: wheel odometry (body frame), by the world's id as
        its tracker names its robots. The vision model uses none: not converted for it."""
        if self.vision_model is not None:
            return
        odometry = vision_conversions.odometry_from_joint_state(
            sim_conversions.joint_state(state, now_ns))
        self.vision.on_odometry(state.robot_id, odometry, _s(now_ns))

    # --- the vision PC ----------------------------------------------------------------------
    def on_image(self, capture: Scene, pixels) -> None:
        """An image reaches vision: track it (or model it); its frame goes out vision_delay_s
        on."""
        arena = self._arena
        if self.vision_model is not None:
            result = self.vision_model.observe(mirror.scene(capture) if self._turned
                                               else capture)
        else:
            try:
                result = self.vision.tracker.process(pixels, capture.stamp_s,
                                                     self.vision.fresh_odometry(_s(arena.now_ns)))
            except BadImage:
                return
            if self._turned:
                result = mirror.frame_result(result)
        delay_ns = arena._delays_ns['vision_delay_s']
        # processing_time as vision_node stamps it: image received to frame published
        msg = vision_conversions.frame_to_msg(result, stamps.time_msg_s(capture.stamp_s),
                                              delay_ns * 1e-9)
        arena._at(arena.now_ns + delay_ns, self._vision_frame, msg)

    def _vision_frame(self, msg) -> None:
        """A VisionFrame reaches MAPS and RF (both track it, as the two nodes do)."""
        arena = self._arena
        self.vision_frames += 1
        self.latest_vision = msg
        self._emit(topics.VISION_FRAME, msg)
        now_s = _s(arena.now_ns)
        frame = maps_conversions.frame_from_msg(msg)
        self._schedule_deliveries(self.rf.on_frame(frame, now_s))
        if self.maps is None:
            commands = self._command_source(msg) if self._command_source else None
        else:
            plan = self.maps.on_frame(frame, now_s).plan
            commands = (None if plan is None else maps_conversions.command_list_msg(
                plan, msg.header.stamp, msg.frame_number))
        if commands is not None:
            self._emit(topics.MAPS_COMMANDS, commands)
            arena._at(arena.now_ns + arena._delays_ns['maps_delay_s'], self._commands, commands)

    def _commands(self, msg) -> None:
        command_list, problems = maps_conversions.command_list_from_msg(msg, _s(self._arena.now_ns))
        self._schedule_deliveries(self.rf.on_commands(command_list, tuple(problems)))

    def _schedule_deliveries(self, sent) -> None:
        arena = self._arena
        for delivery in sent.deliveries:
            arena._at(max(arena.now_ns, math.ceil(delivery.deliver_time_s * 1e9)),
                      self._transmit, delivery)

    def _transmit(self, delivery) -> None:
        """The packet goes on the air now; each receiver gets it receive_delay_s later."""
        arena = self._arena
        msg = maps_conversions.rf_packet_msg(self.rf.stamp(delivery, _s(arena.now_ns)),
                                             stamps.time_msg(arena.now_ns))
        # converted once for all its receivers (each robot_node converts its own copy of the
        # broadcast; the Packet is immutable, so one conversion gives each the same)
        try:
            packet, malformed = robot_conversions.packet_from_msg(msg), None
        except (TypeError, ValueError) as error:
            packet, malformed = None, f'malformed packet: {error}'
        for receiver in delivery.receivers:
            if receiver not in self.robots:
                continue
            self._emit(f'{topics.robot_namespace(receiver)}/{topics.RF_PACKET}', msg)
            arena._at(arena.now_ns + arena._delays_ns['receive_delay_s'], self._receive,
                      receiver, packet, malformed)

    # --- its robots -------------------------------------------------------------------------
    def _receive(self, robot_id: int, packet, malformed: str | None) -> None:
        robot = self.robots[robot_id]
        if malformed is not None:
            robot.core.on_malformed(malformed)
            return
        robot.receive(packet, self._arena.now_ns)

    def statuses(self, grid_due: bool) -> None:
        """Each robot's status (and GRID_ROBOT_ID's grid when due) to the recording."""
        now = self._arena.now_ns
        stamp = stamps.time_msg(now)
        for robot_id, robot in self.robots.items():
            snapshot = robot.core.status(now)
            state = robot.loop.state
            namespace = topics.robot_namespace(robot_id)
            self._emit(f'{namespace}/{topics.ROBOT_STATUS}', robot_conversions.status_to_msg(
                robot_id, snapshot, int(state.schema.kind), state.tick_rate_hz, stamp))
            decision = snapshot.decision
            if grid_due and robot_id == GRID_ROBOT_ID and decision.obstacles is not None:
                self._emit(f'{namespace}/{topics.ROBOT_GRID}', robot_conversions.grid_to_msg(
                    decision.values, decision.obstacles, stamp))
