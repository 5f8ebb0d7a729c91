name: static_obstacles
description: >
  Navigation through stationary obstacles: our robot 1 near our goal, the ball near their goal,
  the five opponents parked across the middle of the field (use with the opponents' 'static'
  strategy). Our other robots wait along our goal line.
ball: {x_m: 1.0, y_m: 0.1}
robots:
  - {team: ours, id: 0, x_m: -1.25, y_m: 0.0, heading_rad: 0.0}
  - {team: ours, id: 1, x_m: -1.0, y_m: -0.3, heading_rad: 0.0}
  - {team: ours, id: 2, x_m: -1.2, y_m: 0.6, heading_rad: 0.0}
  - {team: ours, id: 3, x_m: -1.2, y_m: -0.6, heading_rad: 0.0}
  - {team: ours, id: 4, x_m: -0.9, y_m: 0.6, heading_rad: 0.0}
  - {team: theirs, id: 0, x_m: 1.25, y_m: 0.0, heading_rad: 3.14159}
  - {team: theirs, id: 1, x_m: -0.4, y_m: -0.2, heading_rad: 1.5708}
  - {team: theirs, id: 2, x_m: 0.0, y_m: 0.25, heading_rad: 0.0}
  - {team: theirs, id: 3, x_m: 0.3, y_m: -0.35, heading_rad: 0.7}
  - {team: theirs, id: 4, x_m: 0.6, y_m: 0.15, heading_rad: -0.5}
