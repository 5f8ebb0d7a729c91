# The ball as seen from above, field frame (metres). Velocity is filled by whoever can estimate it
# (ground truth, or a tracker); 0 when unknown.
float64 x           # m
float64 y           # m
float64 vx          # m/s
float64 vy          # m/s
float32 confidence  # 0..1
bool valid          # false: not detected in this frame
