name: kickoff
description: Both teams lined up in their own halves (the default poses), ball on the centre spot.
ball: {x_m: 0.0, y_m: 0.0}
robots: []
