"""The robust flutter margin: the worst-case flutter speed over the modal-delta uncertainty.

Lind and Brenner (1997) treat the airspeed as a parameter and ask, at each speed, how large a
structured perturbation must be to put a pole of the aeroelastic system on the imaginary axis
(the structured singular value mu); the robust flutter speed is the lowest speed at which an
admissible perturbation does. Here the perturbation is the thesis's (``rig.analysis.lft``): each
table mode's frequency w_k becomes w_k (1 + U_k delta_k), and the system is the p-method's (Roger's
RFA state space, ``RogerRFA.state_matrix``), so at speed V and perturbation delta

    K -> S K S,   C -> S^1/2 C S^1/2,   S = diag(1 + U_k delta_k)  (1 on modes without a U)

which puts the frequency at exactly w_k (1 + U_k delta_k) (the modal K is diagonal) and keeps each
mode's damping ratio, as the LFT does (its damping channel scales 2 z_k w_k by 1 + U_k delta). The
LFT linearises (1 + U delta)^2 to 1 + 2 U delta; this module does not (no LFT is formed: the
family is evaluated directly, so the linearisation buys nothing).

Which modes carry a U: the modes named in ``U`` (the rest stay nominal); ``U`` may instead be a
family object (``member(delta)`` -> ``ModalBasis``, ``feasible(delta)``, ``bounds``, ``modes``,
``coefficients``), such as ``rig.aero.bag_flutter.MatrixFamily`` (the bags' mass, damping and
stiffness on the nominal modes), searched the same way over ``bounds`` (per delta). The caller chooses
(``rig.campaign.flutter_margin``, ``[uncertainty] flutter_margin_U``): the thesis measured U on
the six table modes only; the twin's rule adds the same definition fitted on its survey to the
six suspension modes (``rig.analysis.mode_uncertainty.flutter_table``). A frequency-only delta is
a partial description of what a sandbag does to the suspended article's pendulum modes: the bags
also add mass and inertia under the same aerodynamic forces, which K -> S K S (M kept) does not
represent; ``rig.aero.bag_flutter``'s family does (the README's aero section compares them).

Structures:

- ``"repeated"``: one real scalar, delta_k = delta for every uncertain mode, |delta| <= 1 (the
  thesis's; a family object's deltas range over its ``bounds`` here and below). The margin is exact up to the grids': the flutter speed V_f(delta) (first speed with
  a counted pole in the closed right half-plane, the speed grid then bisection) is minimised over
  delta on a grid of [-1, 1] and refined by a bounded scalar search around the grid's best.
  ``delta_margin(V)`` is the 1-D mu at one speed: the smallest |delta| destabilising the system
  (1 / mu), swept outward from 0 and bisected.
- ``"independent"``: one real delta per mode, |delta_k| <= 1. The worst case is searched over the
  box's vertices and refined by projected coordinate steps from the best vertex and from the
  repeated structure's worst case. A found destabilising perturbation is a lower bound on mu, so
  its speed is an **upper bound on the true worst-case speed** (the true one may lie lower).

Closed loop: ``controller`` (python-control ``StateSpace``, 4 inputs: the accelerometers in
in/s^2, in the order of ``rig.analysis.modal_model.output_matrix``; 2 outputs: the aileron stingers'
forces in N, left then right), continuous (dt = 0) or discrete (dt > 0, e.g. 1/500 s). The plant's
input matrix is the stingers' modal participation Phi^T J_att^T z (``rig.aero.emulation``'s Bh,
columns ``aileron_left``, ``aileron_right``), its output the accelerometers' wing-normal
acceleration Jy Phi eta'' (feedthrough included, as the emulation's ``Observer`` builds it). A
discrete controller sees the plant through a zero-order hold at its dt; at sample k the
accelerometers read the acceleration under the input held since the last sample (u_{k-1}), the
new command u_k acts at once (no computational delay). Discrete poles z count as s = ln(z) / dt.

``band_hz`` restricts which poles count: None (every pole, the full model's first instability,
the suspended article's pendulum here) or (lo, hi) in Hz on |Im s| / 2 pi (real poles, static
divergence, then never count): ``WING_BAND_HZ`` is the wings' flutter.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np
import scipy.linalg as sla
from scipy.optimize import minimize_scalar

from rig.aero.rfa import RogerRFA
from rig.aero.structure import ModalBasis

WING_BAND_HZ = (2.0, np.inf)  # between the suspension's pendulum modes and the first elastic mode, as ironbird.mode_names
STRUCTURES = ("repeated", "independent")
AILERONS = ("aileron_left", "aileron_right")


class RobustFlutterError(ValueError):
    """A bad input to the robust flutter analysis, named before any work."""


@dataclass(frozen=True)
class Channels:
    """The control channels on the retained modes: ``Bu`` (m, 2) modal force per newton at the
    aileron stingers (left, right); ``Cy`` (4, m) accelerometer reading (in/s^2) per unit eta''."""

    Bu: np.ndarray
    Cy: np.ndarray


def channels(article, basis: ModalBasis) -> Channels:
    """The aileron stingers' inputs and the accelerometers' outputs of ``article`` on ``basis``."""
    from rig.aero.emulation import stinger_jacobian
    from rig.analysis.modal_model import output_matrix
    from rig.model.article import STINGERS

    Batt = stinger_jacobian(article.model, article.qpos_eq)
    cols = [STINGERS.index(a) for a in AILERONS]
    return Channels(basis.shapes.T @ Batt[:, cols], output_matrix(article.model, article.qpos_eq) @ basis.shapes)


def uncertain_modes(basis: ModalBasis, U: Mapping[str, float]) -> list[int]:
    """Indices into ``basis`` of the modes named in ``U``, in ``U``'s order (refused if none is there)."""
    idx = [basis.names.index(n) for n in U if n in basis.names]
    if not idx:
        raise RobustFlutterError(f"none of the uncertain modes {sorted(U)} is in the basis {basis.names}")
    return idx


