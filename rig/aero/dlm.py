"""Doublet-lattice aerodynamic influence coefficients from panelaero (DLR).

panelaero's ``Q_jj`` maps the boxes' normalised downwash (w / U: the local angle of attack,
radians, at the control points) to their pressure coefficients (Delta p / q_inf, lift
positive along the box normal): cp = Q_jj w. Its steady part is the vortex lattice, its
oscillatory increment the doublet lattice with the parabolic kernel approximation (Rodden,
Giesing and Kalman 1971), as in MSC Nastran. panelaero's frequency argument is omega / U (1/m),
the "classical" definition; here frequencies are the reduced k = omega b_ref / U, so it gets
k / b_ref.

Time convention: harmonic motion exp(+i omega t) (the kernel's waves run downstream as
exp(-i omega x / U)).
"""

from __future__ import annotations

import hashlib

import numpy as np

from rig.aero.panels import PanelGrid


def _panelaero():
    # panelaero switches numpy's floating-point warnings off for the whole process when it is
    # imported (its kernels divide by zero on purpose); put the caller's settings back.
    saved = np.geterr()
    from panelaero import DLM

    np.seterr(**saved)
    return DLM


_AIC_CACHE: dict[str, np.ndarray] = {}
_AIC_CACHE_SIZE = 2  # tens of MB each: the article's grid, and one other


def _aic_key(aerogrid: dict, mach: float, k: np.ndarray, b_ref: float) -> str:
    h = hashlib.sha256(repr((float(mach), float(b_ref), k.tolist(), aerogrid["n"])).encode())
    for name in sorted(n for n, v in aerogrid.items() if isinstance(v, np.ndarray)):
        h.update(name.encode() + np.ascontiguousarray(aerogrid[name], dtype=float).tobytes())
    return h.hexdigest()


def aic(grid: PanelGrid, mach: float, reduced_k, b_ref: float) -> np.ndarray:
    """Q_jj at each reduced frequency: complex (len(reduced_k), n, n), cp per unit w / U.

    ``mach`` in [0, 1); ``reduced_k`` >= 0 (omega b_ref / U); ``b_ref`` the reference
    semichord (m). The result is read-only and kept per process for the same grid, Mach,
    frequencies and semichord (a campaign's worker runs one flutter test after another on the
    same grid: the DLM is most of a short test's set-up).
    """
    if not 0.0 <= mach < 1.0:
        raise ValueError(f"Mach {mach!r}: the doublet lattice is subsonic, need 0 <= Mach < 1")
    k = np.atleast_1d(np.asarray(reduced_k, dtype=float))
    if np.any(k < 0) or not np.all(np.isfinite(k)):
        raise ValueError(f"reduced frequencies {k}: need finite values >= 0")
    aerogrid = grid.aerogrid()
    key = _aic_key(aerogrid, mach, k, b_ref)
    if key in _AIC_CACHE:
        return _AIC_CACHE[key]
    DLM = _panelaero()
    with np.errstate(all="ignore"):
        q = DLM.calc_Qjjs(aerogrid, [float(mach)], k / b_ref)[0]
    if not np.all(np.isfinite(q)):
        raise FloatingPointError("panelaero returned non-finite influence coefficients (coincident or degenerate boxes?)")
    q.flags.writeable = False
    if len(_AIC_CACHE) >= _AIC_CACHE_SIZE:
        _AIC_CACHE.pop(next(iter(_AIC_CACHE)))
    _AIC_CACHE[key] = q
    return q
