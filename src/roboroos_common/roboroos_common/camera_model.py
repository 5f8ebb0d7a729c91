"""Calibration of the overhead camera: field metres <-> image pixels (paper 2.2: 376x217, 25 Hz).

The camera looks straight down on the field centre. Image column u grows with field +x, image row v
grows with field -y (image "up" is field +y). Pixel (u, v) covers [u, u+1) x [v, v+1); its centre
is (u + 0.5, v + 0.5). Only the renderer and the tracker use this module.
"""
from dataclasses import dataclass


@dataclass(frozen=True)
class CameraModel:
    """Orthographic overhead camera; 8.3 mm/px shows 3.12 x 1.80 m: table, walls and goals."""

    width_px: int = 376
    height_px: int = 217
    metres_per_pixel: float = 0.0083

    def field_to_pixel(self, x_m: float, y_m: float) -> tuple[float, float]:
        """Continuous pixel coordinates (u, v) of a field point."""
        return (self.width_px / 2.0 + x_m / self.metres_per_pixel,
                self.height_px / 2.0 - y_m / self.metres_per_pixel)

    def pixel_to_field(self, u_px: float, v_px: float) -> tuple[float, float]:
        """Field point (m) at continuous pixel coordinates (u, v)."""
        return ((u_px - self.width_px / 2.0) * self.metres_per_pixel,
                (self.height_px / 2.0 - v_px) * self.metres_per_pixel)
