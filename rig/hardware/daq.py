"""The NI PCI-6229 data acquisition card as the rig sees it: 500 Hz, 16-bit, +/-10 V.

Analog inputs and outputs share the same converter model: a sample is clipped to the range and
rounded to the nearest code. Codes run from -2**15 to 2**15 - 1, so the most positive value a
channel can hold is one LSB below +range (+9.999695 V), as on the real card.
"""

from __future__ import annotations

import math

import numpy as np

SAMPLE_RATE_HZ = 500.0
RANGE_V = 10.0
BITS = 16
# The analog outputs' wiring, in rig.model.article.STINGERS order (gust_left, aileron_left,
# gust_right, aileron_right): the disturbance pair and the control pair.
DISTURBANCE_AO = (0, 2)
CONTROL_AO = (1, 3)
# Computational delay of the real-time loop: from the analog inputs' sampling to the analog
# outputs' update. Simulink Real-Time runs a single-rate model as one task per timer tick that
# reads the input blocks, computes the outputs (the discrete controller's D y[k] included) and
# writes the output blocks in the same tick, before it updates the states; the output therefore
# lags its inputs by the task's execution time, not by a sample. For this loop that time is of
# order 0.1 ms: the PCI-6229 multiplexes its inputs through one converter at 250 kS/s (4 us a
# channel, 8 analog channels with the force gauges: 32 us), a 40-state controller is a few
# microseconds, and the four outputs' update and settling are microseconds more. The rig models
# it as 0.25 ms (half of the parameter file's 0.5 ms physics step), which bounds that estimate from
# above; at a longer step the loop gives the step in which it falls the mean force. Status: derived from how the target
# executes (Callahan 2019: Simulink Real-Time, PCI-6229, 500 Hz); the thesis does not publish a
# measured task execution time. Earlier versions wrote the output one full sample late.
COMPUTE_DELAY_S = 0.25e-3


class DriveLimitError(ValueError):
    """A requested analog-output drive lies outside the DAQ's +/-10 V range (or is not finite)."""


def lsb_v(range_v: float = RANGE_V, bits: int = BITS) -> float:
    """One converter step (V): 2 range / 2**bits (0.305 mV for +/-10 V, 16 bits)."""
    return 2.0 * range_v / 2 ** bits


def quantize(volts, range_v: float = RANGE_V, bits: int = BITS) -> np.ndarray:
    """Volts (any shape) as the converter holds them: clipped to the range, rounded to the LSB.

    Non-finite samples are refused: a NaN on an output would otherwise become an arbitrary code.
    """
    v = np.asarray(volts, dtype=float)
    if not np.all(np.isfinite(v)):
        raise DriveLimitError(f"non-finite sample {v[~np.isfinite(v)].flat[0]!r} given to the {bits}-bit converter")
    q = lsb_v(range_v, bits)
    codes = np.clip(np.round(v / q), -(2 ** (bits - 1)), 2 ** (bits - 1) - 1)
    return codes * q


_LSB = lsb_v()
_CODE_LO, _CODE_HI = -(2 ** (BITS - 1)), 2 ** (BITS - 1) - 1


def quantize_sample(volts: np.ndarray) -> np.ndarray:
    """``quantize`` on the default range for one finite sample (a short vector), without the
    argument checks: the per-sample loop's converter, held equal to ``quantize`` by the tests."""
    codes = np.rint(volts / _LSB)  # what np.round does at 0 decimals, minus its wrapper
    np.maximum(codes, _CODE_LO, out=codes)
    np.minimum(codes, _CODE_HI, out=codes)
    return codes * _LSB


def quantize_values(volts) -> list[float]:
    """``quantize_sample`` on a few finite Python floats, as Python floats: the same IEEE
    operations (round half to even, clamp, scale), without numpy's per-call cost on 4 values.
    One explicit loop: the clamp as comparisons, not ``min``/``max`` calls, halves its cost."""
    out = []
    for v in volts:
        c = round(v / _LSB)
        out.append((_CODE_LO if c < _CODE_LO else _CODE_HI if c > _CODE_HI else c) * _LSB)
    return out


class OutputStage:
    """The analog outputs as the loop writes them, one sample (4 floats) at a time: clipped to
    +/-10 V as the card does (the clipped samples counted in ``clipped``), then 16-bit codes;
    returns a list of floats."""

    def __init__(self) -> None:
        self.clipped = 0

    def __call__(self, wanted) -> list[float]:
        w = [float(x) for x in wanted]
        for x in w:
            if not -RANGE_V <= x <= RANGE_V:  # also catches NaN: the rare path, checked whole
                if not all(math.isfinite(x) for x in w):
                    raise DriveLimitError("non-finite drive requested (controller or disturbance output)")
                self.clipped += 1
                w = [min(max(x, -RANGE_V), RANGE_V) for x in w]
                break
        return quantize_values(w)


def check_drive(volts, where: str) -> np.ndarray:
    """Refuse a drive beyond +/-10 V before it reaches the card; returns it as a float array.

    Raises DriveLimitError naming the worst value, its index and ``where`` it came from (e.g.
    "excitation 'sine-dwell', input 1"); the real card would silently clip it.
    """
    v = np.asarray(volts, dtype=float)
    bad = ~np.isfinite(v) | (np.abs(np.nan_to_num(v, nan=np.inf)) > RANGE_V)
    if np.any(bad):
        mag = np.where(bad, np.abs(np.nan_to_num(v, nan=np.inf)), -1.0)
        idx = np.unravel_index(int(np.argmax(mag)), v.shape) if v.ndim else ()
        worst = v[idx] if v.ndim else float(v)
        at = "" if v.ndim == 0 else f" at index {int(idx[0])}" if v.ndim == 1 else f" at index {tuple(int(i) for i in idx)}"
        raise DriveLimitError(f"{where}: drive {worst:+.4g} V{at} is outside the DAQ's +/-{RANGE_V:g} V analog-output range")
    return v
