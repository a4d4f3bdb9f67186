"""Free-decay roots beside the stingers' bearing friction: the Coulomb force as a known-shape input.

The armatures' bearings (``rig.hardware.actuators``, MuJoCo frictionloss) are Coulomb friction:
on each armature a force of fixed size F_k against its velocity, F_k (-sign v_k). A linear fit
of a free decay takes its work for damping, and its share grows as the amplitude falls (over a
cycle of a single mode it removes a fixed amplitude, 4 F / (m w^2), where a viscous term removes
a fixed fraction: Den Hartog 1931), so near flutter, where the linear damping is small, the linear
fit's root is biased (README, The article in air). Here the decay is modelled as what the twin
is, a linear system (the aeroelastic roots) driven by the bearings' forces: the encoders measure
the armatures' positions, so the sign of each one's velocity, the force's shape in time, is
known from the record (``friction_signs``); the pre-test model (the p-method's state space, the
stingers' forces as inputs, the armatures' excursions as outputs) turns those shapes into the
friction's forced response on the encoders (``friction_response``), every root's share of it
and its output shape included, and one unknown is left: the force's size F (N, the same on the
four bearings: one part number), fitted linearly beside the free decay's amplitudes
(``fit_roots``), or held where a window is too short to tell it from damping. So the friction's
size is identified from the decay, not given, and the fitted roots are the linear system's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# The sign's smoothing (m/s): MuJoCo's frictionloss is a soft constraint, its force rising through
# a band of velocities to F; measured on the twin in a margin run (configuration 0, 0.6 V_f: each
# armature's frictionloss force against its velocity, 0.33 F at 1-3e-5 m/s, 0.90 F at 3e-5-1e-4,
# F above), an L1 fit of F tanh(v / v0) gives v0 = 4.7e-5 m/s (README, The article in air).
V0_M_S = 5e-5
FREQUENCY_BOUND = 0.3
ZETA_BOUND = 0.5


def friction_signs(encoders: np.ndarray, rate_hz: float, cutoff_hz: float, v0: float = V0_M_S) -> np.ndarray:
    """-tanh(v / v0) (n, c) of the armatures' velocities v, differentiated from the encoders
    (n, c; m) low-passed at ``cutoff_hz`` (zero phase; the 1 um counts would make the sign
    flicker at every turn): the shape in time of each bearing's Coulomb force (its size F
    times this, N). ``v0`` (m/s): the sign's smoothing, the twin's frictionloss law (``V0_M_S``)."""
    from scipy import signal as sps

    sos = sps.butter(4, cutoff_hz / (rate_hz / 2), output="sos")
    v = np.gradient(sps.sosfiltfilt(sos, np.asarray(encoders, float), axis=0), axis=0) * rate_hz
    return -np.tanh(v / v0)


@dataclass(frozen=True)
class DecayFit:
    roots: list[complex]  # the free roots (1/s)
    friction_n: float | None  # the bearings' Coulomb force's size (N; None: not in the model)


def fit_roots(y: np.ndarray, t: np.ndarray, free, held=(), response: np.ndarray | None = None) -> DecayFit | None:
    """Least-squares fit of damped sinusoids with shared roots to ``y`` (n, c) at times ``t`` (s):
    amplitudes and phases linear per channel (variable projection), the ``free`` roots (1/s,
    upper half plane) nonlinear from their given values, the ``held`` roots fixed.

    ``response`` (n, c), scaled as ``y``: the bearings' friction's forced response per newton of
    its size (``friction_response``); its size F (N), one for every channel, is then fitted
    linearly beside the amplitudes, kept at or above zero (a Coulomb force opposes the motion: a
    negative size would feed the decay energy). None if the fit fails."""
    from scipy import optimize

    free, held = [complex(p) for p in free], [complex(p) for p in held]
    k = len(free)

    def solve(x):
        roots = [complex(x[2 * i], x[2 * i + 1]) for i in range(k)] + held
        cols = [np.ones_like(t)]
        for p in roots:
            z = np.exp(p * t)
            cols += [z.real, z.imag]
        Q = np.linalg.qr(np.column_stack(cols))[0]
        free_part = y - Q @ (Q.T @ y)
        if response is None:
            return free_part, None
        r = response - Q @ (Q.T @ response)
        size = max(float(np.sum(r * free_part) / max(np.sum(r * r), 1e-300)), 0.0)
        return free_part - size * r, size

    x0 = np.ravel([[p.real, abs(p.imag)] for p in free])
    # Each free root kept near where it starts (its pre-test or ERA value): its frequency within
    # FREQUENCY_BOUND of it, its damping ratio under ZETA_BOUND. Beyond either it is no longer that
    # root but a term fitting something else (a window root of a per-root friction fit went to 41 %
    # below its frequency; README, The article in air).
    lo = np.ravel([[-ZETA_BOUND * abs(p), (1 - FREQUENCY_BOUND) * abs(p.imag)] for p in free])
    hi = np.ravel([[ZETA_BOUND * abs(p), (1 + FREQUENCY_BOUND) * abs(p.imag)] for p in free])
    try:
        r = optimize.least_squares(lambda x: solve(x)[0].ravel(), np.clip(x0, lo, hi), x_scale="jac", bounds=(lo, hi))
    except (ValueError, np.linalg.LinAlgError):
        return None
    if not r.success or not np.all(np.isfinite(r.x)):
        return None
    return DecayFit([complex(r.x[2 * i], abs(r.x[2 * i + 1])) for i in range(k)], solve(r.x)[1])


def friction_response(encoders: np.ndarray, rate_hz: float, start: int, cutoff_hz: float, excursions) -> np.ndarray:
    """The bearings' friction's forced response (n, c) on the encoders per newton of its size:
    ``excursions`` (the pre-test model's armature excursions, (m, c) m, for stinger forces (m, k)
    N held over each sample from rest: ``burst_level.Predictor.excursions`` on every stinger)
    driven by the sign shapes (``friction_signs``, low-passed at ``cutoff_hz``) of ``encoders``
    (n, c; m) from sample ``start`` on, where it is zero (the state there is the free decay's)."""
    out = np.zeros(np.shape(encoders))
    out[start:] = excursions(friction_signs(encoders, rate_hz, cutoff_hz)[start:])
    return out


def window(signal: np.ndarray, rate_hz: float, a: int, b: int, f_hz: float, scale=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The samples ``a``..``b`` of ``signal`` (n, c), low-passed over the record up to b and then
    cut (a filter run on the window alone distorts its first samples, where a heavily damped
    root has most of its amplitude: README), decimated by q to about 12 samples per period of
    ``f_hz``, each channel scaled to unit RMS (or divided by ``scale`` (c,), another signal's
    RMS; a channel of zero scale dropped). Returns (y (m, c'), t (m,) s from the window's first
    kept sample, the record's sample of each (m,))."""
    from scipy import signal as sps

    q = max(1, int(rate_hz / (12 * max(f_hz, 0.05))))
    b = min(b, len(signal))
    y = np.asarray(signal[:b + 64 * q], dtype=float)
    if q > 1:
        y = sps.decimate(y - y[a:b].mean(axis=0), q, axis=0, ftype="fir", zero_phase=True)
    kept = np.arange(-(-a // q), b // q)
    y = y[kept[0]:kept[-1] + 1] if len(kept) else y[:0]
    if scale is None:
        scale = y.std(axis=0) if len(y) else np.zeros(y.shape[1])
    scale = np.asarray(scale, float)
    y = y[:, scale > 0] / scale[scale > 0] if len(y) else y
    return y, np.arange(len(y)) * q / rate_hz, kept * q


def band_roots(roots, rate_hz: float, q: int, exclude, max_zeta: float) -> list[complex]:
    """Of ``roots`` (1/s), the oscillatory ones in a window's band (below a quarter of its
    decimated rate ``rate_hz`` / ``q``, where the low-pass leaves the record unattenuated), damped
    under ``max_zeta`` (structural, not an aerodynamic lag's), except those in ``exclude``."""
    band = 2 * np.pi * rate_hz / q / 4
    return [complex(p) for p in roots if 0 < p.imag < band and -p.real < max_zeta * abs(p)
            and all(abs(p - e) > 1e-6 * abs(e) for e in exclude)]


def identify_roots(signal: np.ndarray, rate_hz: float, a: int, b: int, f_hz: float, free, held=(), excursions=None,
                   friction_n: float | None = None) -> DecayFit | None:
    """The ``free`` roots (1/s, fitted from their given values) of the decay ``signal[a:b]``
    (n, c: the armatures' encoders, m) beside the ``held`` ones, on ``window``'s decimated
    record. With ``excursions`` (``friction_response``'s model) the bearings' friction is in the
    model, its size fitted (``fit_roots``) or, given ``friction_n`` (N), held. None if the window
    is too short or the fit fails."""
    y, t, _ = window(signal, rate_hz, a, b, f_hz, scale=np.ones(np.shape(signal)[1]))
    scale = y.std(axis=0) if len(y) else np.zeros(y.shape[1])
    y = y[:, scale > 0] / scale[scale > 0]
    if len(y) < 30 or y.shape[1] == 0:
        return None
    if excursions is None:
        return fit_roots(y, t, free, held)
    r = window(friction_response(np.asarray(signal[:b], float), rate_hz, a, 3 * f_hz, excursions), rate_hz, a, b, f_hz, scale)[0]
    if friction_n is None:
        return fit_roots(y, t, free, held, r)
    fit = fit_roots(y - friction_n * r, t, free, held)
    return None if fit is None else DecayFit(fit.roots, float(friction_n))
