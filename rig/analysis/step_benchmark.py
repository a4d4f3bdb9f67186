"""Candidates for a cheaper physics step, each measured for speed and fidelity side by side.

Every candidate is the article of one configuration stepped some other way: a solver or Jacobian
setting, disable flags, sensors evaluated only where the DAQ reads them, fewer modal-damper
wraps, another integrator, or the article without selective mass scaling
(``rig.model.mass_scaling``) at 0.25 ms (the default before mass scaling) or stepped at 0.5 ms. For each, in one process and interleaved (so the
machine's other load falls on all of them alike):

- speed: CPU time per 0.25 ms of simulated time (``time.process_time``, the least disturbed by
  other processes on a shared machine), best of ``repeat`` alternating timings, and the spread
  (median over best); the real-time factor that gives; the ratio to the committed setting;
- fidelity, as stepped: the six table modes' frequencies against the first candidate's (the
  committed setting, surveyed in the same run) and their damping against the table's (Callahan
  2019, Table A), from the transition matrix at the candidate's own step (``rig.analysis.survey``);
  the damping of every other mode below 60 Hz (suspension and out-of-table modes, which the
  closed loops' stability depends on) against the first candidate's; and the spectral radius of
  that transition (above 1: the step is unstable);
- fidelity, nonlinear: the four accelerometers over a driven chirp with the armatures' stiction
  (the rig's own model), against the committed setting's, as the largest difference over the
  largest response.

The committed setting is the parameter file's: selective mass scaling, Euler at 0.5 ms, Newton
without warmstart, MuJoCo's automatic (dense, nv < 60) Jacobian, modal dampers thinned at 1 %. ``rollout_threads`` measures ``mujoco.rollout`` with several runs per
call on one and on several threads (wall time; identical results). ``loop_cases`` and
``timed_rows`` are ``ironbird bench``'s rows on the ground and its interleaved timing.
"""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from rig.analysis.survey import survey
from rig.experiment import Rig, random_stable_controller, signals
from rig.hardware import actuators, daq
from rig.model import configurations, linear
from rig.model.build import build_article
from rig.model.params import Parameters
from rig.model.reference import damping_ratios

D = mujoco.mjtDisableBit


@dataclass(frozen=True)
class Candidate:
    name: str
    options: dict  # model.opt attributes; "disable": flags or-ed in, "enable": disable flags cleared
    params: dict  # parameter-file overrides (rebuild)
    sensors_last: bool = False  # sensors only on each sample's last substep (per-sample loop)
    wing_segments: int | None = None


# The comparison setting: the article without mass scaling at a 0.25 ms step (the default before
# the mass-scaling default); the builder tunes the modal dampers at that step. Candidates that
# step it at 0.5 ms override only the step (``options``), on the article built at 0.25 ms.
UNSCALED_QUARTER_MS = {("simulation", "mass_scaling"): 0, ("simulation", "timestep"): 0.00025}

CANDIDATES = (
    Candidate("committed: selective mass scaling, Euler 0.5 ms, Newton, auto (dense) Jacobian, no warmstart", {}, {}),
    Candidate("warmstart on (before)", {"enable": D.mjDSBL_WARMSTART}, {}),
    Candidate("sparse Jacobian", {"jacobian": mujoco.mjtJacobian.mjJAC_SPARSE}, {}),
    Candidate("solver CG", {"solver": mujoco.mjtSolver.mjSOL_CG}, {}),
    Candidate("solver PGS", {"solver": mujoco.mjtSolver.mjSOL_PGS}, {}),
    Candidate("unused stages off (equality, limit, midphase, filterparent)",
              {"disable": D.mjDSBL_EQUALITY | D.mjDSBL_LIMIT | D.mjDSBL_MIDPHASE | D.mjDSBL_FILTERPARENT}, {}),
    Candidate("island discovery off", {"disable": D.mjDSBL_ISLAND}, {}),
    Candidate("joint damping explicit (eulerdamp off)", {"disable": D.mjDSBL_EULERDAMP}, {}),
    Candidate("sensors on each sample's last substep only (the per-sample loop's)", {}, {}, sensors_last=True),
    Candidate("modal dampers thinned at 3 % (was 1 %)", {}, {("simulation", "modal_damper_floor"): 0.03}),
    Candidate("modal dampers thinned at 5 %", {}, {("simulation", "modal_damper_floor"): 0.05}),
    Candidate("implicitfast 0.5 ms, mass-scaled", {"integrator": mujoco.mjtIntegrator.mjINT_IMPLICITFAST}, {}),
    Candidate("unscaled, Euler 0.25 ms (the default before mass scaling)", {}, UNSCALED_QUARTER_MS),
    Candidate("unscaled, Euler 0.25 ms, eulerdamp off", {"disable": D.mjDSBL_EULERDAMP}, UNSCALED_QUARTER_MS),
    Candidate("unscaled, implicitfast 0.25 ms", {"integrator": mujoco.mjtIntegrator.mjINT_IMPLICITFAST}, UNSCALED_QUARTER_MS),
    Candidate("unscaled, Euler 0.5 ms", {"timestep": 0.0005}, UNSCALED_QUARTER_MS),
    Candidate("unscaled, implicitfast 0.5 ms", {"timestep": 0.0005, "integrator": mujoco.mjtIntegrator.mjINT_IMPLICITFAST},
              UNSCALED_QUARTER_MS),
    Candidate("unscaled, discrete 0.5 ms (implicit stiffness)", {"timestep": 0.0005, "integrator": mujoco.mjtIntegrator.mjINT_DISCRETE},
              UNSCALED_QUARTER_MS),
    Candidate("unscaled, 8 wing segments (not recalibrated), 0.25 ms", {}, UNSCALED_QUARTER_MS, wing_segments=8),
)


