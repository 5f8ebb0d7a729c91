"""Shared field geometry (RoboCup-98 small-size), grid conversions, the robot hardware interface and node plumbing used by every roboroos package."""
