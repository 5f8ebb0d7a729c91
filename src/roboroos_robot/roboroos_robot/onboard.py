"""One robot's on-board computer: the cognitive step and the 1 kHz loop joined (no ROS).

robot_node (wall clock, packets over DDS, the loop in its own thread) and the arena (simulated
clock, packets delivered at simulated times, the loop ticked every simulated millisecond) drive
the same object:
- receive(packet, now_ns): the packet through RobotCore.on_packet (robot_core.py), told whether a
  kick the loop runs is unfinished; a decided schema goes into the loop's slot;
- the loop (schema_loop.SchemaLoop) calls the link watchdog first in every tick: when
  RobotCore.on_tick says the link is lost it puts the Halt into the slot (mode NO_LINK) and
  reports it through on_link_lost.
clock_ns is the robot's clock (that of its encoder samples and of the packet stamps): the watchdog
and the PWM write times read it.
"""
from collections.abc import Callable

from . import schemas
from .parameters import RobotConfig, core_config, servo_config
from .robot_core import PacketOutcome, RobotCore
from .schema_loop import SchemaLoop


class Onboard:
    """RobotCore and SchemaLoop of one robot, as robot_node and the arena run them.

    Args:
        config: the robot_node parameters.
        connect: returns the robot's hardware (schema_loop.SchemaLoop).
        clock_ns: the robot's clock (ns).
        on_error: the loop's problems (hardware not ready, refused schemas), for the log.
        on_link_lost: called in the loop's tick when the watchdog halts the robot.
    """

    def __init__(self, config: RobotConfig, connect: Callable[[], object],
                 clock_ns: Callable[[], int], on_error: Callable[[str], None] | None = None,
                 on_link_lost: Callable[[], None] | None = None):
        self._clock_ns = clock_ns
        self._on_link_lost = on_link_lost or (lambda: None)
        self.core = RobotCore(core_config(config))
        runner = schemas.SchemaRunner(schemas.RunnerLimits(
            forward_decel_mps2=config.halt_decel_mps2,
            rotation_decel_radps2=config.align_accel_radps2))
        self.loop = SchemaLoop(connect, runner, servo_config(config), self.core.integrator,
                               rate_hz=config.schema_rate_hz, on_error=on_error,
                               on_motion=self.core.observe_motion, on_tick=self._watch_link,
                               clock_ns=clock_ns)

    def configure(self, config: RobotConfig) -> None:
        """Runtime updates of the core's parameters (the loop and hardware stay as started)."""
        self.core.configure(core_config(config))
        self.loop.on_motion = self.core.observe_motion

    def receive(self, packet, now_ns: int) -> PacketOutcome:
        """One converted RF packet arriving at now_ns (the robot's clock)."""
        state = self.loop.state
        outcome = self.core.on_packet(
            packet, now_ns, kick_unfinished=state.schema.tag == 'kick' and not state.finished)
        if outcome.accepted and outcome.schema is not None:
            self.loop.slot.put(outcome.schema)
        return outcome

    def _watch_link(self, clock_now_ns: int) -> None:
        """First in every loop tick, at the robot's clock_now_ns: the core's link watchdog."""
        halt = self.core.on_tick(clock_now_ns)
        if halt is not None:
            self.loop.slot.put(halt)
            self._on_link_lost()