@dataclass
class CandidateRow:
    name: str
    us_per_step: float  # CPU us per 0.25 ms of simulated time
    spread: float  # median / best - 1
    real_time_factor: float
    ratio: float  # to the committed setting's cost
    wraps: int  # modal-damper tendon wraps
    spectral_radius: float  # of the as-stepped transition
    frequency_change_pct: float  # largest |f / f_first - 1| over the six table modes (first: the committed setting)
    damping_error_pct: float  # largest |zeta / zeta_table - 1|
    other_damping_change_pct: float  # largest |zeta / zeta_first - 1| over every other mode below 60 Hz
    response_difference: float  # largest accelerometer difference over the largest response (driven, stiction)
    status: str


def _apply(model: mujoco.MjModel, options: dict) -> mujoco.MjModel:
    m = copy.copy(model)
    for key, value in options.items():
        if key == "disable":
            m.opt.disableflags |= int(value)
        elif key == "enable":
            m.opt.disableflags &= ~int(value)
        else:
            setattr(m.opt, key, value)
    return m


class _Stepper:
    """One candidate's rig model, stepped per 2 ms sample with the chirp's coil forces."""

    def __init__(self, cand: Candidate, article, force: np.ndarray):
        self.rig = Rig(article)  # the rig's own copy: stiction on the armatures
        self.model = _apply(self.rig.model, cand.options)
        self.sub = int(round(self.rig.dt / self.model.opt.timestep))
        self.cand, self.force = cand, force
        self.flags = int(self.model.opt.disableflags)

    def run(self) -> tuple[float, np.ndarray, bool]:
        m, r = self.model, self.rig
        data = mujoco.MjData(m)
        data.qpos[:] = r.article.qpos_eq
        mujoco.mj_forward(m, data)
        out = np.empty((len(self.force), 4))
        ids, ai, sub, last = r.coil_ids, r.accel_idx, self.sub, self.cand.sensors_last
        off, on = self.flags | int(D.mjDSBL_SENSOR), self.flags
        t = time.process_time()
        for k, f in enumerate(self.force):
            data.ctrl[ids] = f
            if last:
                m.opt.disableflags = off
                mujoco.mj_step(m, data, sub - 1)
                m.opt.disableflags = on
                mujoco.mj_step(m, data)
            else:
                mujoco.mj_step(m, data, sub)
            out[k] = data.sensordata[ai]
        wall = time.process_time() - t
        ok = bool(np.all(np.isfinite(out)) and data.time > (len(self.force) * sub - 0.5) * m.opt.timestep)
        return wall, out, ok