def scale_factors(basis: ModalBasis, U: Mapping[str, float], delta) -> np.ndarray:
    """(m,) 1 + U_k delta_k on the uncertain modes, 1 elsewhere; ``delta`` a scalar (repeated) or
    one value per uncertain mode (``uncertain_modes`` order)."""
    idx = uncertain_modes(basis, U)
    u = np.array([U[basis.names[i]] for i in idx])
    d = np.broadcast_to(np.asarray(delta, dtype=float), u.shape)
    s = np.ones(basis.m)
    s[idx] = 1 + u * d
    if np.any(s <= 0):
        k = idx[int(np.argmin(s[idx]))]
        raise RobustFlutterError(f"delta {np.asarray(delta).tolist()}: mode {basis.names[k]}'s frequency factor "
                                 f"1 + U delta = {s[k]:.3g} is not positive")
    return s


def perturbed(basis: ModalBasis, U: Mapping[str, float], delta) -> ModalBasis:
    """The family member at ``delta``: K -> S K S, C -> S^1/2 C S^1/2 (see the module text)."""
    s = scale_factors(basis, U, delta)
    r = np.sqrt(s)
    return ModalBasis(basis.shapes, basis.frequencies_hz * s, basis.names, basis.M, basis.C * np.outer(r, r),
                      basis.K * np.outer(s, s))


@dataclass(frozen=True)
class FrequencyFamily:
    """The frequency-only family of the module text: w_k (1 + U_k delta_k), delta in [-1, 1] per mode."""

    basis: ModalBasis
    U: Mapping[str, float]
    bounds: tuple[float, float] = (-1.0, 1.0)

    @property
    def modes(self) -> tuple[str, ...]:
        return tuple(self.basis.names[i] for i in uncertain_modes(self.basis, self.U))

    @property
    def coefficients(self) -> tuple[float, ...]:
        return tuple(float(self.U[n]) for n in self.modes)

    def member(self, delta) -> ModalBasis:
        return perturbed(self.basis, self.U, delta)

    def feasible(self, delta) -> bool:
        try:
            scale_factors(self.basis, self.U, delta)
            return True
        except RobustFlutterError:
            return False

    def cap(self, cap: float) -> float:
        """The largest |delta| (repeated) below ``cap`` with every frequency factor positive."""
        u = np.abs(self.coefficients)
        return min(cap, 0.999 / u.max()) if u.max() > 0 else cap


