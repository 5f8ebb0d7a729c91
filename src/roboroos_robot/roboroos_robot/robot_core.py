"""The robot's on-board decisions between the radio and the 1 kHz thread (no ROS, no clock).

What one of our robots decides, whoever drives it (robot_node.py on the wall clock over DDS, the
arena on a simulated clock, a unit test with numbers it chose):

- on_packet(packet, now_ns): an RF packet (paper 2.4) through the sequence gate and the content
  checks (packet_checks.py; a refused packet names the field), the frame age applied
  (frame_age.py: the packet's own or the on-board estimate) and from it the capture time of the
  packet's vision data, counted from the packet's own fields (stamp - frame age), or from the
  arrival for an estimate; then the kick timeout (a kick Traverse is left alone for at most
  kick_timeout_s) and cognition's decision (cognition.py, section 3.2).
- on_tick(now_ns), every tick of the schema/servo loop: the link watchdog. No accepted packet for
  packet_timeout_s halts the robot (mode NO_LINK, paper 3.1: the schemas' length is a safety
  limit, this is the stop after it), decided on the core's own clock, so how fast a robot halts
  does not depend on how often anyone asks for its status.
- status(now_ns): what RobotStatus reports.

Time: every method takes now_ns on the robot's clock, the clock of its encoder samples, which path
integration compares capture times with (time.time_ns in robot_node, like the packet stamps).
The core reads no clock, topic or global.

Threads: on_packet and status run in the cognitive thread, on_tick in the 1 kHz thread. They
share the link state and the current decision behind one lock that on_tick holds for a few
microseconds, so the 1 kHz thread never waits for a cognitive step.
"""
import collections
import threading
from dataclasses import dataclass

from roboroos_common.validation import field_errors
from roboroos_common.vocabulary import Team

from . import cognition, frame_age, packet_checks, schemas
from .cognition import CognitionConfig, Decision
from .packet_checks import CheckConfig, Packet
from .path_integration import PathIntegrator

MAX_HISTORY_S = 10.0                         # path-integration history: 100x the paper's latency
COGNITIVE_RATE_WINDOW_NS = 1_000_000_000     # cognitive rate: accepted packets in the last second


@dataclass(frozen=True)
class RobotCoreConfig:
    """The core's settings; field names equal the robot_node parameters (config/robot_node.yaml)
    down to the nested configs', whose defaults are the only ones.

    packet_timeout_s: no accepted packet for this long halts the robot (NO_LINK).
    kick_timeout_s: a kick Traverse is left running at most this long.
    frame_age_mode: 'packet' (the packet's frame age, the paper) or 'estimated' (on board).
    path_integration, history_s: encoder compensation of vision latency, history kept (s);
        history_s is read once (the integrator is made with the core).
    """

    cognition: CognitionConfig = CognitionConfig()
    checks: CheckConfig = CheckConfig()
    packet_timeout_s: float = 0.5
    kick_timeout_s: float = 1.5
    frame_age_mode: str = 'packet'
    path_integration: bool = True
    history_s: float = 0.5

    def validate(self) -> list[str]:
        errors = self.cognition.validate() + self.checks.validate()
        errors += field_errors(self, positive=('packet_timeout_s', 'kick_timeout_s', 'history_s'))
        if not errors and self.history_s > MAX_HISTORY_S:
            # 1000 samples a second are kept: a longer history is memory, not compensation
            errors.append(f'history_s {self.history_s} must be at most {MAX_HISTORY_S} s')
        if self.frame_age_mode not in frame_age.FRAME_AGE_MODES:
            errors.append(f"frame_age_mode {self.frame_age_mode!r} is not 'packet' or "
                          "'estimated'")
        return errors


@dataclass(frozen=True)
class PacketOutcome:
    """What became of one packet.

    accepted: passed the gate and the checks; problem: why not (names the field), else ''.
    decision: cognition's decision on an accepted packet (None when refused); its schema goes to
        the schema loop (None: leave the running one alone).
    frame_age_s: the age applied (s); capture_ns: capture time of the vision data on the robot's
        clock; age_at_use_s: now_ns - capture_ns (s), the age when cognition used it.
    age_problem: why an on-board estimate was not applied ('' if none).
    """

    accepted: bool
    problem: str = ''
    decision: Decision | None = None
    frame_age_s: float = 0.0
    capture_ns: int = 0
    age_at_use_s: float = 0.0
    age_problem: str = ''

    @property
    def schema(self) -> schemas.Schema | None:
        return None if self.decision is None else self.decision.schema


@dataclass(frozen=True)
class RobotSnapshot:
    """The core's state for RobotStatus.

    decision: the current one (NO_LINK after a timeout); pose_time_ns: when its pose is for.
    frame_age_s: the age applied to the last accepted packet; packet_frame_age_s: its own.
    cognitive_rate_hz: accepted packets in the last second. received, rejected: packet counts.
    aligns_started, aligns_same_target: cognition.AlignTally's counts.
    """

    decision: Decision
    pose_time_ns: int
    frame_age_s: float
    packet_frame_age_s: float
    cognitive_rate_hz: float
    received: int
    rejected: int
    aligns_started: int
    aligns_same_target: int


