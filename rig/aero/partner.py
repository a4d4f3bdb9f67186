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

from rig.aero import coulomb_decay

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


def identify_partner(signal: np.ndarray, rate_hz: float, block: tuple[float, float, float], p_part: complex,
                     p_watched: complex, others=(), excursions=None, friction_n: float | None = None) -> complex | None:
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
    the roll beside the heave at 0.9 V_f: README, The article in air). ``excursions`` and
    ``friction_n`` (N): the bearings' Coulomb friction in the model at the size identified on the
    watched root's decay, held (``rig.aero.coulomb_decay``): the window, a few of the partner's
    time constants, holds too little of it to tell its size from the partner's damping (README).
    None if the fit fails."""
    fit = coulomb_decay.identify_roots(signal, rate_hz, int(round(block[1] * rate_hz)), int(round(block[2] * rate_hz)),
                                       abs(p_part.imag) / (2 * np.pi), [p_part, *others], [p_watched],
                                       excursions=excursions if friction_n is not None else None, friction_n=friction_n)
    return None if fit is None else fit.roots[0]


def window_roots(roots, rate_hz: float, p_part: complex, p_watched: complex) -> list[complex]:
    """The pre-test roots (1/s) fitted free beside the partner in its window: of ``roots`` (the
    pre-test model's eigenvalues at the run's speed), every oscillatory one in the band the
    partner's fit keeps (below a quarter of its decimated sample rate, where the low-pass leaves
    the record unattenuated) and damped under ``WINDOW_MAX_ZETA`` (not an aerodynamic lag's),
    except the partner and the watched root themselves."""
    q = max(1, int(rate_hz / (12 * abs(p_part.imag) / (2 * np.pi))))
    return coulomb_decay.band_roots(roots, rate_hz, q, (p_part, p_watched), WINDOW_MAX_ZETA)