def family_of(basis: ModalBasis, U):
    """``U`` itself when it is a family (has ``member``), else the frequency-only family of ``U`` on ``basis``."""
    return U if hasattr(U, "member") else FrequencyFamily(basis, dict(U))


def plant(basis: ModalBasis, rfa: RogerRFA, rho: float, speed: float, ch: Channels):
    """(A, B, C, D) at ``speed`` (m/s): states [eta, eta', lags], inputs the aileron forces (N),
    outputs the accelerometers (in/s^2)."""
    A = rfa.state_matrix(basis, rho, speed)
    m = basis.m
    q, r = 0.5 * rho * speed ** 2, rfa.b_ref / speed
    MinvB = np.linalg.solve(basis.M - q * r ** 2 * rfa.A[2], ch.Bu)
    B = np.zeros((A.shape[0], ch.Bu.shape[1]))
    B[m:2 * m] = MinvB
    return A, B, ch.Cy @ A[m:2 * m], ch.Cy @ MinvB


def _check_controller(controller, ch: Channels | None):
    if controller is None:
        return None
    if ch is None:
        raise RobustFlutterError("a controller needs the control channels (channels=rig.aero.robust_flutter.channels(article, basis))")
    Ak, Bk, Ck, Dk = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (controller.A, controller.B, controller.C, controller.D))
    if Dk.shape != (ch.Bu.shape[1], ch.Cy.shape[0]):
        raise RobustFlutterError(f"controller: {Dk.shape[1]} inputs and {Dk.shape[0]} outputs; expected "
                                 f"{ch.Cy.shape[0]} accelerometers (in/s^2) in and {ch.Bu.shape[1]} aileron forces (N) out")
    dt = controller.dt
    if dt is None and Ak.size == 0:
        dt = 0.0  # python-control's static gain: no timebase, the same in either
    if dt is True or dt is None or not np.isfinite(float(dt)) or float(dt) < 0:
        raise RobustFlutterError(f"controller dt {dt!r}: need 0 (continuous) or a sample time in s")
    if Ak.size == 0:
        Ak, Bk, Ck = np.zeros((0, 0)), np.zeros((0, Dk.shape[1])), np.zeros((Dk.shape[0], 0))
    return Ak, Bk, Ck, Dk, float(dt)


def closed_loop_poles(basis: ModalBasis, rfa: RogerRFA, rho: float, speed: float, ch: Channels | None = None,
                      controller=None) -> np.ndarray:
    """The aeroelastic system's poles (1/s, continuous-equivalent) at ``speed``, open loop or
    closed through ``controller`` (see the module text)."""
    K = _check_controller(controller, ch)
    if K is None:
        return np.linalg.eigvals(rfa.state_matrix(basis, rho, speed))
    A, B, C, D = plant(basis, rfa, rho, speed, ch)
    Ak, Bk, Ck, Dk, dt = K
    n, nk, nu = A.shape[0], Ak.shape[0], B.shape[1]
    if dt == 0:
        E = np.linalg.inv(np.eye(nu) - Dk @ D)
        Acl = np.block([[A + B @ E @ Dk @ C, B @ E @ Ck],
                        [Bk @ (C + D @ E @ Dk @ C), Ak + Bk @ D @ E @ Ck]])
        return np.linalg.eigvals(Acl)
    big = sla.expm(np.block([[A, B], [np.zeros((nu, n + nu))]]) * dt)
    Ad, Bd = big[:n, :n], big[:n, n:]
    # states [x, u_{k-1}, x_K]; y_k = C x_k + D u_{k-1}; u_k = Ck x_K + Dk y_k
    Cyz = np.hstack([C, D])
    Acl = np.zeros((n + nu + nk, n + nu + nk))
    Ucl = np.hstack([Dk @ Cyz, Ck])  # u_k in the closed-loop state
    Acl[:n, :n] = Ad
    Acl[:n] += Bd @ Ucl
    Acl[n:n + nu] = Ucl
    Acl[n + nu:, :n + nu] = Bk @ Cyz
    Acl[n + nu:, n + nu:] = Ak
    z = np.linalg.eigvals(Acl).astype(complex)
    return np.log(np.where(np.abs(z) > 1e-300, z, 1e-300)) / dt


