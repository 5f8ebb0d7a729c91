"""Online estimate of the true frame age from what the robot sees (no ROS).

Section 3.3: "Given a reasonably accurate estimate of the frame age, the system works
effectively." The PC's packet carries its own estimate (docs/maps_rf.md, "Frame age"): in 'fixed'
mode a configured constant that may be wrong by tens of milliseconds, and it never includes the
RF leg.
This estimator does not trust it. It uses the packets' camera frame numbers, the arrival times on
the robot's clock, and (for the absolute value) the robot's own encoder heading against the vision
heading.

Model. The camera captures on a regular grid, frame period T (25 Hz; the simulated camera's
capture_grid.py keeps it so): the packet of camera frame k (RfPacket.frame_number, unwrapped;
frames vision dropped or the link lost are gaps in k, which is why the packet's sequence number,
counting transmitted packets, will not do) was captured at c_k = phi + k T on the robot's clock,
phi the unknown grid phase. It arrives at a_k = c_k + age_k, so the timing offset

    o_k = a_k - k T = phi + age_k

carries every change of the age (jitter, a stall, a step in the delay) packet by packet, and
timing alone can never separate phi from the age. Two parts therefore:

1. Timing: the typical offset f = median of o_k over the last timing_window_packets packets
   (robust to jitter and to a stall's few late packets; follows a step of the delay after about
   half a window). The typical age is f - phi; one packet's age is o_k - phi exactly.
2. Motion alignment, for phi: the vision heading v_k of packet k is the true heading at c_k, and
   the encoder-integrated heading h(t) is the same heading up to an offset, a slow drift and a
   scale (a skid-steered robot, like the four-wheel goalkeeper, turns less than its wheels say:
   1.21x in the plain simulator). phi is the least-squares lag

       phi* = argmin_phi  sum_k (v_k - s h(phi + k T) - b)^2,   b (and, with fit_scale, s)
                                                                 fitted per lag, else s = 1

   searched on a 1 ms grid over the ages min_age_s..max_age_s and refined by a parabola through
   the best three points (b is an offset plus a linear drift of the encoder heading, both
   fitted out, so they cannot pose as a lag; s, with fit_scale, must lie in
   min_scale_ratio..1/min_scale_ratio). The slope of the cost is what identifies phi, so
   only variation of the turn rate informs it: a constant turn, or a steadily changing one,
   differs from its lagged self by what b absorbs. The standard error of the lag,
   se = rms residual / (std(omega) sqrt(n)), omega the detrended turn rate, gates a fit: a
   robot standing still, driving straight or turning steadily gives no fit, and the estimate
   keeps its previous phi. So does an rms residual above max_residual_rad (0.03 rad, about
   three times vision noise plus the packet's 1.4 deg heading steps): the wheels slipped
   (pushing, being pushed), the encoder heading is not the body's, and in the graph such fits
   came out tens of ms long. Until confirm_fits (3) accepted fits in a row agree within
   confirm_tolerance_s, phi comes from the packet's own frame_age (the 'packet' estimate,
   ready False); afterwards each fit moves phi by
   adapt_gain of the difference, at most max_step_s (bounded adaptation: one bad fit cannot
   throw the estimate, a changed phi is tracked at max_step_s per fit).

FrameAgeSource (at the end) is the robot core's use of it (robot_core.py): per packet, the
packet's own frame_age ('packet' mode, the paper's) or the estimator's per-packet age once ready
('estimated'), counted back from the arrival on the robot's clock.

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
    sequence_modulus: int = 2 ** 32         # frame numbers wrap at this (256 for one byte)
    restart_after_packets: int = 5          # this many backward frame numbers in a row: restart
    timing_window_packets: int = 15         # median window of the timing offset (packets)
    motion_window_s: float = 2.0            # vision/encoder heading window of one fit (s)
    min_age_s: float = 0.0                  # lag search range (s)
    max_age_s: float = 0.4
    fit_every_packets: int = 5              # one motion fit per this many packets
    min_rate_std_rad_s: float = 0.3         # turn-rate variation a fit needs (rad/s)
    max_lag_se_s: float = 0.005             # largest standard error of an accepted fit (s)
    max_residual_rad: float = 0.03          # largest rms heading residual of an accepted fit (rad)
    fit_scale: bool = False                 # fit the encoder heading's scale too (skid steer)
    min_scale_ratio: float = 0.5            # fitted scales outside this..1/this are rejected
    confirm_fits: int = 3                   # accepted fits in a row that must agree at first
    confirm_tolerance_s: float = 0.005      # ... this well (max - min, s)
    adapt_gain: float = 0.15                # share of a fit's difference applied (0..1]
    max_step_s: float = 0.004               # largest change of phi per fit once ready (s)
    outlier_s: float = 0.03                 # packets this much later than typical skip fits (s)
    motion_sample_period_s: float = 0.005   # encoder heading is kept at this spacing (s)


def validate(config: FrameAgeConfig) -> list[str]:
    """The problems of a configuration, each naming the field (empty when it is usable)."""
    errors = []
    positive = ('frame_period_s', 'motion_window_s', 'max_lag_se_s', 'max_residual_rad',
                'confirm_tolerance_s', 'max_step_s', 'outlier_s', 'motion_sample_period_s')
    for name in positive:
        value = getattr(config, name)
        if not (math.isfinite(value) and value > 0.0):
            errors.append(f'{name}={value} must be > 0')
    if config.sequence_modulus < 4:
        errors.append(f'sequence_modulus={config.sequence_modulus} must be >= 4')
    if config.restart_after_packets < 1:
        errors.append(f'restart_after_packets={config.restart_after_packets} must be >= 1')
    if config.timing_window_packets < 1:
        errors.append(f'timing_window_packets={config.timing_window_packets} must be >= 1')
    if config.confirm_fits < 1:
        errors.append(f'confirm_fits={config.confirm_fits} must be >= 1')
    if config.fit_every_packets < 1:
        errors.append(f'fit_every_packets={config.fit_every_packets} must be >= 1')
    if not (math.isfinite(config.min_age_s) and math.isfinite(config.max_age_s)
            and 0.0 <= config.min_age_s < config.max_age_s - 0.004):
        errors.append(f'min_age_s={config.min_age_s} s, max_age_s={config.max_age_s} s: need '
                      '0 <= min_age_s < max_age_s - 4 ms')
    if not (math.isfinite(config.min_rate_std_rad_s) and config.min_rate_std_rad_s >= 0.0):
        errors.append(f'min_rate_std_rad_s={config.min_rate_std_rad_s} must be >= 0')
    if not (0.0 < config.min_scale_ratio <= 1.0):
        errors.append(f'min_scale_ratio={config.min_scale_ratio} must be in (0, 1]')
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
        self._backward = 0                   # consecutive backward frame numbers
        self._last_k = 0
        self._last_arrival_s = 0.0
        self._phi: float | None = None       # from motion fits once ready
        self._candidates: deque[float] = deque(maxlen=self.config.confirm_fits)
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

    def observe_packet(self, frame_number: int, arrival_s: float, reported_age_s: float,
                       vision_heading_rad: float | None = None) -> float | None:
        """One accepted packet; returns its own age estimate (s), None when it is ignored.

        Args:
            frame_number: the packet's camera frame number (wraps at sequence_modulus).
            arrival_s: reception time on the robot's clock (s).
            reported_age_s: the packet's frame_age (s): the prior before motion fits.
            vision_heading_rad: this robot's heading in the packet (rad), None when not seen.
        """
        if not (math.isfinite(arrival_s) and math.isfinite(reported_age_s)):
            return None
        config = self.config
        with self._lock:
            k = self._unwrap(int(frame_number), arrival_s)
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

    @property
    def ready(self) -> bool:
        """phi comes from motion fits (not from the packets' own frame_age)."""
        with self._lock:
            return self._phi is not None

    def estimate_s(self) -> tuple[float, bool]:
        """(typical age in s, ready): the short form of estimate()."""
        current = self.estimate()
        return current.age_s, current.ready

    # --- internals ----------------------------------------------------------------------------

    def _phase(self) -> float:
        if self._phi is not None:
            return self._phi
        return float(np.median(self._prior)) if self._prior else 0.0

    def _unwrap(self, raw: int, arrival_s: float) -> int | None:
        """Unwrapped frame index; re-anchors the grid on a restart or a long silence.

        A frame number behind the last one is ignored (duplicate, out of order), unless
        restart_after_packets of them come in a row: the PC's vision restarted its count."""
        config = self.config
        modulus = config.sequence_modulus
        raw %= modulus
        if self._last_raw is None:
            self._last_raw, self._last_k, self._last_arrival_s = raw, 0, arrival_s
            return 0
        delta = (raw - self._last_raw) % modulus
        silence_s = arrival_s - self._last_arrival_s
        long_silence = silence_s > 0.5 * modulus * config.frame_period_s
        if delta == 0:
            return None                      # duplicate
        if delta > modulus // 2 and not long_silence:
            self._backward += 1
            if self._backward < config.restart_after_packets:
                return None                  # out of order
        self._backward = 0
        if delta > modulus // 2 or long_silence:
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
        self._candidates.clear()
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
        vision = headings @ projector
        encoder = np.interp(times, enc_t, enc_h) @ projector
        if config.fit_scale:
            # a skid-steered or slipping robot turns less than its wheels say: the encoder
            # heading's scale is fitted per lag too (v = s h + offset + drift)
            power = (encoder ** 2).sum(axis=1)
            scales = np.where(power > 1e-12, encoder @ vision / np.maximum(power, 1e-12), 1.0)
        else:
            scales = np.ones(len(ages))
        residual = vision[None, :] - scales[:, None] * encoder
        cost = (residual ** 2).mean(axis=1)
        best = int(np.argmin(cost))
        scale = float(scales[best])
        if not config.min_scale_ratio <= scale <= 1.0 / config.min_scale_ratio:
            self.fits_rejected += 1
            return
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
        rate_at = scale * np.interp(times[best], 0.5 * (enc_t[1:] + enc_t[:-1]), rate) @ projector
        rate_std = float(rate_at.std())
        if rate_std < max(config.min_rate_std_rad_s, 1e-9):
            self.fits_rejected += 1
            return
        se = math.sqrt(max(mid, 0.0)) / (rate_std * math.sqrt(base.size))
        if se > config.max_lag_se_s or math.sqrt(max(mid, 0.0)) > config.max_residual_rad:
            self.fits_rejected += 1
            return
        self._lag_se_s = se
        self.fits_accepted += 1
        phi_fit = typical - age
        if self._phi is None:
            self._candidates.append(phi_fit)
            if (len(self._candidates) == config.confirm_fits
                    and max(self._candidates) - min(self._candidates)
                    <= config.confirm_tolerance_s):
                self._phi = float(np.mean(self._candidates))
            return
        step = config.adapt_gain * (phi_fit - self._phi)
        self._phi += max(-config.max_step_s, min(config.max_step_s, step))


# --- which age the robot applies (frame_age_mode, robot_core.py) ----------------------------

FRAME_AGE_MODES = ('packet', 'estimated')


@dataclass(frozen=True)
class AppliedAge:
    """The age a packet's vision data is counted back by, and from when.

    capture time = stamp_ns - age_s: in 'packet' use stamp_ns is the packet's transmission stamp
    (the PC's clock, as the paper's robots assume it is theirs); an estimated age is measured from
    the arrival on the robot's own clock (the clock of its encoders), so stamp_ns is the arrival.
    source: 'packet' or 'estimated'; problem: why an estimate was not used ('' if none)."""
    age_s: float
    stamp_ns: int
    source: str
    problem: str = ''


class FrameAgeSource:
    """The frame age to apply per packet: the packet's own, or the estimator's once ready.

    mode 'packet' (the paper's robots) uses the packet's frame_age; 'estimated' feeds every
    packet to a FrameAgeEstimator and uses its per-packet age once ready (the packet's before,
    and for any estimate outside 0..max_applied_age_s). observe_motion is the estimator's (for
    the 1 kHz thread), None in 'packet' mode.
    """

    def __init__(self, mode: str = 'packet', config: FrameAgeConfig | None = None,
                 max_applied_age_s: float = 1.0):
        self._config = config or FrameAgeConfig()
        self.max_applied_age_s = max_applied_age_s
        self.estimator: FrameAgeEstimator | None = None
        self.mode = ''
        self.set_mode(mode)

    def set_mode(self, mode: str) -> None:
        """Switch modes; a switch to 'estimated' starts a fresh estimator."""
        if mode not in FRAME_AGE_MODES:
            raise ValueError(f'frame_age_mode={mode!r} is not one of {FRAME_AGE_MODES}')
        if mode == self.mode:
            return
        self.mode = mode
        self.estimator = FrameAgeEstimator(self._config) if mode == 'estimated' else None

    @property
    def observe_motion(self):
        return None if self.estimator is None else self.estimator.observe_motion

    def apply(self, frame_number: int, arrival_ns: int, stamp_ns: int, packet_age_s: float,
              vision_heading_rad: float | None) -> AppliedAge:
        """The age to apply to one accepted packet.

        Args:
            frame_number: the packet's camera frame number.
            arrival_ns: reception time on the robot's clock (ns, the encoders' clock).
            stamp_ns: the packet's transmission stamp (ns).
            packet_age_s: the packet's frame_age (s).
            vision_heading_rad: this robot's heading in the packet, None when not seen.
        """
        packet = AppliedAge(packet_age_s, stamp_ns, 'packet')
        estimator = self.estimator
        if estimator is None:
            return packet
        age_s = estimator.observe_packet(frame_number, arrival_ns * 1e-9, packet_age_s,
                                         vision_heading_rad)
        if age_s is None or not estimator.ready:
            return packet
        if not 0.0 <= age_s <= self.max_applied_age_s:
            return AppliedAge(packet_age_s, stamp_ns, 'packet',
                              f'estimated frame age {age_s:.3f} s is outside 0..'
                              f'{self.max_applied_age_s:.3f} s: the packet\'s used')
        return AppliedAge(age_s, arrival_ns, 'estimated')
