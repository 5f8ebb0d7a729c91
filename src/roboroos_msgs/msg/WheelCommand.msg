# Robot hardware interface, topic backend: PWM duty per wheel. header.stamp: when it was computed.
std_msgs/Header header
float32 left_pwm    # -1 .. 1 (full reverse .. full forward)
float32 right_pwm
