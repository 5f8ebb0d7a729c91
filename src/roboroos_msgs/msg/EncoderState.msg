# Robot hardware interface, topic backend: cumulative encoder counts.
# header.stamp: the sample time of the counts.
std_msgs/Header header
int64 left_counts
int64 right_counts
uint32 counts_per_rev
# Which counter the counts come from: a simulator takes a new id each time it starts (its
# counts start at 0 again), so a robot carries its odometry on across the restart.
uint64 counter_id
