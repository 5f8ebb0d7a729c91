"""What things look like to the overhead camera under nominal light (RGB, 0-255).

Our five robots are identical from above (paper 2.2): a black cover with a front and a back marker
on the body's x axis; front and back differ only in colour. Opponents have a dark blue cover and
one yellow centre marker, so they are told apart from ours. The renderer draws these; the tracker
starts its prototypes from them.
"""
FIELD_RGB = (34, 112, 52)
WALL_RGB = (235, 235, 230)
GOAL_RGB = (90, 90, 90)          # the floor of the goal box, darker than the table
BALL_RGB = (255, 128, 0)

OUR_COVER_RGB = (18, 18, 18)
OUR_FRONT_MARKER_RGB = (250, 90, 210)   # magenta
OUR_BACK_MARKER_RGB = (90, 235, 250)    # cyan

THEIR_COVER_RGB = (30, 40, 120)
THEIR_MARKER_RGB = (245, 225, 40)       # yellow

MARKER_RADIUS_M = 0.025
MARKER_OFFSET_M = 0.045   # front marker at +offset, back at -offset along the robot's heading
THEIR_MARKER_RADIUS_M = 0.03
