"""pymunk simulator of the RoboRoos field: world, motors, encoders, overhead camera, referee
and opponents."""
