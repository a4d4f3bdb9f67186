"""The virtual wind tunnel: the doublet lattice's loads on the article in MuJoCo, in the time domain.

The loads are the same model the flutter analysis solves (``ironbird``: the grid, the modal
basis, the spline), put in the time domain with Roger's approximation, and applied to the
simulated article as distributed forces: one force per box, along its normal at its load point,
on the body the box rides on. Nothing is reduced on the way in except the motion the
aerodynamics sees:

- **Motion in.** The modal coordinates of the retained modes (every mode below ``[aero]
  max_mode_hz``, suspension included) are projected from the simulated state,
  eta = Phi^T M (q - q_eq), eta' = Phi^T M q', eta'' = Phi^T M q'' (Phi mass-normalised, M the
  mass matrix at equilibrium). The boxes' downwash is that of these modes (the p-method's model);
  the higher modes' motion makes no air load.
- **Forces out.** The box forces are fitted as the generalised forces are: per box b and mode j,
  F_bj(k) = A_b (Q_jj(k) w_j(k))_b (N per unit dynamic pressure and modal coordinate), whose
  virtual work through the modes is Q_hh (``gaf``). Roger's fit with the same lags and the same
  held A0 is linear in the table, so Phi^T J^T F_rfa = Q_hh,rfa to rounding: the generalised
  force on the retained modes is the p-method's exactly, and the same forces also load the modes
  above the basis (quasi-statically), as distributed forces on the real article would. The box
  forces go in as generalised forces through each box's load-point Jacobian at equilibrium
  (``BoxMotion.point_jacobian``, the spline's ``mj_jac``; linear theory), summed into one
  (nv, m) matrix per Roger term: ``data.qfrc_applied = q_inf * sum_t G_t z_t``.
- **Lag states.** x_l' = eta' - (U / b) beta_l x_l per lag l and mode. Over each interval of
  length h (one physics step, or one DAQ sample in the per-sample holds) the motion is taken
  linear in time (eta' constant = the interval's mean Delta eta / h), for which the discretisation
  is exact: x(t + h) = e^{-a h} x(t) + (1 - e^{-a h}) / (a h) * Delta eta, a = beta_l U / b.
- **Hold** (``hold``; the default is ``[aero] load_hold`` of the parameter file, where the choice
  and its grounds are recorded). MuJoCo's applied force is constant within ``mj_step``, so any
  load is held over some interval; which one, and at what instant it is evaluated, sets its error:

  - ``"step"``: recomputed before every physics step (length h) from the state at the step's
    start: a mean delay of h / 2, an error of first order, O(h).
  - ``"sample"``: once per DAQ sample (length H = substeps x h) from the state at its start, held
    over it: a mean delay of H / 2, first order, O(H).
  - ``"midpoint"``: once per sample, evaluated at the sample's midpoint t_m = t_k + H / 2 by
    extrapolating the state over H / 2: eta_m = eta + eta' H / 2, eta'_m = eta' + eta'' H / 2,
    eta''_m = eta'' + (H / 2 + h) (eta'' - eta''_prev) / H (``data.qacc`` is the acceleration of
    the step before, t_k - h; eta''_prev the previous sample's, one sample earlier), the lag
    states advanced exactly over H / 2 with eta' constant,
    x_m = e^{-a H/2} x + (1 - e^{-a H/2}) / (a H / 2) * (eta' H / 2); the lag states themselves
    still advance exactly over the whole sample as above.

  **Error of the midpoint hold**, against the interval's time-average of the load
  f(t) = W z(t), z = (eta, eta', eta'', x), along the true motion. About t_m the odd terms cancel:
  mean f = f(t_m) + f''(t_m) H^2 / 24 + O(H^4), so a load linear in time is held exactly. The
  extrapolation errs by eta(t_m) - eta_m = eta'' H^2 / 8 + O(H^3),
  eta'(t_m) - eta'_m = eta''' H^2 / 8 + eta''' h H / 2 + O(H^3) (the acceleration one physics step
  old), eta''(t_m) - eta''_m = eta'''' (H / 2 + h)(3 H / 2 + h) / 2 + O(H^3) (a straight line
  through two points H apart, continued H / 2 + h beyond the last), and the lag states at t_m
  by the response of x' = eta' - a x to eta'(t) - eta'(t_k) = eta'' (t - t_k) over H / 2, at
  most eta'' H^2 / 8 (the lag states at t_k, from the update exact for linear motion over whole
  samples, carry an error of the same order, the chord slope Delta eta / H being
  eta'(t_m) + O(H^2)). So every term of the held load equals the interval's mean to second order,
  O(H^2): for harmonic motion at omega, a relative error of order (omega H)^2 / 8 and no phase
  lag to first order (the start-of-interval holds lag by omega h / 2 or omega H / 2 rad).
  Holding eta'' instead (from t_k - h) would leave the apparent-mass term first order, lagging by
  H / 2 + h: a spurious damping of the air's apparent mass times omega^2 (H / 2 + h), largest on
  the highest retained modes (README, The article in air: measured). The extrapolation's price
  is the explicit apparent-mass loop's margin: for a mode whose apparent mass is r times its
  structural mass, a_k = -r (g a_{k-1} - (g - 1) a_{k-2}), g = 1 + (H / 2 + h) / H, is stable
  (Jury) for r < 1 / (2 g - 1) (``midpoint_mass_bound``), 0.40 at 4 substeps (0.44 at 8), against r < 1
  for the held acceleration; ``apparent_mass_ratio`` gives the model's r (a test holds it below).
  In ``"step"`` mode the acceleration term lags by h, the others by h / 2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rig.aero import gaf as gafs, ironbird, rfa as rfas, spline, structure

HOLDS = ironbird.AERO_CHOICES["load_hold"]  # ("step", "sample", "midpoint")


@dataclass(frozen=True)
class TunnelModel:
    """One configuration's aerodynamics for the time domain.

    ``basis`` (the retained modes), ``projector`` (m, nv) = Phi^T M, ``qpos_eq`` (nv,),
    ``rfa`` (the modal Roger fit the p-method solves), ``box_rfa`` (the box forces' fit, same
    lags; A: (3 + n, n_real, m)), ``G`` (3 + n, nv, m): generalised force of the box forces per
    Roger term, ``segment_bodies`` (names) and ``S`` (3 + n, n_seg, 3, m): the world force on each
    body per Roger term, for recording; ``fit_error`` the modal fit's error (relative, k <= rfa_k_max);
    ``hold``: the load's hold in time (one of ``HOLDS``, ``[aero] load_hold``), the hook's default.
    """

    config: int
    basis: structure.ModalBasis
    projector: np.ndarray
    qpos_eq: np.ndarray
    rfa: rfas.RogerRFA
    box_rfa: rfas.RogerRFA
    G: np.ndarray
    segment_bodies: tuple[str, ...]
    S: np.ndarray
    segment_points: np.ndarray
    fit_error: float
    projection_error: float
    hold: str = "step"

    @property
    def b_ref(self) -> float:
        return self.rfa.b_ref


def build(setup: ironbird.FlutterSetup, config_id: int, article=None) -> TunnelModel:
    """The tunnel's aerodynamics of configuration ``config_id`` on ``setup``'s grid and table
    (``article``: the built article, default built from the setup's files)."""
    import rig

    article = article or rig.build_article(setup.params, setup.configuration(config_id))
    modes = rig.normal_modes(article.model, article.qpos_eq)
    chosen = np.flatnonzero(modes.frequencies_hz < setup.aero["max_mode_hz"])
    basis = structure.project(modes.shapes[:, chosen], modes.M, modes.K, modes.C,
                              ironbird.mode_names(article.model, modes, chosen))
    grid = setup.grid
    motion = spline.box_motion(article.model, article.qpos_eq, grid, basis.shapes)
    table = gafs.generalized_forces(grid, motion, setup.mach, setup.b_ref, setup.reduced_k, setup.qjj)
    real = grid.real
    box_Q = np.stack([grid.area[real, None] * (setup.qjj[i][real] @ motion.downwash(k, setup.b_ref))
                      for i, k in enumerate(setup.reduced_k)])
    n_lags, k_max = int(setup.aero["rfa_lags"]), setup.aero["rfa_k_max"]
    modal = rfas.fit_roger(table, n_lags, k_max=k_max)
    boxes = rfas.fit_roger(gafs.GAFTable(table.reduced_k, box_Q, table.mach, table.b_ref), lags=modal.lags, k_max=k_max)
    # Box force along its normal at its load point -> generalised force: J_b^T n_b.
    normals = grid.normal_world[real]
    JTn = np.einsum("bxv,bx->vb", motion.point_jacobian[real], normals)  # (nv, n_real)
    G = np.einsum("vb,tbm->tvm", JTn, boxes.A)
    projected = np.einsum("vi,tvm->tim", basis.shapes, G)
    projection_error = float(np.max(np.abs(projected - modal.A)) / np.max(np.abs(modal.A)))
    bodies = tuple(dict.fromkeys(grid.body[real]))
    onehot = np.array([[grid.body[b] == name for b in real] for name in bodies], dtype=float)  # (n_seg, n_real)
    S = np.einsum("sb,bx,tbm->tsxm", onehot, normals, boxes.A)
    centre = np.array([grid.world(grid.load[real][onehot[s] > 0]).mean(axis=0) for s in range(len(bodies))])
    return TunnelModel(config_id, basis, basis.shapes.T @ modes.M, np.array(article.qpos_eq, dtype=float), modal, boxes, G,
                       bodies, S, centre, modal.fit_error(table, k_max), projection_error, setup.aero["load_hold"])


def apparent_mass_ratio(tm: TunnelModel, density: float) -> float:
    """r: the air's apparent mass on the retained modes against their (unit, mass-normalised)
    structural mass, the largest |eigenvalue| of -rho b^2 A_2 / 2 (independent of the speed)."""
    return float(np.abs(np.linalg.eigvals(-0.5 * density * tm.b_ref ** 2 * tm.rfa.A[2])).max())


def midpoint_mass_bound(substeps: int) -> float:
    """The largest apparent-mass ratio r for which the midpoint hold's explicit, extrapolated
    apparent-mass term is stable (module docstring): 1 / (2 g - 1), g = 1 + (H / 2 + h) / H."""
    g = 1.0 + (0.5 * substeps + 1.0) / substeps
    return 1.0 / (2.0 * g - 1.0)


class WindTunnel:
    """The physics hook (``rig.experiment.Rig(..., physics_hook=WindTunnel(...))``): the air at
    ``speed`` (m/s) and ``density`` (kg/m^3) on the article, from the RFA's lag states.

    ``hold`` (default ``model.hold``, the parameter file's ``[aero] load_hold``): ``"step"``,
    recompute the load before every physics step; ``"sample"``, once per DAQ sample from the state
    at its start, held over its substeps; ``"midpoint"``, once per sample at the sample's midpoint
    by extrapolation (module docstring: the orders). ``record_segments``: keep each DAQ sample's
    world force on every body carrying boxes (``segment_loads``, N, (samples, n_seg, 3), tare
    included) for the recording.
    """

    def __init__(self, model: TunnelModel, speed: float, density: float, *, hold: str | None = None,
                 record_segments: bool = False):
        for name, v in (("speed", speed), ("density", density)):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise ValueError(f"wind tunnel {name} {v!r}: must be a finite non-negative number")
        hold = model.hold if hold is None else hold
        if hold not in HOLDS:
            raise ValueError(f"wind tunnel load hold {hold!r}: expected one of {', '.join(HOLDS)}")
        self.tm, self.speed, self.density = model, float(speed), float(density)
        self.hold, self.record_segments = hold, bool(record_segments)
        self.every_substep = hold == "step"  # the loop's protocol: False calls apply once per sample
        self.reads_sensors = False  # the state (qpos, qvel, qacc) only: the loop may skip the sensors between samples
        self.name = f"wind tunnel {self.speed:g} m/s, {self.density:g} kg/m^3"
        self.segment_loads: list[np.ndarray] = []

    def reset(self, model, data) -> None:
        tm, U = self.tm, self.speed
        m, n = tm.basis.m, tm.rfa.n_lags
        self.m, self.n = m, n
        from rig.hardware.daq import SAMPLE_RATE_HZ

        self.h = model.opt.timestep
        self.substeps = max(1, int(round(1.0 / (SAMPLE_RATE_HZ * self.h))))
        self.q_inf = 0.5 * self.density * U ** 2
        r = tm.b_ref / U if U > 0 else 0.0
        scale = np.array([1.0, r, r * r] + [1.0] * n)
        # Z (3 + n, m): rows P q, P q', P q'' (absolute), then the lag states; qfrc = W Z - c,
        # c = W_0 P q_eq (the displacement is taken from equilibrium).
        self.W = self.q_inf * np.concatenate([tm.G[t] * scale[t] for t in range(3 + n)], axis=1)  # (nv, (3+n) m)
        self.Sw = self.q_inf * np.concatenate([tm.S[t] * scale[t] for t in range(3 + n)], axis=2)  # (n_seg, 3, (3+n) m)
        self.PT = np.ascontiguousarray(tm.projector.T)
        self.eta_eq = tm.projector @ tm.qpos_eq
        self.c = self.W[:, :m] @ self.eta_eq
        self.Z = np.zeros((3 + n, m))
        self.Zflat = self.Z.reshape(-1)
        self.Z3, self.X = self.Z[:3], self.Z[3:]
        # The midpoint hold's state at t_k + H / 2 (the load's argument; Z keeps t_k's).
        self.Zm = np.zeros_like(self.Z)
        self.half = 0.5 * self.substeps * self.h
        self._eh, self._gh = self._decay(self.half)
        self.Zload = (self.Zm if self.hold == "midpoint" else self.Z).reshape(-1)
        self.Y = np.zeros((3, model.nv))
        self.f = np.zeros(model.nv)
        self.eta_prev = self.eta_eq.copy()  # the article starts at rest at equilibrium
        self.acc_prev = None
        self.acc_gain = (self.half + self.h) / (2 * self.half)  # (H / 2 + h) / H
        self.last_i = None
        self._steps = None
        self.segment_loads = []
        data.qfrc_applied[:] = 0.0

    def _decay(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        # Exact over an interval of constant eta': x+ = e x + g * d_eta.
        U = self.speed
        if U == 0 or dt <= 0:
            return np.ones((self.n, 1)), np.ones((self.n, 1))
        a = self.tm.rfa.lags * U / self.tm.b_ref
        e = np.exp(-a * dt)
        return e[:, None], ((1 - e) / (a * dt))[:, None]

    def apply(self, model, data, i: int) -> None:
        Y, Z = self.Y, self.Z
        Y[0] = data.qpos
        Y[1] = data.qvel
        Y[2] = data.qacc
        np.matmul(Y, self.PT, out=self.Z3)
        if self.last_i is not None:
            steps = i - self.last_i
            if steps != self._steps:
                self._steps = steps
                self._e, self._g = self._decay(steps * self.h)
            X = self.X
            X *= self._e
            X += self._g * (Z[0] - self.eta_prev)
        self.last_i = i
        self.eta_prev[:] = Z[0]
        if self.hold == "midpoint":
            Zm, half = self.Zm, self.half
            np.multiply(Z[1], half, out=Zm[0])
            np.multiply(self._gh, Zm[0], out=Zm[3:])  # the lag states' input over H / 2: eta' H / 2
            Zm[3:] += self._eh * self.X
            Zm[0] += Z[0]
            np.multiply(Z[2], half, out=Zm[1])
            Zm[1] += Z[1]
            Zm[2] = Z[2]
            if self.acc_prev is not None:  # the first sample starts at rest: nothing to extrapolate from
                Zm[2] += self.acc_gain * (Z[2] - self.acc_prev)
                self.acc_prev[:] = Z[2]
            else:
                self.acc_prev = Z[2].copy()
        f = self.f
        np.matmul(self.W, self.Zload, out=f)
        f -= self.c
        data.qfrc_applied[:] = f
        if self.record_segments and i % self.substeps == 0:
            self.segment_loads.append(self.Sw @ self.Zload - self.Sw[:, :, :self.m] @ self.eta_eq)

    def segment_array(self) -> np.ndarray:
        return np.array(self.segment_loads) if self.segment_loads else np.zeros((0, len(self.tm.segment_bodies), 3))
