name: ball_in_corner
description: The ball resting in their right-hand corner (stuck-ball / drop-ball tests).
ball: {x_m: 1.33, y_m: -0.72}
robots: []
