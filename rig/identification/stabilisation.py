"""Stabilisation diagram across model orders and automatic pick of the physical poles.

A pole of order p is compared with the nearest-frequency pole of the previous order in the
list. Tolerances (module constants, overridable per call):
- frequency: |f_p - f_{p-1}| / f_{p-1} <= TOL_FREQ = 1 %
- damping:   |zeta_p - zeta_{p-1}| / zeta_{p-1} <= TOL_DAMP = 5 %
- shape:     MAC(psi_p, psi_{p-1}) >= TOL_MAC = 0.98, shapes at the outputs from each order's
             rational model (PoleSet.shapes)
Status codes: "o" new/unstable, "f" frequency, "fd" frequency + damping, "fv" frequency +
shape, "s" stable in all three.

Picking: the "s" poles of all orders are sorted by frequency and chained into clusters while
consecutive members lie within TOL_FREQ; a cluster is physical when it holds stable poles from
at least ``min_orders`` distinct orders (default: 3, or 40 % of the orders when more). The
pick's frequency and damping are the medians over the cluster (one pole per order, the one
nearest the cluster median), its shape the member's nearest those medians.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rig.identification.lscf import plscf
from rig.identification.shapes import mac

TOL_FREQ = 0.01
TOL_DAMP = 0.05
TOL_MAC = 0.98
MIN_ORDER_FRACTION = 0.4


class IdentificationError(RuntimeError):
    """The data do not support the requested identification (e.g. too few stable modes)."""


@dataclass(frozen=True)
class Diagram:
    """pole_sets[i] (PoleSet of orders[i]); shapes[i] (m_i, no) complex; status[i] (m_i,) codes;
    band_hz the fit band (Hz); tolerances {"freq", "damp", "mac"}."""

    orders: list
    pole_sets: list
    shapes: list
    status: list
    band_hz: tuple
    tolerances: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Pick:
    """A physical mode: f_hz (Hz), zeta (-), shape (no,) complex at the outputs, pole (rad/s),
    n_orders (orders where it was stable), f_spread_pct / zeta_spread_pct (max-min over the
    cluster, % of the median)."""

    f_hz: float
    zeta: float
    shape: np.ndarray
    pole: complex
    n_orders: int
    f_spread_pct: float
    zeta_spread_pct: float


def stabilisation(f_hz, H, orders, *, band_hz=(2.0, 35.0), n_modes: int = 6, weights=None,
                  tol_freq: float = TOL_FREQ, tol_damp: float = TOL_DAMP, tol_mac: float = TOL_MAC) -> Diagram:
    """Run pLSCF over ``orders`` on H (nf, no, ni) and classify every pole's stability."""
    sets = plscf(f_hz, H, orders, band_hz=band_hz, n_modes=n_modes, weights=weights)
    shapes = [s.shapes for s in sets]
    status = [np.array(["o"] * s.poles.size, dtype=object) for s in sets]
    for i in range(1, len(sets)):
        prev, cur = sets[i - 1], sets[i]
        if prev.poles.size == 0:
            continue
        for k in range(cur.poles.size):
            j = int(np.argmin(np.abs(prev.f_hz - cur.f_hz[k])))
            fs = abs(cur.f_hz[k] - prev.f_hz[j]) <= tol_freq * prev.f_hz[j]
            ds = abs(cur.zeta[k] - prev.zeta[j]) <= tol_damp * prev.zeta[j]
            vs = mac(shapes[i][k], shapes[i - 1][j]) >= tol_mac
            status[i][k] = "s" if fs and ds and vs else "fd" if fs and ds else "fv" if fs and vs else "f" if fs else "o"
    return Diagram(orders=[s.order for s in sets], pole_sets=sets, shapes=shapes, status=status,
                   band_hz=tuple(float(b) for b in band_hz),
                   tolerances={"freq": tol_freq, "damp": tol_damp, "mac": tol_mac})


def _clusters(diagram: Diagram, tol_freq: float):
    pts = [(s.f_hz[k], s.zeta[k], s.poles[k], diagram.shapes[i][k], s.order)
           for i, s in enumerate(diagram.pole_sets) for k in range(s.poles.size) if diagram.status[i][k] == "s"]
    pts.sort(key=lambda t: t[0])
    out, cur = [], []
    for p in pts:
        if cur and p[0] - cur[-1][0] > tol_freq * cur[-1][0]:
            out.append(cur)
            cur = []
        cur.append(p)
    return out + ([cur] if cur else [])


def _pick(cluster) -> Pick:
    fmed = np.median([c[0] for c in cluster])
    by_order = {}
    for c in cluster:  # one pole per order: the nearest the cluster's median frequency
        if c[4] not in by_order or abs(c[0] - fmed) < abs(by_order[c[4]][0] - fmed):
            by_order[c[4]] = c
    mem = list(by_order.values())
    f = np.array([m[0] for m in mem])
    z = np.array([m[1] for m in mem])
    fm, zm = float(np.median(f)), float(np.median(z))
    best = mem[int(np.argmin(np.abs(f / fm - 1) + np.abs(z / zm - 1)))]
    wn = 2 * np.pi * fm
    return Pick(f_hz=fm, zeta=zm, shape=best[3], pole=complex(-zm * wn, wn * np.sqrt(1 - zm ** 2)),
                n_orders=len(mem), f_spread_pct=float(100 * np.ptp(f) / fm),
                zeta_spread_pct=float(100 * np.ptp(z) / zm))


def pick_modes(diagram: Diagram, n_modes: int | None = None, *, min_orders: int | None = None) -> list[Pick]:
    """The physical poles: clusters of stable poles persisting across orders, by frequency.

    With ``n_modes``, the n_modes best-supported clusters (most orders) are returned, and
    IdentificationError is raised when fewer than n_modes clusters qualify.
    """
    n_ord = len(diagram.orders)
    if min_orders is None:
        min_orders = max(3, int(np.ceil(MIN_ORDER_FRACTION * n_ord)))
    picks = [_pick(c) for c in _clusters(diagram, diagram.tolerances.get("freq", TOL_FREQ))]
    picks = [p for p in picks if p.n_orders >= min_orders]
    if n_modes is not None:
        if len(picks) < n_modes:
            found = ", ".join(f"{p.f_hz:.3f} Hz ({p.n_orders} orders)" for p in picks) or "none"
            raise IdentificationError(
                f"only {len(picks)} physical mode(s) stable over >= {min_orders} of {n_ord} model orders "
                f"({diagram.orders[0]}-{diagram.orders[-1]}), {n_modes} requested; found: {found}")
        picks = sorted(picks, key=lambda p: -p.n_orders)[:n_modes]
    return sorted(picks, key=lambda p: p.f_hz)


def plot_stabilisation(path, diagram: Diagram, picks=(), f_hz=None, H=None, names=None,
                       units: str = "(in/s^2)/V") -> None:
    """PNG of the diagram: poles by status (frequency (Hz) vs model order), picks highlighted,
    over the sum of FRF magnitudes (log scale, right axis) when f_hz and H are given."""
    from rig.identification.plots import stabilisation_figure, save_png
    save_png(stabilisation_figure(diagram, picks, f_hz, H, names, units), path)
