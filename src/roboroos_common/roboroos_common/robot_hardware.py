"""Wheel, encoder and performance figures shared by the simulator (which serves them) and the robot.

A robot's on-board computer sees only encoder counts and sets a PWM duty per wheel (paper 2.5);
these constants turn counts into wheel travel. Frame: wheel angle positive when the robot drives
forward (+x of the robot body).
"""
import math

WHEEL_RADIUS_M = 0.025
WHEEL_TRACK_M = 0.10            # distance between the two wheel contact points
COUNTS_PER_WHEEL_REV = 2048     # quadrature counts per wheel revolution (after the gearbox)
METRES_PER_COUNT = 2.0 * math.pi * WHEEL_RADIUS_M / COUNTS_PER_WHEEL_REV

# Performance limits the simulator's motor and traction models must produce (paper 2.5), and which
# the robot software may assume (its "datasheet"). PWM 1.0 on both wheels settles at the top speed.
FIELD_MAX_ACCEL_MPS2 = 3.6
FIELD_TOP_SPEED_MPS = 3.4
GOALKEEPER_MAX_ACCEL_MPS2 = 8.1
GOALKEEPER_TOP_SPEED_MPS = 2.5   # not in the paper: our choice for a four-motor, low-geared keeper
PLAYING_SPEED_MPS = 1.0          # general navigation (paper 4.3)
KICK_ACCEL_MPS2 = 3.0            # paper 3.2.2
KICK_SPEED_MPS = 3.0
KICK_TRAVERSE_M = 0.36
