# Robot hardware interface, topic backend: cumulative encoder counts.
# header.stamp: the sample time of the counts.
std_msgs/Header header
int64 left_counts
int64 right_counts
uint32 counts_per_rev
