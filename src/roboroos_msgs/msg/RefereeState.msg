# Referee output. header.stamp: wall clock at publication.
uint8 STAGE_PRE_GAME=0
uint8 STAGE_HALT=1        # everything stops
uint8 STAGE_PLACEMENT=2   # robots and ball are moved by hand (the simulator places them)
uint8 STAGE_KICKOFF=3     # kickoff_side may kick; everyone else stays in its half
uint8 STAGE_PLAY=4
uint8 STAGE_HALF_TIME=5
uint8 STAGE_FULL_TIME=6

uint8 SIDE_NONE=0
uint8 SIDE_OURS=1
uint8 SIDE_THEIRS=2

std_msgs/Header header
uint8 stage
uint8 half                              # 1 or 2
uint16 score_ours
uint16 score_theirs
builtin_interfaces/Duration time_left   # in the current half
uint8 kickoff_side
string last_event                       # e.g. "goal ours", "drop ball"
