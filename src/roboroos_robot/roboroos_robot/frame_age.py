"""Online estimate of the true frame age from what the robot sees (no ROS).

Section 3.3: "Given a reasonably accurate estimate of the frame age, the system works
effectively." The PC's packet carries its own estimate (issue 8, item 4c): in 'fixed' mode a
configured constant that may be wrong by tens of milliseconds, and it never includes the RF leg.
This estimator does not trust it. It uses the sequence numbers, the arrival times on the robot's
clock, and (for the absolute value) the robot's own encoder heading against the vision heading.

Model. The camera captures on a regular grid, frame period T (25 Hz): packet k (sequence
unwrapped) was captured at c_k = phi + k T on the robot's clock, phi the unknown grid phase. It
arrives at a_k = c_k + age_k, so the timing offset

    o_k = a_k - k T = phi + age_k

carries every change of the age (jitter, a stall, a step in the delay) packet by packet, and
timing alone can never separate phi from the age. Two parts therefore:

1. Timing: the typical offset f = median of o_k over the last timing_window_packets packets
   (robust to jitter and to a stall's few late packets; follows a step of the delay after about
   half a window). The typical age is f - phi; one packet's age is o_k - phi exactly.
2. Motion alignment, for phi: the vision heading v_k of packet k is the true heading at c_k, and
   the encoder-integrated heading h(t) is the same heading up to a constant offset. phi is the
   least-squares lag

       phi* = argmin_phi  sum_k (v_k - h(phi + k T) - b)^2,   b the fitted offset

   searched on a 1 ms grid over the ages min_age_s..max_age_s and refined by a parabola through
   the best three points (b is an offset plus a linear drift of the encoder heading, both
   fitted out, so they cannot pose as a lag). The slope of the cost is what identifies phi, so
   only variation of the turn rate informs it: a constant turn, or a steadily changing one,
   differs from its lagged self by what b absorbs. The standard error of the lag,
   se = rms residual / (std(omega) sqrt(n)), omega the detrended turn rate, gates a fit: a
   robot standing still, driving straight or turning steadily gives no fit, and the estimate
   keeps its previous phi. Before the first fits (two agreeing ones) phi comes from the packet's own
   frame_age (the 'packet' estimate, ready False); afterwards each fit moves phi by
   adapt_gain of the difference, at most max_step_s (bounded adaptation: one bad fit cannot
   throw the estimate, a changed phi is tracked at max_step_s per fit).

Units: seconds on the robot's clock (the clock of the encoder samples), radians. The 1 kHz
thread calls observe_motion() while the packet callback calls observe_packet(): the encoder
history has its own lock, held only to append or copy, so a fit never blocks the 1 kHz thread.
"""
import math
import threading
from collections import deque
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FrameAgeConfig:
    frame_period_s: float = 0.04            # camera frame period (s), 25 Hz
    sequence_modulus: int = 2 ** 32         # sequence numbers wrap at this (256 on the RF codec)
    timing_window_packets: int = 15         # median window of the timing offset (packets)
    motion_window_s: float = 2.0            # vision/encoder heading window of one fit (s)
    min_age_s: float = 0.0                  # lag search range (s)
    max_age_s: float = 0.4
    fit_every_packets: int = 5              # one motion fit per this many packets
    min_rate_std_rad_s: float = 0.3         # turn-rate variation a fit needs (rad/s)
    max_lag_se_s: float = 0.005             # largest standard error of an accepted fit (s)
    confirm_tolerance_s: float = 0.005      # first two fits must agree this well (s)
    adapt_gain: float = 0.15                # share of a fit's difference applied (0..1]
    max_step_s: float = 0.004               # largest change of phi per fit once ready (s)
    outlier_s: float = 0.03                 # packets this much later than typical skip fits (s)
    motion_sample_period_s: float = 0.005   # encoder heading is kept at this spacing (s)


def validate(config: FrameAgeConfig) -> list[str]:
    """The problems of a configuration, each naming the field (empty when it is usable)."""
    errors = []
    positive = ('frame_period_s', 'motion_window_s', 'max_lag_se_s', 'confirm_tolerance_s',
                'max_step_s', 'outlier_s', 'motion_sample_period_s')
    for name in positive:
        value = getattr(config, name)
        if not (math.isfinite(value) and value > 0.0):
            errors.append(f'{name}={value} must be > 0')
    if config.sequence_modulus < 4:
        errors.append(f'sequence_modulus={config.sequence_modulus} must be >= 4')
    if config.timing_window_packets < 1:
        errors.append(f'timing_window_packets={config.timing_window_packets} must be >= 1')
    if config.fit_every_packets < 1:
        errors.append(f'fit_every_packets={config.fit_every_packets} must be >= 1')
    if not (math.isfinite(config.min_age_s) and math.isfinite(config.max_age_s)
            and 0.0 <= config.min_age_s < config.max_age_s - 0.004):
        errors.append(f'min_age_s={config.min_age_s} s, max_age_s={config.max_age_s} s: need '
                      '0 <= min_age_s < max_age_s - 4 ms')
    if not (math.isfinite(config.min_rate_std_rad_s) and config.min_rate_std_rad_s >= 0.0):
        errors.append(f'min_rate_std_rad_s={config.min_rate_std_rad_s} must be >= 0')
    if not (0.0 < config.adapt_gain <= 1.0):
        errors.append(f'adapt_gain={config.adapt_gain} must be in (0, 1]')
    return errors


