"""The safety interlock: its limits, and one set of rules applied sample by sample, whether the
loop streams its samples (closed loop) or hands over a whole record (the open-loop rollout).

A flutter test adds one more rule (``GrowingResponse``): a free response that grows, judged by
an on-line estimate of its growth rate. A real flutter test stops the tunnel on it before the
response reaches the end stops or the accelerometers' range.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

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
    the physics goes non-finite or MuJoCo resets it; with ``growth`` (a ``GrowingResponse``, off by
    default) also when a flutter test's free response grows.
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

    def monitor(self, rate_hz: float, half_stroke_m: float, samples: int | None = None) -> "InterlockMonitor":
        """The rules' running state for one run of ``samples`` experiment samples (None: not known,
        so the growing-response rule has no closing estimate)."""
        return InterlockMonitor(self, rate_hz, half_stroke_m, samples)


@dataclass(frozen=True)
class GrowingResponse:
    """The flutter test's stop on a growing free response: an on-line estimate of the watched
    root's growth rate from the free decay so far, stopping the run when it is positive.

    From ``start_s`` (experiment time, s: the free decay's start, after the excitation) the four
    encoders are kept; once ``first_s`` of them are in, every ``every_s`` after, and at the
    record's last sample (so the stretch after the last regular estimate is judged too), ``estimate``
    (the encoders (n, 4) m from ``start_s`` on -> the growth rate Re p, 1/s, of the watched root,
    or None when it cannot tell) is asked. The run stops when ``confirm`` estimates in a row are
    positive: zero damping is the flutter boundary itself, and an identification separates the
    watched root from the stable roots that beat with it, which an amplitude rule on the raw
    encoders cannot (a stable partner root a fifth of the watched root's amplitude lifts the
    envelope by half from a beat's trough). ``confirm`` > 1 keeps one noisy estimate from a
    short record from stopping a stable run. Below flutter the estimates stay negative; within
    their scatter of the boundary they can go either way.
    """

    start_s: float
    every_s: float
    first_s: float
    estimate: Callable = field(compare=False)
    confirm: int = 2

    def __post_init__(self) -> None:
        for name in ("start_s", "every_s", "first_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise RigInputError(f"growing-response limit: {name} {v!r} must be a finite number of seconds")
        if self.start_s < 0 or self.every_s <= 0 or self.first_s <= 0:
            raise RigInputError(f"growing-response limit: start {self.start_s!r} s >= 0, every {self.every_s!r} s > 0 "
                                f"and first {self.first_s!r} s > 0 needed")
        if not callable(self.estimate):
            raise RigInputError(f"growing-response limit: estimate {self.estimate!r} must be callable")
        if int(self.confirm) != self.confirm or self.confirm < 1:
            raise RigInputError(f"growing-response limit: confirm {self.confirm!r} must be a positive integer")


class _GrowthWatch:
    """``GrowingResponse``'s record since its start and its estimates so far."""

    def __init__(self, limit: GrowingResponse, rate_hz: float, samples: int | None = None):
        self.limit, self.rate_hz = limit, rate_hz
        self.last = None if samples is None else int(samples) - 1  # the record's last sample: a closing estimate
        self.start = int(round(limit.start_s * rate_hz))
        self.first = max(2, int(round(limit.first_s * rate_hz)))
        self.every = max(1, int(round(limit.every_s * rate_hz)))
        self.buf = np.zeros((max(self.first, 1024), 4))
        self.n = 0
        self.rates: list[tuple[float, float | None]] = []  # (t s, estimate 1/s)
        self.positive = 0

    def check(self, k: int, encoder_m) -> None:
        if k < self.start:
            return
        if self.n == len(self.buf):
            self.buf = np.concatenate([self.buf, np.zeros_like(self.buf)])
        self.buf[self.n] = encoder_m
        self.n += 1
        if self.n < self.first or ((self.n - self.first) % self.every and k != self.last):
            return
        g = self.limit.estimate(self.buf[:self.n])
        g = None if g is None or not math.isfinite(g) else float(g)
        t = (k + 1) / self.rate_hz
        self.rates.append((t, g))
        self.positive = self.positive + 1 if g is not None and g > 0 else 0
        if self.positive >= self.limit.confirm:
            shown = ", ".join(f"{r:+.4f} at {s:.2f} s" for s, r in self.rates[-self.limit.confirm:])
            raise InterlockTrip(f"growing response: the free decay's growth rate identified on-line is positive in "
                                f"{self.limit.confirm} estimates in a row ({shown}; 1/s, t = {t:.4f} s)")


class InterlockTrip(Exception):
    """The interlock stopped the run; the message says why and when."""


class InterlockMonitor:
    """The interlock's running state over one run: the saturation window's counts and the end
    stops' arrivals (``hits``, per stinger)."""

    def __init__(self, limits: Interlock, rate_hz: float, half_stroke_m: float, samples: int | None = None):
        self.rate_hz, self.half_stroke, self.stroke_hits = rate_hz, half_stroke_m, limits.stroke_hits
        self.sat_limit = max(1, int(round(limits.saturation_s * rate_hz)))
        self.sat_window = max(self.sat_limit, int(round(limits.saturation_window_s * rate_hz)))
        self.sat_ring = np.zeros((self.sat_window, 4), dtype=int)  # the window's flags, circular
        self.sat_count = np.zeros(4, dtype=int)
        self.over = np.zeros(4, dtype=bool)
        self.over_active = self.sat_active = False
        self.hits = np.zeros(4, dtype=int)
        self.growth = None if limits.growth is None else _GrowthWatch(limits.growth, rate_hz, samples)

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
        e, hs = encoder_m.tolist(), self.half_stroke  # Python floats: numpy's per-call cost dominates at 4 values
        beyond = max(e) >= hs or min(e) <= -hs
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
    """The growing-response rule's settings and its estimates, [t s, growth rate 1/s or None]
    (the run's metadata; empty when the rule is off)."""
    g = limits.growth
    if g is None:
        return {}
    return {"interlock_growth_start_s": g.start_s, "interlock_growth_every_s": g.every_s, "interlock_growth_first_s": g.first_s,
            "interlock_growth_confirm": g.confirm,
            "interlock_growth_rates_1_s": [[t, r] for t, r in monitor.growth.rates]}
