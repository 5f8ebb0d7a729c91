"""The words every layer shares: teams, referee sides and stages, command kinds, poses (no ROS).

One definition each, used by the simulator, the referee, vision, MAPS, the RF link, the robots and
the match runner alike (STYLE.md: rj_gameplay's single world-model vocabulary). The enum values
equal the roboroos_msgs constants, so a core value goes into a message field unchanged
(tests/unit/test_vocabulary.py checks each against the message definitions).

Field frame (REP 103): metres, radians counter-clockwise from +x; our team attacks +x.
"""
import math
from dataclasses import dataclass
from enum import IntEnum


class Team(IntEnum):
    """Which team a robot plays for; values equal RobotObservation.TEAM_*."""

    OURS = 0
    THEIRS = 1

    @property
    def label(self) -> str:
        """'ours' or 'theirs': the word in scenario files, parameters, block names and logs."""
        return self.name.lower()

    @classmethod
    def from_label(cls, label: object) -> 'Team':
        """The team a label names.

        Raises:
            ValueError: label is neither 'ours' nor 'theirs'.
        """
        for team in cls:
            if label == team.label:
                return team
        raise ValueError(f"team {label!r} must be 'ours' or 'theirs'")

    @property
    def side(self) -> 'Side':
        """The referee's name for this team."""
        return Side.OURS if self == Team.OURS else Side.THEIRS


_TEAM_OF_CODE = {int(team): team for team in Team}


def team_of(code) -> Team | None:
    """The Team of a message's team code, None for any other value: a dict lookup where
    Team(code) looks up and raises (ground truth names ten robots fifty times a second)."""
    try:
        return _TEAM_OF_CODE.get(code)
    except TypeError:              # unhashable: no team code either
        return None


class Side(IntEnum):
    """A team as the referee names it (kick-offs); values equal RefereeState.SIDE_*."""

    NONE = 0
    OURS = 1
    THEIRS = 2

    @property
    def label(self) -> str:
        """'none', 'ours' or 'theirs' (parameters and logs)."""
        return self.name.lower()

    @property
    def other(self) -> 'Side':
        """The opposing side (NONE stays NONE)."""
        return {Side.OURS: Side.THEIRS, Side.THEIRS: Side.OURS}.get(self, Side.NONE)

    @property
    def team(self) -> Team | None:
        """The team this side names (None for NONE)."""
        return {Side.OURS: Team.OURS, Side.THEIRS: Team.THEIRS}.get(self)


class Stage(IntEnum):
    """Match stages; values equal RefereeState.STAGE_* (docs/referee_opponents.md)."""

    PRE_GAME = 0
    HALT = 1
    PLACEMENT = 2
    KICKOFF = 3
    PLAY = 4
    HALF_TIME = 5
    FULL_TIME = 6


class CommandKind(IntEnum):
    """MAPS commands (paper 2.3); values equal PlannerCommand.HALT/KICK/GOTO/KICKOFF."""

    HALT = 0
    KICK = 1
    GOTO = 2
    KICKOFF = 3


@dataclass(frozen=True)
class RobotPose:
    """One robot's pose in the field frame (robot_id 0-4; our 0 is the goalkeeper)."""

    team: Team
    robot_id: int
    x_m: float
    y_m: float
    heading_rad: float


@dataclass(frozen=True)
class BallState:
    """The ball's position (m) and velocity (m/s) in the field frame."""

    x_m: float
    y_m: float
    vx_mps: float = 0.0
    vy_mps: float = 0.0

    @property
    def speed_mps(self) -> float:
        return math.hypot(self.vx_mps, self.vy_mps)