def abscissa(poles: np.ndarray, band_hz=None) -> tuple[float, complex]:
    """The largest real part (1/s) among the counted poles, and that pole (nan, nan if none counts)."""
    if band_hz is not None:
        f = np.abs(poles.imag) / (2 * np.pi)
        poles = poles[(f >= band_hz[0]) & (f <= band_hz[1])]
    if poles.size == 0:
        return -np.inf, complex("nan")
    i = int(np.argmax(poles.real))
    return float(poles[i].real), complex(poles[i])


@dataclass
class Problem:
    """One aeroelastic family: ``basis`` (nominal), ``rfa``, ``rho`` (kg/m^3), ``speeds`` (m/s,
    increasing: the scan grid), ``U`` {mode name: U} or a family (``family_of``), optional ``controller`` and ``ch``,
    ``band_hz``, bisection tolerance ``tol`` (m/s)."""

    basis: ModalBasis
    rfa: RogerRFA
    rho: float
    speeds: np.ndarray
    U: Mapping[str, float]
    controller: object = None
    ch: Channels | None = None
    band_hz: tuple[float, float] | None = None
    tol: float = 1e-3
    evaluations: int = field(default=0, init=False)

    def __post_init__(self):
        self.family = family_of(self.basis, self.U)

    def growth(self, speed: float, delta) -> tuple[float, complex]:
        """(abscissa 1/s, pole) of the counted poles at ``speed`` and ``delta``."""
        self.evaluations += 1
        b = self.family.member(delta)
        return abscissa(closed_loop_poles(b, self.rfa, self.rho, speed, self.ch, self.controller), self.band_hz)

    def flutter_speed(self, delta) -> tuple[float, float]:
        """(speed m/s, frequency Hz) of the first instability at ``delta``: the first grid speed
        with a counted pole at Re >= 0, bisected; (nan, nan) if none in the grid. Refused when
        already unstable at the grid's lowest speed."""
        prev = None
        for V in self.speeds:
            g, p = self.growth(V, delta)
            if g >= 0:
                if prev is None:
                    raise RobustFlutterError(f"delta {np.asarray(delta).tolist()}: unstable already at the lowest speed "
                                             f"{V:g} m/s (pole {p:.4g} 1/s); start the speed grid lower")
                lo, hi, ph = prev, V, p
                while hi - lo > self.tol:
                    mid = 0.5 * (lo + hi)
                    g, p = self.growth(mid, delta)
                    lo, hi, ph = (lo, mid, p) if g >= 0 else (mid, hi, ph)
                return hi, abs(ph.imag) / (2 * np.pi)
            prev = V
        return float("nan"), float("nan")

    def delta_margin(self, speed: float, cap: float = 1.5, n: int = 31) -> float:
        """The smallest |delta| (repeated scalar, signed: which side) that makes the family unstable
        at ``speed`` (1 / mu); inf if none up to ``cap`` on either side (capped where a mode's
        frequency factor would reach zero, and on a side the family's ``bounds`` exclude). Raises if the
        nominal is unstable there (mu undefined)."""
        if self.growth(speed, 0.0)[0] >= 0:
            raise RobustFlutterError(f"speed {speed:g} m/s: the nominal system is already unstable")
        cap = self.family.cap(cap)
        lo_b, hi_b = self.family.bounds
        best = np.inf
        for sign in [x for x, edge in ((1.0, hi_b), (-1.0, lo_b)) if sign_admits(x, edge)]:
            lo = 0.0
            for d in np.linspace(0, cap, n)[1:]:
                if d >= abs(best):
                    break
                if self.growth(speed, sign * d)[0] >= 0:
                    hi = d
                    while hi - lo > 1e-4:
                        mid = 0.5 * (lo + hi)
                        lo, hi = (lo, mid) if self.growth(speed, sign * mid)[0] >= 0 else (mid, hi)
                    best = sign * hi if hi < abs(best) else best
                    break
                lo = d
        return best


