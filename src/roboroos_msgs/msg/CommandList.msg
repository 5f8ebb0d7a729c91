# The team's commands for one processed frame. header.stamp: capture time of the vision frame
# they were planned from.
std_msgs/Header header
uint32 frame_number
PlannerCommand[] commands