class RobotCore:
    """One robot's packet pipeline, kick timeout and link watchdog around cognition.

    integrator is the path integrator the schema loop records encoder motion into;
    observe_motion is the frame-age estimator's encoder input for the schema loop (None in
    'packet' mode; read it again after configure() changes frame_age_mode).
    """

    def __init__(self, config: RobotCoreConfig):
        errors = config.validate()
        if errors:
            raise ValueError('; '.join(errors))
        self._config = config
        self.integrator = PathIntegrator(config.history_s, config.path_integration)
        self._cognition = cognition.Cognition(config.cognition, self.integrator)
        self._gate = packet_checks.SequenceGate(config.checks.restart_after_rejects,
                                                config.checks.max_sequence_jump)
        # the four-wheel goalkeeper is skid-steered: its wheels overstate its turns (1.21x in the
        # simulator), so its estimator fits the encoder heading's scale too (docs/robot.md)
        self._ages = frame_age.FrameAgeSource(
            config.frame_age_mode,
            frame_age.FrameAgeConfig(fit_scale=config.cognition.role == 'goalkeeper'),
            max_applied_age_s=config.checks.max_frame_age_s)
        self._aligns = cognition.AlignTally()
        self._accepted_ns: collections.deque[int] = collections.deque()
        self._kick_started_ns: int | None = None
        self._received = 0
        self._rejected = 0
        self._lock = threading.Lock()     # the link state and the decision, shared with on_tick
        self._watchdog = packet_checks.LinkWatchdog(config.packet_timeout_s)
        self._decision = self._cognition.no_link()
        self._pose_time_ns = 0
        self._frame_age_s = 0.0
        self._packet_frame_age_s = 0.0

    @property
    def config(self) -> RobotCoreConfig:
        return self._config

    @property
    def observe_motion(self):
        return self._ages.observe_motion

    def configure(self, config: RobotCoreConfig) -> None:
        """A runtime update: everything but history_s (the integrator's, kept from the start).

        Raises:
            ValueError: config.validate() found problems (each names its field).
        """
        errors = config.validate()
        if errors:
            raise ValueError('; '.join(errors))
        self._config = config
        self.integrator.enabled = config.path_integration
        self._cognition.config = config.cognition
        self._ages.set_mode(config.frame_age_mode)
        with self._lock:
            self._watchdog.timeout_s = config.packet_timeout_s

    def on_malformed(self, problem: str) -> PacketOutcome:
        """A packet the shell could not convert: counted as received and refused."""
        self._received += 1
        return self._refuse(problem)

    def on_packet(self, packet: Packet, now_ns: int,
                  kick_unfinished: bool = False) -> PacketOutcome:
        """Check one packet and, if good, decide on it.

        Args:
            packet: as received.
            now_ns: arrival on the robot's clock (ns); the decision is for this time too.
            kick_unfinished: the schema loop is running a schema tagged 'kick' that has not
                finished; it is left alone while it has run less than kick_timeout_s.
        """
        self._received += 1
        config = self._config
        problem = self._gate.check(packet.sequence)
        if problem:
            self._gate.reject(packet.sequence)
            return self._refuse(problem)
        problems = packet_checks.packet_problems(packet, config.checks)
        if problems:
            return self._refuse('; '.join(problems))
        self._gate.accept(packet.sequence)
        with self._lock:
            self._watchdog.feed(now_ns * 1e-9)
            self._accepted_ns.append(now_ns)
        own = packet.robot(Team.OURS, config.cognition.robot_id)
        applied = self._ages.apply(packet.frame_number, now_ns, packet.stamp_ns,
                                   packet.frame_age_s,
                                   own.heading_rad if own is not None and own.valid else None)
        capture_ns = packet_checks.capture_time_ns(applied.stamp_ns, applied.age_s, now_ns)
        kick_running = (kick_unfinished and self._kick_started_ns is not None
                        and (now_ns - self._kick_started_ns) * 1e-9 < config.kick_timeout_s)
        decision = self._cognition.step(packet, now_ns, kick_running, capture_ns)
        self._aligns.observe(decision)
        if decision.schema is not None and decision.schema.tag == 'kick':
            self._kick_started_ns = now_ns
        with self._lock:
            self._decision = decision
            self._pose_time_ns = now_ns
            self._frame_age_s = applied.age_s
            self._packet_frame_age_s = packet.frame_age_s
        return PacketOutcome(True, '', decision, applied.age_s, capture_ns,
                             (now_ns - capture_ns) * 1e-9, applied.problem)

    def on_tick(self, now_ns: int) -> schemas.Schema | None:
        """The link watchdog, every schema-loop tick: the Halt to run now that the link is lost
        (once, on the change to NO_LINK), else None. Cheap: the 1 kHz thread calls it, and while
        the link is alive it returns without the lock (reading the watchdog's last feed is one
        atomic attribute read; a feed racing it is seen, under the lock, just below)."""
        if not self._watchdog.expired(now_ns * 1e-9):
            return None
        with self._lock:
            if (not self._watchdog.expired(now_ns * 1e-9)
                    or self._decision.mode == cognition.MODE_NO_LINK):
                return None
            halt = schemas.halt(self._config.cognition.nav.halt_decel_mps2, 'no-link')
            self._decision = Decision(cognition.MODE_NO_LINK, halt, self._decision.pose)
            return halt

    def status(self, now_ns: int) -> RobotSnapshot:
        """The state to report at now_ns (robot's clock)."""
        with self._lock:
            times = self._accepted_ns
            while times and now_ns - times[0] > COGNITIVE_RATE_WINDOW_NS:
                times.popleft()
            return RobotSnapshot(self._decision, self._pose_time_ns, self._frame_age_s,
                                 self._packet_frame_age_s, float(len(times)), self._received,
                                 self._rejected, self._aligns.started,
                                 self._aligns.same_target)

    def _refuse(self, problem: str) -> PacketOutcome:
        self._rejected += 1
        return PacketOutcome(False, problem)
