# Everything vision found in one camera image.
# header.stamp is the camera CAPTURE time (copied from the image), frame_id "field".
std_msgs/Header header
uint32 frame_number
builtin_interfaces/Duration processing_time   # image received -> frame published
RobotObservation[] robots                     # both teams; missing robots carry valid=false
BallObservation ball
TrackEvent[] events
