# One robot as seen from above, in the field frame (origin at the field centre, x toward the
# opponent goal, y to the left, metres, radians; REP 103).
uint8 TEAM_OURS=0
uint8 TEAM_THEIRS=1

uint8 team
uint8 id            # 0-4 within the team; our 0 is the goalkeeper
float64 x           # m
float64 y           # m
float64 heading     # rad, counter-clockwise from +x, in (-pi, pi]
float32 confidence  # 0 (guess) .. 1 (certain); 0 with valid=false means not seen this frame
bool valid          # false: not detected in this frame (the pose is the last prediction)
