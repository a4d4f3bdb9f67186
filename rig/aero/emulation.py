"""The dry wind tunnel: the air's loads emulated through the four stingers, inside the DAQ loop.

A real dry wind tunnel cannot load every panel: it measures the article with a few sensors,
computes the aerodynamic forces in real time and applies them with a few shakers. ``Emulator``
does that on the rig, as one controller of the 500 Hz loop (``outputs = "all"``: four force
commands, one per stinger, through the actuator calibration's inverse lookup, the loop's
0.25 ms computational delay, the DAQ's zero-order hold, the amplifiers' deadzone and current
loop, the armatures' stiction and stroke as they are). Per sample k, from the four tared
accelerometers y_k (in/s^2) only:

1. **State estimate** (``Observer``): a steady-state Kalman filter on the model's retained modes
   (the same basis the aerodynamics sees, every mode below ``[aero] max_mode_hz``: the six
   suspension modes, the six table modes, four more; 32 states eta, eta' about equilibrium),
   discretised with a zero-order hold at 500 Hz, driven by the modal forces the emulator itself
   commands (and, if given, the known excitation), measuring the accelerometers' wing-normal
   acceleration, y = J Phi eta'' (feedthrough included). Filter form (the estimate at k uses
   y_k). Process noise: the force error the drive makes, the deadzone's force (gain x deadzone,
   0.25 N) per stinger projected on the modes, plus 1e-3 of it on every mode; measurement noise:
   the thesis's accelerometer noise covariance in (in/s^2)^2. With the model exact and the inputs
   known the estimate follows the motion without lag; its error decays with the filter's error
   dynamics (``Observer.error_time_constants``), which is the lag that matters: unobservable or
   weakly observable modes (the suspension's fore-aft and yaw, nearly invisible to wing-normal
   accelerometers) are carried by the model at their open-loop damping.
2. **Aerodynamics**: Roger's approximation at the set airspeed on the estimated modal state,
   the lag states advanced per sample exactly for motion linear over the 2 ms (as the tunnel
   does per physics step), the apparent-mass term on the estimated acceleration.
3. **Force reduction**: the four stinger forces f minimising || E (B_h f - Q) || (least squares),
   Q (m,) the generalised aerodynamic force, B_h = Phi^T J_att^T z (m, 4) the stingers' modal
   participation, J_att the translational Jacobians (``mj_jac``) at the stinger attachment sites,
   z the stingers' axis (vertical). ``match`` chooses E: ``"all"`` (every retained mode, the plain
   least squares) or ``"suspension"`` (the six suspension modes) or ``"elastic"``; four forces
   cannot match sixteen modal forces, see the README's aero section for what each gives.

Every stage is linear in the readings and the known excitation, so the hardware path runs as one
precomputed state-space update (``linear_update``: the same commands to rounding).

The error-source switches (``state``, ``apply``) exist for the error breakdown: ``state="true"``
reads the simulated state at the sample (the projector Phi^T M on qpos, qvel, qacc) instead of
the estimate; ``apply="ideal"`` puts the four forces at the attachment sites as ``qfrc_applied``
(no drive chain, no deadzone, exact newtons), ``apply="distributed"`` puts the whole distributed
load (the tunnel's box forces on every dof) there instead of the four forces: both keep the
sample's timing (computed at t_k, applied from t_k + delay, held over the sample). For these the
emulator is also the run's physics hook (``Rig(article, physics_hook=emulator)``), which gives it
the simulation data; for ``state="estimate", apply="stingers"`` (the rig as the hardware runs it)
it needs no hook. ``reduced_tunnel_model`` gives the reduction alone at the physics step (the
tunnel's hook with the four forces in place of the box forces), for the breakdown's other rows.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import mujoco
import numpy as np
import scipy.linalg as sla

from rig.aero import tunnel
from rig.hardware import accelerometers, actuators
from rig.model.article import STINGERS

MATCH = ("all", "suspension", "elastic")
STATES = ("estimate", "true")
APPLY = ("stingers", "ideal", "distributed")
FORCE_ERROR_N = 0.25  # the process noise: one deadzone's force (1 N/V x 0.25 V) per stinger


def stinger_jacobian(model: mujoco.MjModel, qpos: np.ndarray, extra_sites=()) -> np.ndarray:
    """(nv, 4 + len(extra_sites)): the generalised force per newton pushed up (world z, the
    stingers' axis) at each stinger's attachment site, J_att^T z, from ``mj_jac`` at ``qpos``;
    then at each of ``extra_sites`` (site names: the force points of a rig with more stingers)."""
    sites = [f"{name}_attach" for name in STINGERS] + list(extra_sites)
    for name in extra_sites:
        if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name) < 0:
            raise ValueError(f"extra force point {name!r}: no such site in the model")
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    jp, jr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    out = np.zeros((model.nv, len(sites)))
    for j, name in enumerate(sites):
        site = model.site(name)
        mujoco.mj_jac(model, data, jp, jr, data.site_xpos[site.id], site.bodyid[0])
        out[:, j] = jp[2]
    return out


def match_rows(names, match: str) -> np.ndarray:
    """Indices of the modes whose generalised forces the reduction matches."""
    if match not in MATCH:
        raise ValueError(f"reduction match {match!r}: expected one of {', '.join(MATCH)}")
    susp = np.array([n.startswith("suspension") for n in names])
    return np.flatnonzero({"all": np.ones_like(susp), "suspension": susp, "elastic": ~susp}[match])


def reduction_matrix(Bh: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """(4, m) R: f = R Q, the least-squares stinger forces matching Q on ``rows``."""
    E = np.zeros((len(rows), Bh.shape[0]))
    E[np.arange(len(rows)), rows] = 1.0
    return np.linalg.pinv(E @ Bh) @ E


def reduced_tunnel_model(tm: tunnel.TunnelModel, Batt: np.ndarray, R: np.ndarray) -> tunnel.TunnelModel:
    """The tunnel model whose load is the four stinger forces R Q at the attachment sites instead
    of the box forces (the reduction alone, on the true state, at the physics step)."""
    P = Batt @ R @ tm.basis.shapes.T  # (nv, nv): generalised force -> four forces -> generalised force
    return replace(tm, G=np.einsum("uv,tvm->tum", P, tm.G))


class Observer:
    """Steady-state Kalman filter (filter form) on the retained modes, states [eta - eta_eq, eta'].

    ``update(y, F)``: y (4,) in/s^2 at this sample, F (m,) the modal force applied over the
    sample before (N-normalised as the modes); returns (eta - eta_eq, eta', eta'') estimates."""

    def __init__(self, basis, Jy: np.ndarray, Bh: np.ndarray, noise_in_s2: np.ndarray, dt: float,
                 force_error_n: float = FORCE_ERROR_N):
        m = basis.m
        Minv = np.linalg.inv(basis.M)
        Ac = np.block([[np.zeros((m, m)), np.eye(m)], [-Minv @ basis.K, -Minv @ basis.C]])
        Bc = np.vstack([np.zeros((m, m)), Minv])
        n = 2 * m
        big = sla.expm(np.block([[Ac, Bc], [np.zeros((m, n + m))]]) * dt)
        self.Ad, self.Bd = big[:n, :n], big[:n, n:]
        JP = Jy @ basis.shapes  # (4, m) in/s^2 per unit eta''
        self.Cy, self.Dy = JP @ Ac[m:], JP @ Minv
        self.acc_x, self.acc_F = Ac[m:], Minv
        Qf = force_error_n ** 2 * Bh @ Bh.T
        Qf = Qf + 1e-3 * np.trace(Qf) / m * np.eye(m)
        Qx = self.Bd @ Qf @ self.Bd.T
        P = sla.solve_discrete_are(self.Ad.T, self.Cy.T, Qx, noise_in_s2)
        S = self.Cy @ P @ self.Cy.T + noise_in_s2
        self.L = P @ self.Cy.T @ np.linalg.inv(S)  # x_k|k = x_k|k-1 + L (y - C x_k|k-1 - D F_k)
        self.m, self.dt = m, dt
        self.reset()

    def reset(self) -> None:
        self.x_pred = np.zeros(2 * self.m)

    def update(self, y: np.ndarray, F_prev: np.ndarray, F_now: np.ndarray):
        x = self.x_pred + self.L @ (y - self.Cy @ self.x_pred - self.Dy @ F_now)
        self.x_pred = self.Ad @ x + self.Bd @ F_now
        m = self.m
        return x[:m], x[m:], self.acc_x @ x + self.acc_F @ F_now

    def error_poles(self) -> np.ndarray:
        """Continuous-time poles (1/s) of the estimate's error, (I - L C) A."""
        z = np.linalg.eigvals((np.eye(2 * self.m) - self.L @ self.Cy) @ self.Ad)
        return np.log(z.astype(complex)) / self.dt

    def error_time_constants(self) -> np.ndarray:
        """Per retained mode's estimator pole pair, 1 / |Re p| (s), slowest first."""
        p = self.error_poles()
        return np.sort(1 / np.abs(p[p.imag >= 0].real))[::-1]


def accelerometer_noise_in_s2() -> np.ndarray:
    """The thesis's accelerometer noise covariance (V^2) in (in/s^2)^2 through the nominal sensitivity."""
    bank = accelerometers.ADXL203Bank(0)
    s = np.asarray(bank.sensitivity_v_per_g, dtype=float) * np.ones(4)
    scale = accelerometers.G * accelerometers.IN_PER_M / s
    return bank.noise_cov_v2 * np.outer(scale, scale)


@dataclass(frozen=True)
class EmulationModel:
    """One configuration's emulator data: the tunnel model ``tm`` (basis, RFAs, box forces),
    ``Batt`` (nv, p) the force points' J^T z (the four stingers' attachment sites in AO order,
    then any extra force points), ``Bh`` (m, p) = Phi^T Batt, ``Jy`` (4, nv) the
    accelerometers' output matrix (in/s^2 per qacc), ``noise`` (4, 4) (in/s^2)^2."""

    tm: tunnel.TunnelModel
    Batt: np.ndarray
    Bh: np.ndarray
    Jy: np.ndarray
    noise: np.ndarray

    def reduction(self, match: str) -> np.ndarray:
        return reduction_matrix(self.Bh, match_rows(self.tm.basis.names, match))


def build(tm: tunnel.TunnelModel, article, extra_sites=()) -> EmulationModel:
    """The emulator's data; ``extra_sites``: more force points than the four stingers (site
    names, pushed along world z like the stingers; a rig with more shakers), usable only as
    ideal forces (``Emulator(apply="ideal")`` and the breakdown's reduction rows)."""
    from rig.analysis.modal_model import output_matrix

    Batt = stinger_jacobian(article.model, article.qpos_eq, extra_sites)
    return EmulationModel(tm, Batt, tm.basis.shapes.T @ Batt, output_matrix(article.model, article.qpos_eq),
                          accelerometer_noise_in_s2())


class Emulator:
    """The dry wind tunnel's real-time loop as a rig controller (4 accelerometers in, four stinger
    forces in N out, ``outputs = "all"``) at ``speed`` (m/s) and ``density`` (kg/m^3).

    ``match``: the reduction's modes (``MATCH``); ``state``: ``"estimate"`` (the Kalman filter on
    the accelerometers) or ``"true"`` (the simulated state; needs the emulator as physics hook);
    ``apply``: ``"stingers"`` (the four forces as commands through the rig's drive),
    ``"ideal"`` (the four forces exactly, at the attachment sites) or ``"distributed"`` (the box
    forces everywhere, no reduction), the last two as the physics hook with the sample's timing;
    ``excitation_n`` (n, 2): the known gust excitation forces per experiment sample (N), fed to
    the estimator's model; ``delay_substeps`` and ``delay_fraction``: where in the sample an ideal
    force takes effect (the loop's computational delay, ``Rig.delay_substeps`` / ``delay_fraction``:
    a delay inside a physics step gives that step the mean of the old and new force, as the rig's
    drive does); ``substeps``: physics steps per sample (``Rig.substeps``). ``commands`` keeps each
    sample's four forces (N).

    For ``state="estimate", apply="stingers"`` (the hardware path) a sample is one precomputed
    state-space update (``linear``, from ``linear_update``; the observer then only holds the
    filter's matrices); ``per_step=True`` keeps the per-step formulation (``step_by_step``),
    which the other variants always use.
    """

    dt = 1 / 500.0
    output_unit = "N"
    outputs = "all"
    n_inputs = 4
    n_outputs = 4

    def __init__(self, em: EmulationModel, speed: float, density: float, *, match: str = "suspension", state: str = "estimate",
                 apply: str = "stingers", excitation_n: np.ndarray | None = None, delay_substeps: int = 1, substeps: int = 8,
                 per_step: bool = False, delay_fraction: float = 0.0):
        if state not in STATES or apply not in APPLY:
            raise ValueError(f"emulator state {state!r} / apply {apply!r}: expected {STATES} / {APPLY}")
        if em.Batt.shape[1] != len(STINGERS) and apply == "stingers":
            raise ValueError(f"emulator with {em.Batt.shape[1]} force points: the rig drives {len(STINGERS)} stingers; "
                             "extra force points exist only as ideal forces (apply='ideal')")
        if not (np.isfinite(speed) and speed > 0 and np.isfinite(density) and density > 0):
            raise ValueError(f"emulator speed {speed!r} m/s, density {density!r} kg/m^3: must be finite and positive")
        self.em, self.speed, self.density = em, float(speed), float(density)
        self.match, self.state, self.apply_mode = match, state, apply
        self.name = f"emulator-{match}-{state}-{apply}"
        tm = em.tm
        self.R = em.reduction(match)
        self.q_inf = 0.5 * self.density * self.speed ** 2
        r = tm.b_ref / self.speed
        self.A0, self.A1, self.A2 = tm.rfa.A[0], r * tm.rfa.A[1], r * r * tm.rfa.A[2]
        self.Alag = tm.rfa.A[3:]
        a = tm.rfa.lags * self.speed / tm.b_ref
        e = np.exp(-a * self.dt)
        self.e, self.g = e[:, None], ((1 - e) / (a * self.dt))[:, None]
        self.observer = Observer(tm.basis, em.Jy, em.Bh, em.noise, self.dt) if state == "estimate" else None
        self.excitation = None if excitation_n is None else np.asarray(excitation_n, dtype=float)
        if self.excitation is not None and (self.excitation.ndim != 2 or self.excitation.shape[1] != 2
                                            or not np.all(np.isfinite(self.excitation))):
            raise ValueError(f"emulator excitation_n of shape {self.excitation.shape}: expected finite gust forces (n, 2) N")
        self.gust_cols = [STINGERS.index("gust_left"), STINGERS.index("gust_right")]
        self.every_substep = apply != "stingers"
        self.delay_substeps, self.substeps, self.delay_fraction = int(delay_substeps), int(substeps), float(delay_fraction)
        # Distributed: the box forces' generalised force per Roger term on the modal state.
        self.Gd = [tm.G[0], r * tm.G[1], r * r * tm.G[2], *tm.G[3:]]
        self.data = None
        # The hardware path reads nothing but y and the known excitation, all of it linear: one
        # state-space update (``linear_update``) in place of the per-step formulation.
        self.linear = self.first = None
        if state == "estimate" and apply == "stingers" and not per_step:
            self.first, self.linear = linear_update(self)
            self._u = np.zeros(self.linear.n_inputs)
        self.reset()

    # -- the controller contract
    def reset(self) -> None:
        m = self.em.tm.basis.m
        self.X = np.zeros((len(self.Alag), m))
        self.eta_prev = np.zeros(m)
        self._F_applied = np.zeros(m)
        self.k = 0
        self.commands: list[np.ndarray] = []
        self.pending = self.current = np.zeros(self.em.Batt.shape[0])
        if self.observer is not None:
            self.observer.reset()
        if self.linear is not None:
            self.linear.reset()

    @property
    def F_applied(self) -> np.ndarray:
        """(m,) the modal force the estimator's model applies over the sample after the last one."""
        return self.em.Bh @ self.linear.x[-4:] if self.linear is not None else self._F_applied

    def add_applied(self, forces_n: np.ndarray) -> None:
        """Tell the estimator's model of the applied force about stinger forces (4,) N commanded
        beside the emulator's own over the sample after the last one (a suppression controller's)."""
        if self.linear is not None:
            self.linear.x[-4:] += forces_n
        else:
            self._F_applied = self._F_applied + self.em.Bh @ forces_n

    def _known_force(self, k: int) -> np.ndarray:
        if self.excitation is None or k >= len(self.excitation):
            return np.zeros(self.em.tm.basis.m)
        return self.em.Bh[:, self.gust_cols] @ self.excitation[k]

    def step(self, y: np.ndarray) -> np.ndarray:
        if self.linear is None:
            return self.step_by_step(y)
        u, k = self._u, self.k
        u[:4] = y
        u[4:] = self.excitation[k] if self.excitation is not None and k < len(self.excitation) else 0.0
        if k == 0:  # the lag states' first update skipped: the first sample's own update
            self.first.x[:] = self.linear.x
            f = self.first.step(u)
            self.linear.x[:] = self.first.x
        else:
            f = self.linear.step(u)
        self.k = k + 1
        self.commands.append(f)
        return f.copy()

    def step_by_step(self, y: np.ndarray) -> np.ndarray:
        """One sample as the DAQ computes it, step by step (the state-space form's reference)."""
        tm = self.em.tm
        F_known = self._known_force(self.k)
        if self.observer is not None:
            eta, deta, ddeta = self.observer.update(np.asarray(y, float), None, self._F_applied + F_known)
        else:
            d = self.data
            eta = tm.projector @ (d.qpos - tm.qpos_eq)
            deta, ddeta = tm.projector @ d.qvel, tm.projector @ d.qacc
        if self.k > 0:
            self.X *= self.e
            self.X += self.g * (eta - self.eta_prev)
        self.eta_prev = eta
        Q = self.q_inf * (self.A0 @ eta + self.A1 @ deta + self.A2 @ ddeta + np.einsum("lij,lj->i", self.Alag, self.X))
        self.k += 1
        if self.apply_mode == "distributed":
            z = [eta, deta, ddeta, *self.X]
            self.pending = self.q_inf * sum(G @ zt for G, zt in zip(self.Gd, z))
            self._F_applied = Q  # the box forces' projection on the modes is the modal RFA's
            f = np.zeros(4)
        else:
            f = self.R @ Q
            self._F_applied = self.em.Bh @ f
            if self.apply_mode == "ideal":
                self.pending = self.em.Batt @ f
                f = np.zeros(4)
        self.commands.append(self.R @ Q if self.apply_mode != "distributed" else f)
        return f

    # -- the physics hook (data access; the ideal and distributed loads)
    def apply(self, model, data, i: int) -> None:
        if self.apply_mode == "stingers":
            return
        self.current = _held(self, data, i)

    def hook_reset(self, model, data) -> None:
        self.data = data
        data.qfrc_applied[:] = 0.0
        self.current = self.pending = np.zeros(model.nv)


def linear_update(emu: Emulator):
    """(first, steady) ``DiscreteController`` pair equal to ``emu.step_by_step`` for
    ``state="estimate", apply="stingers"``: inputs u (6,) [y (4,) in/s^2, the known gust excitation
    (2,) N], outputs the four stinger forces (N), state [the observer's prediction (2m,), the lag
    states (n_lags m,), eta at the last sample (m,), the last sample's stinger forces (4,)].
    Every stage of a sample (the filter, Roger's lags, the apparent mass, the reduction) is
    linear in these; the first sample's update (``first``) skips the lags' update as the
    per-step form does, every later one is ``steady``."""
    from rig.experiment.controller import DiscreteController

    obs, Bh = emu.observer, emu.em.Bh
    m, nl = emu.em.tm.basis.m, len(emu.Alag)
    sizes = (2 * m, nl * m, m, 4, 4, 2)
    p, X, eta_prev, f_prev, y, w = np.split(np.eye(sum(sizes)), np.cumsum(sizes)[:-1])
    F = Bh @ f_prev + Bh[:, emu.gust_cols] @ w  # the applied modal force the filter is told
    x = p + obs.L @ (y - obs.Cy @ p - obs.Dy @ F)
    eta, deta, ddeta = x[:m], x[m:], obs.acc_x @ x + obs.acc_F @ F
    n = sum(sizes[:4])
    pair = []
    for lags in (X, (emu.e[:, :, None] * X.reshape(nl, m, -1) + emu.g[:, :, None] * (eta - eta_prev)).reshape(nl * m, -1)):
        Q = emu.q_inf * (emu.A0 @ eta + emu.A1 @ deta + emu.A2 @ ddeta + np.einsum("lij,ljn->in", emu.Alag, lags.reshape(nl, m, -1)))
        f = emu.R @ Q
        nxt = np.vstack([obs.Ad @ x + obs.Bd @ F, lags, eta, f])
        pair.append(DiscreteController(nxt[:, :n], nxt[:, n:], f[:, :n], f[:, n:], emu.dt, name=emu.name))
    return tuple(pair)


class _HookView:
    pass


class SampledHook:
    """A physics hook run as the DAQ loop's sample would run it: ``inner`` (a per-step hook such
    as ``tunnel.WindTunnel``) evaluated once at each sample's start (t_k, from the state then),
    its load written ``delay_substeps`` physics steps later and held over the sample (the
    computational delay and the zero-order hold, without the estimate or the drive)."""

    every_substep = True

    def __init__(self, inner, delay_substeps: int = 1, substeps: int = 8, delay_fraction: float = 0.0):
        self.inner, self.delay_substeps, self.substeps = inner, int(delay_substeps), int(substeps)
        self.delay_fraction = float(delay_fraction)
        self.name = f"sampled {getattr(inner, 'name', type(inner).__name__)}"

    def reset(self, model, data) -> None:
        self.inner.reset(model, data)
        self.current = np.zeros(model.nv)
        self.pending = self.current

    def apply(self, model, data, i: int) -> None:
        if i % self.substeps == 0:
            self.inner.apply(model, data, i)
            self.pending = data.qfrc_applied.copy()
        self.current = _held(self, data, i)


def _held(hook, data, i: int) -> np.ndarray:
    """The held load of ``hook`` (its ``current``, ``pending``, ``substeps``, ``delay_substeps``,
    ``delay_fraction``) written to ``data.qfrc_applied`` for physics step ``i``; returns the load
    held from now on. The step the delay ends inside gets the mean force (the rig's drive's rule)."""
    current = hook.current
    if i % hook.substeps == hook.delay_substeps % hook.substeps:
        if hook.delay_fraction:
            data.qfrc_applied[:] = hook.delay_fraction * current + (1 - hook.delay_fraction) * hook.pending
            return hook.pending
        current = hook.pending
    data.qfrc_applied[:] = current
    return current


def as_hook(emulator: Emulator):
    """The emulator's physics-hook face for ``Rig(physics_hook=...)`` (``reset(model, data)``
    binds the data; the controller's own ``reset`` is the loop's controller reset)."""
    view = _HookView()
    view.reset = emulator.hook_reset
    view.apply = emulator.apply
    view.every_substep = emulator.every_substep
    view.reads_sensors = False  # the state (qpos, qvel, qacc) only: the loop may skip the sensors between samples
    view.name = emulator.name
    return view


def actuator_forces(calibration: actuators.ActuatorCalibration, volts: np.ndarray) -> np.ndarray:
    """The gust pair's force (N, (n, 2)) for gust volts (n, 2) through the calibration's curves."""
    full = np.zeros((len(volts), 4))
    full[:, [STINGERS.index("gust_left"), STINGERS.index("gust_right")]] = volts
    return calibration.volts_to_force(full)[:, [STINGERS.index("gust_left"), STINGERS.index("gust_right")]]
