"""Shared by every roboroos package: field geometry and grid, camera calibration,
the robot hardware interface, node plumbing and the ros2 CLI subset."""