@dataclass(frozen=True)
class FrameAgeEstimate:
    """age_s: typical capture-to-arrival age (s); ready: phi came from motion fits, not from
    the packet's own frame_age; source 'motion' or 'packet'; lag_se_s: standard error of the
    last accepted fit (inf before one); fits_accepted / fits_rejected: counters."""
    age_s: float
    ready: bool
    source: str
    lag_se_s: float
    fits_accepted: int
    fits_rejected: int


class FrameAgeEstimator:
    """Capture-grid phase from motion, age changes from packet timing (see the module doc)."""

    def __init__(self, config: FrameAgeConfig | None = None):
        self.config = config or FrameAgeConfig()
        errors = validate(self.config)
        if errors:
            raise ValueError('; '.join(errors))
        self._lock = threading.Lock()         # packet-side state
        self._motion_lock = threading.Lock()  # encoder history only: the 1 kHz thread never
        #                                       waits for a fit (about 1.4 ms)
        history_s = self.config.motion_window_s + self.config.max_age_s + 1.0
        enc_len = int(history_s / self.config.motion_sample_period_s) + 16
        self._enc_t: deque[float] = deque(maxlen=enc_len)
        self._enc_h: deque[float] = deque(maxlen=enc_len)
        vis_len = int(self.config.motion_window_s / self.config.frame_period_s) + 1
        self._vis: deque[tuple[int, float, float]] = deque(maxlen=vis_len)  # k, heading, o_k
        self._offsets: deque[float] = deque(maxlen=self.config.timing_window_packets)
        self._prior: deque[float] = deque(maxlen=self.config.timing_window_packets)
        self._last_raw: int | None = None
        self._last_k = 0
        self._last_arrival_s = 0.0
        self._phi: float | None = None       # from motion fits once ready
        self._candidate: float | None = None
        self._since_fit = 0
        self._lag_se_s = math.inf
        self.fits_accepted = 0
        self.fits_rejected = 0

    # --- inputs -------------------------------------------------------------------------------

    def observe_motion(self, time_s: float, heading_rad: float) -> None:
        """One encoder sample: cumulative (unwrapped) encoder-integrated heading at time_s."""
        if not (math.isfinite(time_s) and math.isfinite(heading_rad)):
            return
        with self._motion_lock:
            if self._enc_t and time_s - self._enc_t[-1] < self.config.motion_sample_period_s:
                return
            self._enc_t.append(time_s)
            self._enc_h.append(heading_rad)

    def observe_packet(self, sequence: int, arrival_s: float, reported_age_s: float,
                       vision_heading_rad: float | None = None) -> float | None:
        """One accepted packet; returns its own age estimate (s), None when it is ignored.

        Args:
            sequence: the packet's sequence number (wraps at sequence_modulus).
            arrival_s: reception time on the robot's clock (s).
            reported_age_s: the packet's frame_age (s): the prior before motion fits.
            vision_heading_rad: this robot's heading in the packet (rad), None when not seen.
        """
        if not (math.isfinite(arrival_s) and math.isfinite(reported_age_s)):
            return None
        config = self.config
        with self._lock:
            k = self._unwrap(int(sequence), arrival_s)
            if k is None:
                return None
            offset = arrival_s - k * config.frame_period_s
            self._offsets.append(offset)
            self._prior.append(offset - reported_age_s)
            if vision_heading_rad is not None and math.isfinite(vision_heading_rad):
                if self._vis:
                    previous = self._vis[-1][1]
                    heading = previous + math.remainder(vision_heading_rad - previous,
                                                        2.0 * math.pi)
                else:
                    heading = vision_heading_rad
                self._vis.append((k, heading, offset))
            self._since_fit += 1
            if self._since_fit >= config.fit_every_packets:
                self._since_fit = 0
                self._fit()
            return offset - self._phase()

    # --- outputs ------------------------------------------------------------------------------

    def estimate(self) -> FrameAgeEstimate:
        """The current typical capture-to-arrival age and how far to trust it."""
        with self._lock:
            ready = self._phi is not None
            age = math.nan if not self._offsets else float(np.median(self._offsets)) - self._phase()
            return FrameAgeEstimate(age, ready, 'motion' if ready else 'packet', self._lag_se_s,
                                    self.fits_accepted, self.fits_rejected)

    def estimate_s(self) -> tuple[float, bool]:
        """(typical age in s, ready): the short form of estimate()."""
        current = self.estimate()
        return current.age_s, current.ready

    def capture_time_s(self, sequence: int) -> float | None:
        """Capture time of the last packet with this (raw) sequence on the robot's clock, if it
        is the last one observed; None otherwise."""
        with self._lock:
            if self._last_raw is None or int(sequence) != self._last_raw:
                return None
            return self._phase() + self._last_k * self.config.frame_period_s

    # --- internals ----------------------------------------------------------------------------

    def _phase(self) -> float:
        if self._phi is not None:
            return self._phi
        return float(np.median(self._prior)) if self._prior else 0.0

    def _unwrap(self, raw: int, arrival_s: float) -> int | None:
        """Unwrapped sequence index; re-anchors the grid on a restart or a long silence."""
        config = self.config
        modulus = config.sequence_modulus
        raw %= modulus
        if self._last_raw is None:
            self._last_raw, self._last_k, self._last_arrival_s = raw, 0, arrival_s
            return 0
        delta = (raw - self._last_raw) % modulus
        silence_s = arrival_s - self._last_arrival_s
        if delta == 0 or (delta > modulus // 2 and silence_s < 0.5 * modulus
                          * config.frame_period_s):
            return None                      # duplicate or out of order
        if delta > modulus // 2 or silence_s > 0.5 * modulus * config.frame_period_s:
            self._reanchor(raw, arrival_s)  # restart or wrap ambiguity: keep the age, new grid
            return 0
        self._last_raw, self._last_arrival_s = raw, arrival_s
        self._last_k += delta
        return self._last_k

    def _reanchor(self, raw: int, arrival_s: float) -> None:
        age = (float(np.median(self._offsets)) - self._phase()) if self._offsets else None
        self._offsets.clear()
        self._prior.clear()
        self._vis.clear()
        self._candidate = None
        self._last_raw, self._last_k, self._last_arrival_s = raw, 0, arrival_s
        if self._phi is not None and age is not None:
            self._phi = arrival_s - age      # k = 0 now; same typical age as before

    def _fit(self) -> None:
        """One motion fit over the vision window; updates phi when it is good enough."""
        config = self.config
        with self._motion_lock:
            enc_t = np.fromiter(self._enc_t, float)
            enc_h = np.fromiter(self._enc_h, float)
        if len(self._vis) < 8 or enc_t.size < 8 or not self._offsets:
            return
        typical = float(np.median(self._offsets))
        vis = np.array(self._vis)
        keep = vis[:, 2] - typical < config.outlier_s
        ks, headings = vis[keep, 0], vis[keep, 1]
        ages = np.arange(config.min_age_s, config.max_age_s + 5e-4, 0.001)
        phis = typical - ages
        base = ks * config.frame_period_s
        inside = ((phis.min() + base >= enc_t[0]) & (phis.max() + base <= enc_t[-1]))
        if inside.sum() < 8:
            self.fits_rejected += 1
            return
        base, headings = base[inside], headings[inside]
        times = phis[:, None] + base[None, :]
        # Detrend: the encoder heading differs from the field heading by an offset and a slow
        # drift (wheel slip, track error); both are fitted out, so they cannot pose as a lag.
        design = np.stack([np.ones_like(base), base - base.mean()], axis=1)
        projector = np.eye(base.size) - design @ np.linalg.pinv(design)
        residual = (headings[None, :] - np.interp(times, enc_t, enc_h)) @ projector
        cost = (residual ** 2).mean(axis=1)
        best = int(np.argmin(cost))
        if best in (0, len(cost) - 1):
            self.fits_rejected += 1
            return
        left, mid, right = cost[best - 1], cost[best], cost[best + 1]
        curvature = left - 2.0 * mid + right
        shift = 0.5 * (left - right) / curvature if curvature > 0.0 else 0.0
        age = ages[best] + shift * 0.001
        # The cost's slope in the lag is the turn rate at the samples, detrended like the
        # residual: its spread is the excitation, and it sets the fit's standard error.
        rate = np.diff(enc_h) / np.diff(enc_t)
        rate_at = np.interp(times[best], 0.5 * (enc_t[1:] + enc_t[:-1]), rate) @ projector
        rate_std = float(rate_at.std())
        if rate_std < max(config.min_rate_std_rad_s, 1e-9):
            self.fits_rejected += 1
            return
        se = math.sqrt(max(mid, 0.0)) / (rate_std * math.sqrt(base.size))
        if se > config.max_lag_se_s:
            self.fits_rejected += 1
            return
        self._lag_se_s = se
        self.fits_accepted += 1
        phi_fit = typical - age
        if self._phi is None:
            if (self._candidate is not None
                    and abs(phi_fit - self._candidate) <= config.confirm_tolerance_s):
                self._phi = 0.5 * (phi_fit + self._candidate)
            self._candidate = phi_fit
            return
        step = config.adapt_gain * (phi_fit - self._phi)
        self._phi += max(-config.max_step_s, min(config.max_step_s, step))
