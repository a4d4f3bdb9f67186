"""The flutter margin's partner root in the wind tunnel: its own excitation and identification.

The Zimmerman-Weissenburger margin pairs the watched root with a partner (``wind_tunnel._partner_mode``,
heave in configuration 0), damped several times more: it is gone within seconds of a burst at
the watched root's frequency, so the watched root's 20 s decay holds little of it.
At subcritical speeds in the open loop the run therefore starts with a burst at the partner's
pre-test frequency and a free-decay window of a few of its time constants (``partner_block``),
and the partner's pole is fitted on that window with the watched root known and the window's
other roots modelled (``identify_partner``, ``window_roots``).
"""

from __future__ import annotations

import math

import numpy as np

PARTNER_BURST_CYCLES = 3
PARTNER_SETTLE_S = 0.2  # after the burst, before the window: the stingers' drive settles
PARTNER_WINDOW_TAU = 5.0  # time constants of the partner's pre-test decay: its amplitude down to e^-5
PARTNER_MIN_S = 4.0
WINDOW_MAX_ZETA = 0.3  # the window's roots fitted beside the partner: structural, not the air's lags


def partner_block(p_part: complex, p_watched: complex) -> tuple[float, float, float]:
    """The partner's burst and free-decay window (s from the run's start), as (burst end, window
    start, window end): a sine burst at the pre-test partner root ``p_part`` (1/s) of as many
    cycles as put the watched root ``p_watched`` outside its spectrum's main lobe (an N-cycle
    burst's lobe reaches f / N from its frequency f; at least ``PARTNER_BURST_CYCLES``), then
    ``PARTNER_SETTLE_S`` and ``PARTNER_WINDOW_TAU`` time constants of the partner's pre-test decay
    (at least ``PARTNER_MIN_S``)."""
    f, fw = abs(p_part.imag) / (2 * np.pi), abs(p_watched.imag) / (2 * np.pi)
    cycles = max(PARTNER_BURST_CYCLES, math.ceil(f / max(abs(f - fw), 1e-6 * f)))
    burst = cycles / f
    window = max(PARTNER_WINDOW_TAU / max(-p_part.real, 1e-6), PARTNER_MIN_S)
    return burst, burst + PARTNER_SETTLE_S, burst + PARTNER_SETTLE_S + window


def _damped_basis(t: np.ndarray, poles) -> np.ndarray:
    cols = [np.ones_like(t)]
    for p in poles:
        e = np.exp(p.real * t)
        cols += [e * np.cos(p.imag * t), e * np.sin(p.imag * t)]
    return np.column_stack(cols)


def identify_partner(signal: np.ndarray, rate_hz: float, block: tuple[float, float, float], p_part: complex,
                     p_watched: complex, others=()) -> complex | None:
    """The partner's pole (1/s) from its own free-decay window ``block`` (``partner_block``) of
    ``signal`` (n, c): a least-squares fit of two damped sinusoids with shared poles on every
    channel (variable projection: amplitudes and phases linear, the partner's pole nonlinear,
    started at the pre-test ``p_part``), the watched root held at ``p_watched``, the pole
    identified from its own 20 s decay. Why not ERA's nearest pole: in a window a few partner
    time constants long, beside a root close in frequency and far less damped, the ERA's pole
    moved with the order and the window's start and length (README, The article in air); with
    the watched root known the window holds one unknown root. ``others``: the pre-test poles of
    the window's other roots (``window_roots``), fitted free beside the partner from there: a
    root left out of the model biases the partner (the pitch and, in the loaded configurations,
    the roll beside the heave at 0.9 V_f: README, The article in air). None if the fit fails."""
    from scipy import optimize, signal as sps

    a, b = int(round(block[1] * rate_hz)), int(round(block[2] * rate_hz))
    # Low-passed over the whole record and then cut: a filter run on the window alone distorts
    # its first samples, where a heavily damped root has most of its amplitude (it biased the
    # partner's frequency on a synthetic window: README).
    q = max(1, int(rate_hz / (12 * abs(p_part.imag) / (2 * np.pi))))
    y = np.asarray(signal[:b + 64 * q], dtype=float)
    if q > 1:
        y = sps.decimate(y - y[a:b].mean(axis=0), q, axis=0, ftype="fir", zero_phase=True)
    y = y[-(-a // q):b // q]
    if len(y) < 30:
        return None
    scale = y.std(axis=0)
    y = y[:, scale > 0] / scale[scale > 0]
    t = np.arange(len(y)) * q / rate_hz

    free = [p_part, *others]

    def residual(x):
        B = _damped_basis(t, [complex(x[2 * i], x[2 * i + 1]) for i in range(len(free))] + [p_watched])
        c = np.linalg.lstsq(B, y, rcond=None)[0]
        return (y - B @ c).ravel()

    try:
        r = optimize.least_squares(residual, np.ravel([[p.real, abs(p.imag)] for p in free]), x_scale="jac")
    except (ValueError, np.linalg.LinAlgError):
        return None
    p = complex(r.x[0], abs(r.x[1]))
    return p if r.success and np.isfinite(p) else None



def window_roots(roots, rate_hz: float, p_part: complex, p_watched: complex) -> list[complex]:
    """The pre-test roots (1/s) fitted free beside the partner in its window: of ``roots`` (the
    pre-test model's eigenvalues at the run's speed), every oscillatory one in the band the
    partner's fit keeps (below a quarter of its decimated sample rate, where the low-pass leaves
    the record unattenuated) and damped under ``WINDOW_MAX_ZETA`` (not an aerodynamic lag's),
    except the partner and the watched root themselves."""
    q = max(1, int(rate_hz / (12 * abs(p_part.imag) / (2 * np.pi))))
    band = 2 * np.pi * rate_hz / q / 4
    own = 1e-6 * abs(p_part)
    return [complex(p) for p in roots if 0 < p.imag < band and -p.real < WINDOW_MAX_ZETA * abs(p)
            and min(abs(p - p_part), abs(p - p_watched)) > own]
