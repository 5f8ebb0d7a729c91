# Everything vision found in one camera image.
# header.stamp is the camera CAPTURE time (copied from the image), frame_id "field".
std_msgs/Header header
uint32 frame_number   # camera frame index: 1 for the first image vision processed, then up by
                      # the camera periods between capture stamps, so dropped frames leave gaps
                      # (/sim/ground_truth instead numbers its states 0, 1, 2, ...)
builtin_interfaces/Duration processing_time   # image received -> frame published
RobotObservation[] robots                     # both teams; missing robots carry valid=false
BallObservation ball
TrackEvent[] events
