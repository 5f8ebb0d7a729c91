# A robot node's view of itself, published at the cognitive rate (25 Hz).
uint8 MODE_HALTED=0
uint8 MODE_NAVIGATE=1
uint8 MODE_KICK=2
uint8 MODE_KICKOFF=3
uint8 MODE_GOALKEEPER=4
uint8 MODE_NO_LINK=5        # no packet for too long: halted for safety

uint8 SCHEMA_HALT=0
uint8 SCHEMA_TRAVERSE=1
uint8 SCHEMA_ALIGN=2
uint8 SCHEMA_CURVE=3

std_msgs/Header header
uint8 robot_id
uint8 mode
uint8 schema
int16 target_cell_x          # goal cell of navigation, -1 if none
int16 target_cell_y
int16 next_cell_x            # cell chosen by the flood fill, -1 if none
int16 next_cell_y
uint8 kick_case              # 0 none, 1-4 the paper's four kicking cases
geometry_msgs/Pose2D compensated_pose   # vision pose + path integration since capture (m, rad)
builtin_interfaces/Time pose_stamp      # wall-clock time compensated_pose is for (packet use)
float32 frame_age            # s, age of the packet's vision data when used (the one applied)
float32 packet_frame_age     # s, the frame age the packet carried (the PC's estimate)
float32 cognitive_rate_hz    # measured
float32 schema_rate_hz       # measured
uint32 packets_received
uint32 packets_rejected
uint32 aligns_started        # Align schemas chosen after a non-Align one, since start
uint32 aligns_same_target    # of them, with the grid step to drive unchanged (twitching)
