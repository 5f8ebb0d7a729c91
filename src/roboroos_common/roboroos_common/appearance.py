"""What things look like to the overhead camera under nominal light (RGB, 0-255).

Our five robots are identical from above (paper 2.2): a black cover with a front and a back marker
on the body's x axis; front and back differ only in colour. Opponents have a dark blue cover and
one yellow centre marker, so they are told apart from ours. The renderer draws these; the tracker
starts its prototypes from them.

A team against team match (both sides run the roboroos stack, docs/vision.md "Team against
team") needs a second scheme with headings: `roboroos_b`, the same black cover with a red front
and a blue back marker. Each scheme is a `TeamAppearance` in `APPEARANCES`; the renderer draws a
team by the scheme it is given and the tracker looks for the schemes it is told its team and the
opponents wear. The marker colours are chosen far apart (RGB distance): roboroos_b's red is 186
from our magenta and 120 from the ball's orange, its blue 153 from our cyan, and neither is
green enough to count as table in the light estimate (g > 1.5 r and g > 1.5 b).
"""
from dataclasses import dataclass

from roboroos_common.vocabulary import Team

FIELD_RGB = (34, 112, 52)
WALL_RGB = (235, 235, 230)
GOAL_RGB = (90, 90, 90)          # the floor of the goal box, darker than the table
BALL_RGB = (255, 128, 0)

OUR_COVER_RGB = (18, 18, 18)
OUR_FRONT_MARKER_RGB = (250, 90, 210)   # magenta
OUR_BACK_MARKER_RGB = (90, 235, 250)    # cyan

B_FRONT_MARKER_RGB = (220, 20, 40)      # red: the second roboroos team's front
B_BACK_MARKER_RGB = (40, 90, 250)       # blue: ... and its back

THEIR_COVER_RGB = (30, 40, 120)
THEIR_MARKER_RGB = (245, 225, 40)       # yellow

MARKER_RADIUS_M = 0.025
MARKER_OFFSET_M = 0.045   # front marker at +offset, back at -offset along the robot's heading
THEIR_MARKER_RADIUS_M = 0.03


@dataclass(frozen=True)
class TeamAppearance:
    """One team's robots from above: a black cover with front and back markers (heading
    known), or a coloured cover with one centre marker (heading known modulo pi)."""

    name: str
    cover_rgb: tuple
    front_marker_rgb: tuple | None = None    # front/back scheme
    back_marker_rgb: tuple | None = None
    centre_marker_rgb: tuple | None = None   # centre-marker scheme

    @property
    def has_heading_markers(self) -> bool:
        """True for the front/back scheme, which the tracker's stages 1 and 2 find."""
        return self.front_marker_rgb is not None


ROBOROOS = TeamAppearance('roboroos', OUR_COVER_RGB, OUR_FRONT_MARKER_RGB, OUR_BACK_MARKER_RGB)
ROBOROOS_B = TeamAppearance('roboroos_b', OUR_COVER_RGB, B_FRONT_MARKER_RGB, B_BACK_MARKER_RGB)
SCRIPTED = TeamAppearance('scripted', THEIR_COVER_RGB, centre_marker_rgb=THEIR_MARKER_RGB)
APPEARANCES: dict[str, TeamAppearance] = {a.name: a for a in (ROBOROOS, ROBOROOS_B, SCRIPTED)}

# who wears what unless told otherwise: our robots the roboroos scheme, opponents the scripted one
DEFAULT_APPEARANCES: dict[Team, str] = {Team.OURS: ROBOROOS.name, Team.THEIRS: SCRIPTED.name}


def appearance_errors(name: str, field_name: str) -> list[str]:
    """Errors of an appearance name (empty when it is one of APPEARANCES)."""
    if name in APPEARANCES:
        return []
    return [f'{field_name} {name!r} must be one of ' + ', '.join(sorted(APPEARANCES))]
