"""On-board robot software (paper section 3): 25 Hz cognitive loop (occupancy grid, flood fill,
kicking, path integration) and 1 kHz schema/servo loop."""
