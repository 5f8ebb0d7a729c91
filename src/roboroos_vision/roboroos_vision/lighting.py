"""Illumination estimate of one camera frame from the table's green (beyond the paper, section 2.2).

The paper's tracker used one user-set luminance threshold; in Singapore (section 4.4) the hall was
darker than the threshold assumed and the tracker failed. Here the frame's own field pixels tell
how bright the light is: a pixel is taken as table when it is clearly green (g > 1.5 r and
g > 1.5 b, a ratio test that does not depend on the light level), and the median green value of
those pixels in each vertical band of columns, divided by the nominal green
(roboroos_common.appearance.FIELD_RGB), is the gain of that band. A straight line fitted through
the band gains gives gain(u) per image column, which covers a uniform level change (0.4-1.3 of
nominal), a left-right gradient and per-frame flicker. Thresholds and colour prototypes are applied
to the pixel values divided by gain(u), i.e. to the image as it would look under nominal light.

Units: gains are ratios (1.0 = nominal light); u is the image column (pixels).
"""
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from roboroos_common import appearance

_MIN_FIELD_PIXELS_PER_BAND = 20


@dataclass(frozen=True)
class LightEstimate:
    """Gain of every image column relative to nominal light, and how it was found."""

    gain_per_column: np.ndarray   # (W,) float32, ratio
    level_ratio: float            # mean gain over the image
    field_pixels: int             # sampled table pixels the estimate rests on

    @property
    def reliable(self) -> bool:
        """False when too few table pixels were seen to trust the estimate."""
        return self.field_pixels >= 2 * _MIN_FIELD_PIXELS_PER_BAND


def nominal_light(width_px: int) -> LightEstimate:
    """The estimate used when adaptive light is off: gain 1 everywhere."""
    return LightEstimate(np.ones(width_px, dtype=np.float32), 1.0, 0)


def estimate_light(image: np.ndarray, bands: int = 8, step_px: int = 5,
                   min_gain_ratio: float = 0.1) -> LightEstimate:
    """Gain per column of an RGB image from its table-green pixels.

    Args:
        image: (H, W, 3) uint8 RGB.
        bands: number of vertical column bands whose median green is measured.
        step_px: sampling step in both directions (every step-th row and column).
        min_gain_ratio: lower bound of the returned gains (protects divisions).

    Returns:
        The estimate; with fewer than two usable bands the gain is uniform (the median of all
        table pixels), and with no table pixels at all it is 1 (nominal light).
    """
    height, width = image.shape[:2]
    sample = image[step_px // 2::step_px, step_px // 2::step_px].astype(np.int16)
    r, g, b = sample[..., 0], sample[..., 1], sample[..., 2]
    double_g = 2 * g
    is_field = (double_g > 3 * r) & (double_g > 3 * b) & (g > 8)
    band_key = _bands(width, sample.shape[1], bands, step_px)[1]
    # the median green of each band from one histogram of (band, green) over the table pixels
    # (the same value as np.median per band, without a sort per band)
    histogram = np.bincount((band_key[None, :] + g)[is_field],
                            minlength=bands * 256).reshape(bands, 256)
    counts = histogram.sum(axis=1)
    total = int(counts.sum())
    usable = counts >= _MIN_FIELD_PIXELS_PER_BAND
    if np.count_nonzero(usable) >= 2:
        cumulative = histogram[usable].cumsum(axis=1)
        n = counts[usable][:, None]
        lower = np.argmax(cumulative > (n - 1) // 2, axis=1)
        upper = np.argmax(cumulative > n // 2, axis=1)
        gains = (lower + upper) / 2.0 / float(appearance.FIELD_RGB[1])
        # least squares through the band gains: the columns' terms depend only on which bands
        # are usable, so they are made once per set (the same values as made every frame)
        x_offsets, x_spread, u_offsets = _fit_terms(width, sample.shape[1], bands, step_px,
                                                    usable.tobytes())
        gain_mean = gains.mean()
        slope = float((x_offsets * (gains - gain_mean)).sum() / x_spread)
        gain = gain_mean + slope * u_offsets
    elif total > 0:
        gain = np.full(width, float(np.median(g[is_field])) / float(appearance.FIELD_RGB[1]))
    else:
        gain = np.ones(width)
    gain = np.maximum(gain, min_gain_ratio).astype(np.float32)
    return LightEstimate(gain, float(gain.mean()), total)


@lru_cache(maxsize=8)
def _bands(width_px: int, sampled_columns: int, bands: int,
           step_px: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean column (px) of each band's samples, 256 x the band of every sampled column (a
    histogram key with the green value added) and every image column's centre (px)."""
    cols = (np.arange(sampled_columns) * step_px + step_px // 2).astype(np.float64)
    band_of_col = np.minimum((cols * bands / width_px).astype(int), bands - 1)
    centres = np.array([cols[band_of_col == band].mean() if np.any(band_of_col == band)
                        else np.nan for band in range(bands)])
    band_key = band_of_col * 256
    u = np.arange(width_px, dtype=np.float64) + 0.5
    for array in (centres, band_key, u):
        array.setflags(write=False)
    return centres, band_key, u


@lru_cache(maxsize=64)
def _fit_terms(width_px: int, sampled_columns: int, bands: int, step_px: int,
               usable: bytes) -> tuple[np.ndarray, float, np.ndarray]:
    """The line fit's column terms over the usable bands (usable: their bool mask's bytes):
    x - mean(x) for the bands' centres x (px), sum((x - mean(x))^2) and u - mean(x) for every
    image column u."""
    centres, _, u = _bands(width_px, sampled_columns, bands, step_px)
    x = centres[np.frombuffer(usable, dtype=bool)] + 0.5
    x_mean = x.mean()
    x_offsets, u_offsets = x - x_mean, u - x_mean
    for array in (x_offsets, u_offsets):
        array.setflags(write=False)
    return x_offsets, ((x - x_mean) ** 2).sum(), u_offsets