def sign_admits(sign: float, edge: float) -> bool:
    """Whether the family's bound ``edge`` on the ``sign`` side lies away from 0 (that side has members)."""
    return sign * edge > 0


@dataclass(frozen=True)
class RobustFlutter:
    """The answer. ``nominal_speed`` (m/s) and ``nominal_frequency_hz`` at delta = 0;
    ``robust_speed`` (m/s), ``robust_frequency_hz`` and ``delta`` (scalar for "repeated", one per
    uncertain mode for "independent", ``modes`` order) of the worst case found; ``bound``: "exact"
    (repeated, to the grids) or "upper" (independent: the true worst-case speed is at or below);
    ``samples``: the (delta, speed) pairs evaluated; ``band_hz``; ``closed_loop``; ``member``: the
    worst case's ``Configuration`` where the uncertainty is a set of loadings (``rig.aero.bag_set``)."""

    structure: str
    nominal_speed: float
    nominal_frequency_hz: float
    robust_speed: float
    robust_frequency_hz: float
    delta: float | tuple[float, ...]
    modes: tuple[str, ...]
    U: tuple[float, ...]
    bound: str
    band_hz: tuple[float, float] | None
    closed_loop: bool
    samples: tuple[tuple, ...]
    evaluations: int
    member: object = None

    @property
    def margin(self) -> float:
        """robust / nominal speed (1)."""
        return self.robust_speed / self.nominal_speed


def _check(density, speeds, U, structure, band_hz):
    if not np.isfinite(density) or density <= 0:
        raise RobustFlutterError(f"density {density!r}: need a finite positive air density (kg/m^3)")
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or len(speeds) < 2 or np.any(~np.isfinite(speeds)) or np.any(speeds <= 0) or np.any(np.diff(speeds) <= 0):
        raise RobustFlutterError(f"speeds {speeds.tolist()}: need at least two finite, positive, increasing speeds (m/s)")
    if not hasattr(U, "member"):
        bad = {k: v for k, v in U.items() if not np.isfinite(v)}
        if bad or not U:
            raise RobustFlutterError(f"U {dict(U)!r}: need finite coefficients for at least one mode")
    if structure not in STRUCTURES:
        raise RobustFlutterError(f"structure {structure!r}: expected one of {STRUCTURES}")
    if band_hz is not None and not (len(band_hz) == 2 and 0 <= band_hz[0] < band_hz[1]):
        raise RobustFlutterError(f"band_hz {band_hz!r}: need (lo, hi) with 0 <= lo < hi (Hz)")
    return speeds


def _speed_or_inf(pb: Problem, delta) -> float:
    v = pb.flutter_speed(delta)[0]
    return np.inf if np.isnan(v) else v


