"""Where the referee puts the robots for a kickoff ("moved by hand", paper 2.3).

A rule of the game, so both the referee (which places them) and the team's vision (which then
knows which of its identical robots stands where) read it from here. Field frame, metres,
radians; Team.OURS attacks +x, Team.THEIRS attacks -x; the ball is at the centre.
"""
import math

from roboroos_common import field
from roboroos_common.vocabulary import RobotPose, Team

KICKOFF_CLEARANCE_M = 0.25   # the defending side keeps this far from the ball at a kickoff


def kickoff_formation(kicking_team: Team | None) -> tuple[RobotPose, ...]:
    """Both teams' poses for a kickoff taken by kicking_team (None: nobody kicks).

    Every robot is in its own half; each goalkeeper (id 0) stands in front of its goal facing
    along the goal line (it moves sideways along it); the kicking side's robot 1 stands behind
    the ball facing the opponent goal; the defending side keeps KICKOFF_CLEARANCE_M away.
    """
    half_length = field.HALF_LENGTH_M
    keeper_x = half_length - field.ROBOT_LENGTH_M / 2.0 - 0.02
    kicker_x = field.BALL_RADIUS_M + field.ROBOT_LENGTH_M / 2.0 + 0.02
    clear_x = KICKOFF_CLEARANCE_M + field.ROBOT_LENGTH_M / 2.0
    poses = []
    for team in Team:
        # Formation written for a team in the -x half attacking +x, mirrored for theirs.
        first = (kicker_x if kicking_team == team else clear_x, 0.0)
        layout = [(keeper_x, 0.0), first, (0.45, 0.40), (0.45, -0.40), (0.85, 0.0)]
        sign = -1.0 if team == Team.OURS else 1.0
        for robot_id, (depth_m, y_m) in enumerate(layout):
            if robot_id == field.GOALKEEPER_ID:
                heading = math.pi / 2.0
            else:
                heading = 0.0 if team == Team.OURS else math.pi
            poses.append(RobotPose(team, robot_id, sign * depth_m, y_m, heading))
    return tuple(poses)