def step_candidates(params: Parameters, config_id: int = 0, duration_s: float = 0.5, repeat: int = 15,
                    candidates=CANDIDATES, progress=None) -> list[CandidateRow]:
    """Speed and fidelity of each candidate (see the module's docstring), the first the reference."""
    config = configurations.get(configurations.load_all(params), config_id)
    committed = first_zeta = None
    targets = damping_ratios()
    articles, steppers, fidelity = {}, [], []
    samples = int(round(duration_s * daq.SAMPLE_RATE_HZ))
    volts = signals.excitation("chirp", duration_s, 1.0, input="both")
    for cand in candidates:
        key = (tuple(sorted(cand.params.items())), cand.wing_segments)
        if key not in articles:
            prm = params.replace(cand.params) if cand.params else params
            articles[key] = build_article(prm, config, wing_segments=cand.wing_segments)
        article = articles[key]
        if not steppers:
            r0 = Rig(article)
            ao = np.zeros((samples, 4))
            ao[:, [0, 2]] = volts[:samples]
            force = actuators.DriveChain(r0.units, r0.dt).run(daq.quantize(ao))
        st = _Stepper(cand, article, force)
        steppers.append(st)
        surveyed = copy.copy(article)
        surveyed.model = _apply(article.model, cand.options)
        h = surveyed.model.opt.timestep
        A = linear.as_stepped_transition(surveyed.model, article.qpos_eq)
        radius = float(np.max(np.abs(np.linalg.eigvals(A))))
        lam = linear.poles_from_transition(A, h)[0]
        lam = lam[(lam.imag > 0) & (np.abs(lam) < 2 * np.pi * 60.0)]
        lam = lam[np.argsort(np.abs(lam))]
        zeta_all = -lam.real / np.abs(lam)
        if first_zeta is None:
            first_zeta = zeta_all
        other = (100 * float(np.max(np.abs(zeta_all / first_zeta - 1))) if len(zeta_all) == len(first_zeta) else float("nan"))
        try:
            rows = survey(surveyed)
            if committed is None:
                committed = np.array([r.frequency_hz for r in rows])
            fc = 100 * float(np.max(np.abs(np.array([r.frequency_hz for r in rows]) / committed - 1)))
            dz = 100 * float(np.max(np.abs(np.array([r.damping_ratio for r in rows]) / targets - 1)))
            status = "ok" if radius <= 1 + 1e-9 else "unstable"
        except Exception as exc:  # a step so unstable that a mode is lost
            fc = dz = float("nan")
            status = f"survey failed: {type(exc).__name__}"
        m = article.model
        wraps = int(sum(m.tendon_num[i] for i in range(m.ntendon) if m.tendon(i).name.startswith("modal_damper")))
        fidelity.append((wraps, radius, fc, dz, other, status, h))
        if progress:
            progress(f"built {cand.name}")
    times = [[] for _ in steppers]
    outs = [None] * len(steppers)
    for rep in range(max(1, repeat)):
        for i, st in enumerate(steppers):
            wall, out, ok = st.run()
            times[i].append(wall)
            if rep == 0:
                outs[i] = (out, ok)
    ref_out = outs[0][0]
    scale = float(np.max(np.abs(ref_out)))
    result = []
    base = min(times[0]) / samples
    for cand, t, (out, ok), (wraps, radius, fc, dz, other, status, h) in zip(candidates, times, outs, fidelity):
        per_sample = min(t) / samples  # CPU s per 2 ms sample
        us = per_sample * daq.SAMPLE_RATE_HZ * 0.00025 * 1e6  # per 0.25 ms simulated
        diff = float(np.max(np.abs(out - ref_out))) / scale if ok else float("nan")
        if not ok and status == "ok":
            status = "diverged"
        result.append(CandidateRow(cand.name, us, float(np.median(t) / min(t) - 1), (1.0 / daq.SAMPLE_RATE_HZ) / per_sample,
                                   per_sample / base, wraps, radius, fc, dz, other, diff, status))
    return result


def loop_cases(rig: Rig, volts: np.ndarray, duration_s: float, seed: int) -> list[tuple[str, object]]:
    """``ironbird bench``'s rows on the ground, as (name, case) for ``timed_rows``: bare ``mj_step``
    (one call of every step; one call of ``rig.substeps`` per 500 Hz sample; the same driven by
    ``volts``' coil forces (the drive chain precomputed), and that with the sensors evaluated only
    on each sample's last substep, as the per-sample loop steps), then the open loop through
    ``mujoco.rollout`` and through the per-sample loop and the closed loop with a random stable
    10-state controller, all on ``volts`` (n, 2) V for ``duration_s`` s, run ``seed``."""
    m, h = rig.model, rig.model.opt.timestep
    samples = rig.n_tare + int(round(duration_s * rig.rate_hz))
    steps = samples * rig.substeps
    done = lambda data: "ok" if data.time > (steps - 1) * h else "reset"  # noqa: E731 - MuJoCo resets an unstable run's clock

    def bare_one_call() -> str:
        data = rig.article_data()
        mujoco.mj_step(m, data, steps)
        return done(data)

    def bare_per_sample() -> str:
        data = rig.article_data()
        for _ in range(samples):
            mujoco.mj_step(m, data, rig.substeps)
        return done(data)

    ao = np.zeros((samples, 4))
    ao[rig.n_tare + rig.delay:, [0, 2]] = volts[:samples - rig.n_tare - rig.delay]
    force = actuators.DriveChain(rig.units, rig.dt).run(daq.quantize(ao))

    def bare_driven() -> str:
        data = rig.article_data()
        for k in range(samples):
            data.ctrl[rig.coil_ids] = force[k]
            mujoco.mj_step(m, data, rig.substeps)
        return done(data)

    def bare_driven_quiet() -> str:
        data, opt = rig.article_data(), m.opt
        flags = int(opt.disableflags)
        quiet = flags | int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
        for k in range(samples):
            data.ctrl[rig.coil_ids] = force[k]
            opt.disableflags = quiet
            mujoco.mj_step(m, data, rig.substeps - 1)
            opt.disableflags = flags
            mujoco.mj_step(m, data)
        return done(data)

    cases = [("bare mj_step (one call)", bare_one_call), (f"bare mj_step(nstep={rig.substeps}) per sample", bare_per_sample),
             ("bare, driven by the chirp's coil forces", bare_driven), ("bare, driven, sensors on last substep", bare_driven_quiet)]
    for name, ctrl, fast in (("open loop (rollout)", None, True), ("open loop (per-sample loop)", None, False),
                             ("closed loop (10-state controller)", random_stable_controller(10, seed=seed), False)):
        cases.append((name, lambda ctrl=ctrl, fast=fast: rig.run(volts, ctrl, duration_s, seed=seed, rollout=fast).status))
    return cases