def robust_flutter_speed(basis: ModalBasis, rfa: RogerRFA, density: float, speeds, U: Mapping[str, float],
                         controller=None, *, channels: Channels | None = None, structure: str = "repeated",
                         band_hz=None, n_delta: int = 21, tol: float = 1e-3, sweeps: int = 3) -> RobustFlutter:
    """The worst-case flutter speed over |delta| <= 1 (see the module text).

    ``basis``/``rfa``: the nominal configuration's modes and Roger fit; ``density`` kg/m^3;
    ``speeds`` (m/s) the scan grid (the first instability is looked for from its lowest speed up);
    ``U`` {mode name: U} (``rig.analysis.lft.measured_U()`` for the thesis's) or a family (``family_of``:
    its deltas range over its ``bounds`` in place of [-1, 1]); ``controller`` and
    ``channels`` for the closed loop; ``structure`` "repeated" or "independent"; ``band_hz`` which
    poles count; ``n_delta`` grid points on [-1, 1] (repeated); ``tol`` m/s; ``sweeps`` coordinate
    passes (independent). The speed is nan where nothing goes unstable in the grid.

    For an article: ``basis, _, rfa = FlutterSetup.aeroelastic(article)`` (``rig.aero.ironbird``)
    and ``channels = channels(article, basis)``."""
    speeds = _check(float(density), speeds, U, structure, band_hz)
    if int(n_delta) != n_delta or n_delta < 3 or not tol > 0:
        raise RobustFlutterError(f"n_delta {n_delta!r} / tol {tol!r}: need a whole n_delta >= 3 and tol > 0 (m/s)")
    pb = Problem(basis, rfa, float(density), speeds, U if hasattr(U, "member") else dict(U), controller, channels, band_hz, tol)
    _check_controller(controller, channels)
    fam = pb.family
    modes, u = fam.modes, fam.coefficients
    lo_b, hi_b = fam.bounds
    V0, f0 = pb.flutter_speed(0.0)
    samples = [(0.0, V0)]
    if structure == "repeated":
        grid = [d for d in np.linspace(lo_b, hi_b, n_delta) if fam.feasible(d)]
        vals = [_speed_or_inf(pb, d) for d in grid]
        samples += list(zip(grid, vals))
        i = int(np.argmin(vals))
        best_d, best_v = grid[i], vals[i]
        if np.isfinite(best_v):
            lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
            if hi > lo:
                res = minimize_scalar(lambda d: _speed_or_inf(pb, d), bounds=(lo, hi), method="bounded",
                                      options={"xatol": 1e-4})
                if res.fun < best_v:
                    best_d, best_v = float(res.x), float(res.fun)
        delta_out, bound = float(best_d), "exact"
    else:
        p = len(modes)
        cands = [np.array(v, dtype=float) for v in np.array(np.meshgrid(*[[lo_b, hi_b]] * p)).T.reshape(-1, p)]
        starts = cands + [np.full(p, d) for d in (lo_b, hi_b)]
        vals = [_speed_or_inf(pb, d) for d in starts]
        samples += [(tuple(d), v) for d, v in zip(starts, vals)]
        i = int(np.argmin(vals))
        best_d, best_v = starts[i].copy(), vals[i]
        step = 0.25 * (hi_b - lo_b)
        for _ in range(sweeps):  # projected coordinate search: the worst case need not be a vertex
            moved = False
            for k in range(p):
                for trial in (best_d[k] - step, best_d[k] + step):
                    d = best_d.copy()
                    d[k] = np.clip(trial, lo_b, hi_b)
                    if d[k] == best_d[k] or not fam.feasible(d):
                        continue
                    v = _speed_or_inf(pb, d)
                    samples.append((tuple(d), v))
                    if v < best_v - tol:
                        best_d, best_v, moved = d, v, True
            step = step if moved else step / 2
        delta_out, bound = tuple(float(x) for x in best_d), "upper"
    Vr, fr = pb.flutter_speed(delta_out) if np.isfinite(best_v) else (float("nan"), float("nan"))
    return RobustFlutter(structure, V0, f0, Vr, fr, delta_out, modes, u, bound, band_hz, controller is not None,
                         tuple(samples), pb.evaluations)


def mu_curve(basis: ModalBasis, rfa: RogerRFA, density: float, speeds, U: Mapping[str, float], at, controller=None, *,
             channels: Channels | None = None, band_hz=None, cap: float = 1.5) -> list[tuple[float, float, float]]:
    """Lind and Brenner's mu against airspeed for the repeated real scalar: [(speed m/s, mu (1),
    destabilising delta)] at each speed in ``at`` (below the nominal flutter speed). mu = 1 / the
    smallest |delta| that puts a counted pole on the imaginary axis (0 where none does up to ``cap``);
    the robust flutter speed is where mu reaches 1."""
    speeds = _check(float(density), speeds, U, "repeated", band_hz)
    _check_controller(controller, channels)
    pb = Problem(basis, rfa, float(density), speeds, U if hasattr(U, "member") else dict(U), controller, channels, band_hz)
    out = []
    for V in at:
        d = pb.delta_margin(float(V), cap)
        out.append((float(V), 0.0 if np.isinf(d) else 1 / abs(d), float(d)))
    return out
