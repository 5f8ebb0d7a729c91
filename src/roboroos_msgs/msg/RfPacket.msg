# The broadcast packet of paper section 2.4, as a receiver gets it.
# header.stamp: transmission time at the PC (wall clock).
std_msgs/Header header
uint32 sequence                       # increments by one per transmitted packet
uint32 frame_number                   # camera frame index of the vision frame the packet was
                                      # planned from (VisionFrame.frame_number): counts every
                                      # capture, so frames vision dropped leave gaps
builtin_interfaces/Duration frame_age # the PC's estimate of (transmission time - capture time)
RobotObservation[] robots             # all 10 robots, ours first (ids 0-4), then theirs
BallObservation ball
PlannerCommand[] commands             # one per robot of ours
