# One MAPS command for one of our robots (paper section 2.3).
uint8 HALT=0      # stop (Halt schema); x, y unused
uint8 KICK=1      # kick the ball toward (x, y): field frame, metres
uint8 GOTO=2      # move to grid cell (x, y): column 0..29 along +x, row 0..14 along +y (30x15 grid)
uint8 KICKOFF=3   # restart kick: x = kick direction in rad (field frame), y unused

uint8 robot_id
uint8 command
float64 x
float64 y
