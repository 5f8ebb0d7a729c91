"""Wheel and encoder geometry shared by the simulator (which serves it) and the robot (which uses it).

A robot's on-board computer sees only encoder counts and sets a PWM duty per wheel (paper 2.5);
these constants turn counts into wheel travel. Frame: wheel angle positive when the robot drives
forward (+x of the robot body).
"""
import math

WHEEL_RADIUS_M = 0.025
WHEEL_TRACK_M = 0.10            # distance between the two wheel contact points
COUNTS_PER_WHEEL_REV = 2048     # quadrature counts per wheel revolution (after the gearbox)
METRES_PER_COUNT = 2.0 * math.pi * WHEEL_RADIUS_M / COUNTS_PER_WHEEL_REV
