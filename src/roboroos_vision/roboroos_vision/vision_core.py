"""The vision PC's decisions around the tracker (paper 2.2), whoever drives it (no ROS, no clock).

vision_node (wall clock over DDS, a worker thread) and the arena (simulated clock) call the same
steps:
- on_referee(stage, kickoff_side): with use_kickoff_formation, new tracks are named by the
  kickoff formation (roboroos_common.kickoff), and every track restarts from it when the referee
  enters KICKOFF, or its first state heard is KICKOFF (the robots stand in the formation then);
  True when it restarted them;
- on_odometry(robot_id, odometry, now_s): our robots' wheel speeds (their own encoders, not
  vision), the evidence tracker.Tracker uses to resolve suspected swaps (use_odometry);
- fresh_odometry(now_s): the odometry not older than odometry_timeout_s, for
  tracker.process(pixels, stamp_s, odometry) on one image.
Times are seconds on the caller's clock (now_s).

A team against team match runs two of these on the one camera image (docs/vision.md, "Team
against team"): the second with team_appearance 'roboroos_b', opponent_appearance 'roboroos' and
world_team=Team.THEIRS, so the kickoff formation (written in the referee's world teams) names its
own robots from the world's THEIRS places. Poses stay in the camera's (the world's) field frame.
"""
from roboroos_common import kickoff
from roboroos_common.camera_model import CameraModel
from roboroos_common.vocabulary import Side, Stage, Team
from roboroos_vision.parameters import VisionNodeConfig
from roboroos_vision.tracker import Odometry, Tracker


def formation(kicking_team: Team | None, world_team: Team = Team.OURS) -> dict:
    """(team, id) -> (x, y) of the kickoff formation with kicking_team kicking (None: nobody).

    Teams are the referee's (the world's); world_team is the one whose vision asks, and it is
    'ours' in the result (for Team.THEIRS the two teams are exchanged).
    """
    exchanged = {Team.OURS: Team.THEIRS, Team.THEIRS: Team.OURS}
    return {(p.team if world_team == Team.OURS else exchanged[p.team], p.robot_id):
            (p.x_m, p.y_m) for p in kickoff.kickoff_formation(kicking_team)}


class VisionCore:
    """The tracker with the referee's kickoffs and our robots' odometry."""

    def __init__(self, config: VisionNodeConfig, camera: CameraModel,
                 world_team: Team = Team.OURS):
        """world_team: the referee's team this vision serves (Team.THEIRS: the second stack of
        a team against team match)."""
        self.config = config
        self.world_team = Team(world_team)
        self.tracker = Tracker(config.to_core(), camera)
        self._odometry: dict[int, tuple[Odometry, float]] = {}
        self._stage: int | None = None
        if config.use_kickoff_formation:
            self.tracker.set_formation(formation(None, self.world_team))

    def configure(self, config: VisionNodeConfig) -> None:
        self.tracker.set_config(config.to_core())
        self.config = config

    def on_referee(self, stage: int, kickoff_side: int) -> bool:
        """A referee state; True when a kickoff began and every track restarted."""
        if not self.config.use_kickoff_formation:
            return False
        # a first state that is already KICKOFF counts: vision can hear the referee late. Across
        # hosts, in one of 26 runs on 2026-12-25, it did not restart at the kickoff, carried the
        # tracks it had made before the placement through the robots' jump into the formation,
        # and named ours 3 and 4 the other way round for the whole half (whether it heard the
        # KICKOFF first, which this covers, or only PLAY, was not recorded)
        entering = stage == Stage.KICKOFF and self._stage != Stage.KICKOFF
        self._stage = stage
        if not entering:
            return False
        # an unknown side value (a hostile message) places the formation with nobody kicking
        kicking = Side(kickoff_side).team if kickoff_side in set(Side) else None
        self.tracker.place(formation(kicking, self.world_team))
        return True

    def on_odometry(self, robot_id: int, odometry: Odometry, now_s: float) -> None:
        self._odometry[robot_id] = (odometry, now_s)

    def fresh_odometry(self, now_s: float) -> dict[int, Odometry] | None:
        """Our robots' wheel odometry not older than odometry_timeout_s (None: not used)."""
        if not self.config.use_odometry:
            return None
        return {i: odometry for i, (odometry, at_s) in self._odometry.items()
                if now_s - at_s <= self.config.odometry_timeout_s}
