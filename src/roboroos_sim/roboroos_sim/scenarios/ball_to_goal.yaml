name: ball_to_goal
description: The ball rolling at 1.5 m/s toward the middle of their goal (x = +1.37 m), robots clear.
ball: {x_m: 0.9, y_m: 0.0, vx_mps: 1.5, vy_mps: 0.0}
robots:
  - {team: theirs, id: 0, x_m: 1.0, y_m: 0.6, heading_rad: 3.14159}