def timed_rows(cases, repeat: int, steps: int) -> tuple[list[tuple[str, float, str]], dict[str, list[float]]]:
    """(rows, rounds): per case a row (name, CPU s, status), the shortest of ``repeat`` rounds,
    each round running every case once in turn, so a drift of the machine's speed reaches every
    row of a ratio alike (rows timed one after the other moved the ratios by several per cent
    between runs); ``rounds``: name -> each round's CPU s, for ratios paired within a round. A case
    that ran fewer than ``steps`` physics steps (stopped by the interlock) is charged per step it
    ran: its CPU time scaled to the full length, its status saying so."""
    times: dict[str, list] = {name: [] for name, _ in cases}
    for _ in range(max(1, repeat)):
        for name, fn in cases:
            t = time.process_time()
            out = fn()
            cpu = time.process_time() - t
            status, ran = out if isinstance(out, tuple) else (out, steps)
            times[name].append((cpu * steps / ran if ran < steps else cpu, status, ran))
    rows = []
    for name, _ in cases:
        wall, status, ran = min(times[name], key=lambda x: x[0])
        if ran < steps:
            status = f"{status} (CPU scaled from its {ran} of {steps} steps)"
        rows.append((name, wall, status))
    return rows, {name: [t[0] for t in times[name]] for name, _ in cases}


def paired_ratios(rounds: dict[str, list[float]], name: str, reference: str) -> list[float]:
    """Each round's CPU time of ``name`` over the same round's ``reference`` (timed_rows' rounds)."""
    return [a / b for a, b in zip(rounds[name], rounds[reference])]


def rollout_threads(article, duration_s: float = 1.0, runs: int = 2, repeat: int = 5) -> list[tuple[str, float, float]]:
    """Open-loop physics of ``runs`` runs through ``mujoco.rollout``: one call per run, one call
    for all on one thread, one call on ``runs`` threads. Rows (name, wall s per run, max |state
    difference| to one call per run)."""
    rig = Rig(article)
    m = rig.model
    nstep = int(round(duration_s / m.opt.timestep))
    rng = np.random.default_rng(0)
    ctrl = np.zeros((runs, nstep, m.nu))
    ctrl[:, :, rig.coil_ids] = rng.normal(0, 0.2, (runs, nstep // rig.substeps, 4)).repeat(rig.substeps, axis=1)
    data = [rig.article_data() for _ in range(runs)]
    state = np.empty(rig.nstate)
    mujoco.mj_getState(m, data[0], state, rig.state_spec)
    states = np.tile(state, (runs, 1))

    def one_by_one():
        return np.concatenate([mj_rollout.rollout(m, data[0], states[i:i + 1], ctrl[i:i + 1])[0] for i in range(runs)])

    variants = (("one call per run", one_by_one),
                (f"{runs} runs in one call, 1 thread", lambda: mj_rollout.rollout(m, data[0], states, ctrl)[0]),
                (f"{runs} runs in one call, {runs} threads", lambda: mj_rollout.rollout(m, data, states, ctrl)[0]))
    walls = [[] for _ in variants]
    res = [None] * len(variants)
    for _ in range(repeat):
        for i, (_, fn) in enumerate(variants):
            t = time.perf_counter()
            res[i] = fn()
            walls[i].append(time.perf_counter() - t)
    return [(name, min(w) / runs, float(np.max(np.abs(r - res[0])))) for (name, _), w, r in zip(variants, walls, res)]
