"""The simulator's side of the robot hardware interface, for any backend (no ROS here).

Each physics wake-up, read_commands() copies every robot's PWM from its backend into the World
(a command older than the timeout, or none yet, is applied as 0: a robot whose node died stops)
and write_encoders() hands every robot's cumulative counts, with the state's sample time, back.
A backend is anything with read_pwm() -> PwmCommand and write_encoders(EncoderSample): the
shared-memory SharedHardwareBlock or hardware_topics.TopicSimSide. A command's age is judged by
its write time against the wall clock when both sides share a host (shm), and by the receive
time on the simulator's own monotonic clock when it came over topics (another host's clock need
not agree with ours): see command_age_ns().
"""
from roboroos_common import hardware_interface
from roboroos_sim import world


def command_age_ns(backend, command: hardware_interface.PwmCommand, wall_ns: int,
                   monotonic_ns: int) -> int | None:
    """Age of the backend's newest command in ns, or None when it has never had one."""
    receive_ns = getattr(backend, 'last_receive_ns', None)
    if receive_ns is not None:                      # topic backend: our own receive time
        return monotonic_ns - receive_ns if receive_ns > 0 else None
    if command.write_time_ns <= 0:                  # shm backend: the writer's wall clock
        return None
    return wall_ns - command.write_time_ns


class HardwareServer:
    """Moves PWM in and encoder counts out between a World and one backend per robot.

    Args:
        sim_world: the world (only the physics thread may call this object).
        backends: {(team, robot_id): backend} for the robots served.
        timeout_s: commands older than this are applied as 0.
        encoder_readers: the (team, robot_id) whose counts someone reads (None: all served).
            The arena's scripted opponents steer on ground truth and read none: their five
            samples a step are not written (3 us of each simulated ms).
        counter_id: the id every sample carries (EncoderSample.counter_id): sim_node takes a
            new one each time it starts, as its world counts from 0 again; the arena's is 0.
    """

    def __init__(self, sim_world: world.World, backends: dict, timeout_s: float,
                 encoder_readers=None, counter_id: int = 0):
        # each robot's world handle looked up once (a dict lookup a robot a step saved)
        self._served = tuple((team, robot_id, backend, sim_world.hardware_handle(team, robot_id))
                             for (team, robot_id), backend in dict(backends).items())
        self._read = tuple((backend, robot) for team, robot_id, backend, robot in self._served
                           if encoder_readers is None or (team, robot_id) in encoder_readers)
        self.timeout_s = timeout_s
        self.counter_id = counter_id
        self.stale_robots: tuple = ()

    def read_commands(self, wall_ns: int, monotonic_ns: int) -> None:
        """Set every served robot's PWM from its backend (0 when stale or missing)."""
        timeout_ns = int(self.timeout_s * 1e9)
        stale = []
        for team, robot_id, backend, robot in self._served:
            try:
                command = backend.read_pwm()
            except hardware_interface.HardwareInterfaceError:
                # its writer was mid-write at every read so far (descheduled on a loaded
                # machine): no command yet, so stopped. Raised here, it killed the simulator's
                # physics thread at start-up in a run of tests/graph/test_navigation_eval.py
                command = None
            age_ns = (None if command is None
                      else command_age_ns(backend, command, wall_ns, monotonic_ns))
            if age_ns is not None and age_ns <= timeout_ns:
                robot.set_pwm(command.left_pwm, command.right_pwm)
            else:
                robot.set_pwm(0.0, 0.0)
                stale.append((team, robot_id))
        self.stale_robots = tuple(stale)

    def write_encoders(self, sample_time_ns: int) -> None:
        """Give every robot of encoder_readers its cumulative counts, sampled at
        sample_time_ns."""
        new, sample, counts = tuple.__new__, hardware_interface.EncoderSample, world.counts_of
        counter_id = self.counter_id
        for backend, robot in self._read:
            # EncoderSample(left, right, sample_time_ns, counter_id) without the NamedTuple's
            # Python-level __new__ (ten a step), the counts without robot.encoder_counts()'s
            # call and tuple
            backend.write_encoders(new(sample, (counts(robot.left_rad), counts(robot.right_rad),
                                                sample_time_ns, counter_id)))
