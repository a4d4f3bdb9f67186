"""The safety interlock: its limits, and one set of rules applied sample by sample, whether the
loop streams its samples (closed loop) or hands over a whole record (the open-loop rollout).

A flutter test adds one more rule (``GrowingResponse``): a free response that grows. Once the
excitation has ended and its transient settled, a stable article's response can only lose
amplitude; a response that gains it is unstable, and a real flutter test stops the tunnel on it
before it reaches the end stops or the accelerometers' range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rig.experiment.errors import RigInputError
from rig.model.article import STINGERS


@dataclass
class Interlock:
    """The safety interlock's limits, as on the real rig's watchdog.

    Abort when an accelerometer is saturated (beyond +/-1.7 g) for ``saturation_s`` in total
    within any ``saturation_window_s`` (a vibrating wing saturates on part of each cycle, so
    the time is summed over a window rather than required in one stretch), when an armature
    arrives at its end stop (stroke / 2 from mid-stroke) ``stroke_hits`` times, or at once when
    the physics goes non-finite or MuJoCo resets it.
    """

    saturation_s: float = 0.05
    saturation_window_s: float = 0.5
    stroke_hits: int = 3
    growth: "GrowingResponse | None" = None

    def __post_init__(self) -> None:
        if self.growth is not None and not isinstance(self.growth, GrowingResponse):
            raise RigInputError(f"interlock: growth {self.growth!r} must be a GrowingResponse or None")
        if not (0 < self.saturation_s <= self.saturation_window_s):
            raise RigInputError(f"interlock: saturation time {self.saturation_s} s must be positive and within its window {self.saturation_window_s} s")
        if int(self.stroke_hits) != self.stroke_hits or self.stroke_hits < 1:
            raise RigInputError(f"interlock: stroke_hits {self.stroke_hits!r} must be a positive integer")

    def monitor(self, rate_hz: float, half_stroke_m: float) -> "InterlockMonitor":
        return InterlockMonitor(self, rate_hz, half_stroke_m)


@dataclass(frozen=True)
class GrowingResponse:
    """The flutter test's stop on a growing free response.

    The encoders' oscillation is measured over consecutive windows of ``period_s`` (one period of
    the watched root, so a sinusoid's window rms is its amplitude / sqrt 2 whatever its phase),
    each window's own mean removed (the static deflection under the air load is no
    oscillation), the four encoders' variances summed, from ``start_s`` (experiment time, s:
    after the excitation). The run stops when a window's rms exceeds ``factor`` x the quietest
    window's before it: a stable response's envelope only falls once the excitation has ended,
    an unstable root's rises from its lowest point and keeps rising. (The lowest, not the first
    window: the first still holds the faster, better damped roots' transient, which would delay
    the stop by the time that transient takes to fall below the growing root.) What ``factor``
    above 1 allows for is the encoders' noise
    and a beat: a stable root near the watched one's frequency, decaying more slowly, at up to
    (factor - 1) / (factor + 1) of its amplitude after the burst (1/9 at 1.25; the burst at the
    watched root's frequency makes it dominate) cannot lift the envelope past the limit, a
    stronger one can. A root growing at sigma (1/s) trips it about ln(factor) / sigma after the
    envelope's lowest point: a record of T s after it stops only roots growing faster than
    ln(factor) / T.
    """

    start_s: float
    period_s: float
    factor: float = 1.25

    def __post_init__(self) -> None:
        for name in ("start_s", "period_s", "factor"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise RigInputError(f"growing-response limit: {name} {v!r} must be a finite number")
        if self.start_s < 0 or self.period_s <= 0 or self.factor <= 1:
            raise RigInputError(f"growing-response limit: start {self.start_s!r} s >= 0, window {self.period_s!r} s > 0 "
                                f"and factor {self.factor!r} > 1 needed")


class _GrowthWatch:
    """``GrowingResponse``'s running sums over the current window (Python floats: it runs per sample)."""

    def __init__(self, limit: GrowingResponse, rate_hz: float):
        self.start = int(round(limit.start_s * rate_hz))
        self.n = max(2, int(round(limit.period_s * rate_hz)))
        self.limit2, self.factor, self.rate_hz = limit.factor ** 2, limit.factor, rate_hz
        self.ref = None  # the quietest window's summed variance so far
        self.ref_end = 0
        self.ratio_max = 0.0
        self.s1, self.s2, self.count = [0.0] * 4, [0.0] * 4, 0

    def check(self, k: int, encoder_m) -> None:
        if k < self.start:
            return
        x = encoder_m.tolist() if hasattr(encoder_m, "tolist") else list(encoder_m)
        s1, s2 = self.s1, self.s2
        for i in range(4):
            s1[i] += x[i]
            s2[i] += x[i] * x[i]
        self.count += 1
        if self.count < self.n:
            return
        n = self.count
        var = sum(b / n - (a / n) ** 2 for a, b in zip(s1, s2))
        self.s1, self.s2, self.count = [0.0] * 4, [0.0] * 4, 0
        if self.ref is not None:
            ratio2 = var / self.ref if self.ref > 0 else (math.inf if var > 0 else 0.0)
            self.ratio_max = max(self.ratio_max, math.sqrt(ratio2))
            if ratio2 > self.limit2:
                raise InterlockTrip(f"growing response: the encoders' oscillation over {n / self.rate_hz:.3g} s to t = "
                                    f"{(k + 1) / self.rate_hz:.4f} s is {math.sqrt(ratio2):.3f} x that of its quietest window "
                                    f"since the excitation (to t = {self.ref_end / self.rate_hz:.4f} s; limit {self.factor:g})")
        if self.ref is None or var < self.ref:
            self.ref, self.ref_end = var, k + 1


class InterlockTrip(Exception):
    """The interlock stopped the run; the message says why and when."""


class InterlockMonitor:
    """The interlock's running state over one run: the saturation window's counts and the end
    stops' arrivals (``hits``, per stinger)."""

    def __init__(self, limits: Interlock, rate_hz: float, half_stroke_m: float):
        self.rate_hz, self.half_stroke, self.stroke_hits = rate_hz, half_stroke_m, limits.stroke_hits
        self.sat_limit = max(1, int(round(limits.saturation_s * rate_hz)))
        self.sat_window = max(self.sat_limit, int(round(limits.saturation_window_s * rate_hz)))
        self.sat_ring = np.zeros((self.sat_window, 4), dtype=int)  # the window's flags, circular
        self.sat_count = np.zeros(4, dtype=int)
        self.over = np.zeros(4, dtype=bool)
        self.over_active = self.sat_active = False
        self.hits = np.zeros(4, dtype=int)
        self.growth = None if limits.growth is None else _GrowthWatch(limits.growth, rate_hz)

    def check(self, k: int, saturated: np.ndarray | None, encoder_m: np.ndarray) -> None:
        """Sample k: ``saturated`` (4,) flags (None: none saturates, the common case, kept cheap)
        and the encoders (4,) m. Raises InterlockTrip when a limit is reached."""
        if saturated is not None or self.sat_active:  # (all-zero window otherwise: nothing to do)
            now = np.zeros(4, dtype=int) if saturated is None else saturated.astype(int)
            slot = k % self.sat_window
            self.sat_count += now - self.sat_ring[slot]
            self.sat_ring[slot] = now
            self.sat_active = bool(self.sat_count.any())
            if self.sat_count.max() >= self.sat_limit:
                i = int(np.argmax(self.sat_count))
                raise InterlockTrip(f"accelerometer {i + 1} saturated for {self.sat_count[i] / self.rate_hz:.3f} s within "
                                    f"{self.sat_window / self.rate_hz:g} s (t = {k / self.rate_hz:.4f} s)")
        beyond = np.abs(encoder_m).max() >= self.half_stroke
        if beyond:
            over = np.abs(encoder_m) >= self.half_stroke
            self.hits += over & ~self.over  # a hit is an arrival at the end stop
            self.over = over
            if self.hits.max() >= self.stroke_hits:
                i = int(np.argmax(self.hits))
                raise InterlockTrip(f"armature {STINGERS[i]} hit its stroke limit {self.hits[i]} times (t = {k / self.rate_hz:.4f} s)")
        elif self.over_active:
            self.over = np.zeros(4, dtype=bool)
        self.over_active = beyond
        if self.growth is not None:
            self.growth.check(k, encoder_m)

    def first_trip(self, saturated: np.ndarray, encoder_m: np.ndarray) -> tuple[int, str] | None:
        """Samples 0 .. n-1 of a whole record, (n, 4) each, by the same rules: the sample at which
        the interlock trips and why, or None. Rows without saturation take the cheap path."""
        any_sat = saturated.any(axis=1)
        for k in range(len(saturated)):
            try:
                self.check(k, saturated[k] if any_sat[k] else None, encoder_m[k])
            except InterlockTrip as trip:
                return k, str(trip)
        return None


def growth_metadata(limits: Interlock, monitor: InterlockMonitor) -> dict:
    """The growing-response rule's settings and the largest window ratio it saw (the run's
    metadata; empty when the rule is off)."""
    g = limits.growth
    if g is None:
        return {}
    return {"interlock_growth_start_s": g.start_s, "interlock_growth_window_s": g.period_s, "interlock_growth_factor": g.factor,
            "interlock_growth_ratio_max": monitor.growth.ratio_max}
