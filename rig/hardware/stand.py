"""The virtual actuator calibration stand and the thesis's calibration procedure.

The scene (``build_stand_spec``, exported to models/calibration_stand/stand.xml): a voice-coil
armature on a vertical slide joint (mass, bearing damping and timestep from the article's
parameter file) whose tip, the load cell's button, is held to ground by an equality
``connect`` constraint. A constraint rather than a stiff spring: the load cell is far stiffer
than anything the physics step (0.25-0.5 ms) could integrate explicitly, and a spring soft enough to be stable
would put a resonance near 200 Hz, inside the test band. MuJoCo's ``force`` sensor at the
button reads the constraint force (tension and compression, N; +z = the coil pushing up).

The procedure (Callahan 2019): for each actuator, sine drives of amplitude 0.5..5.0 V in 0.5 V
steps at 0 (DC), 1, 5, 10, 50, 75, 100 and 200 Hz, sampled by the 500 Hz DAQ (each output sample
held over the physics substeps (four of the parameter file's 0.5 ms step), the DriveChain stepped at the physics step so the
amplifier's current settles within the sample as it would), the load cell read at 500 Hz
(at the end of each sample interval: the phase includes the DAQ's one-sample output-to-input
delay) with noise, tared over
``TARE_S`` of zero drive before each point; a least-squares sinusoid (amplitude, phase,
offset) fitted to the force at the drive frequency, and its R^2. DC convention: a constant
drive; the amplitude is the mean tared force and R^2 = 1 - sum (F - mean)^2 / sum F^2, the
share of the record's power (about the load cell's zero) the constant explains; a centred R^2
would be 0 by construction.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from mujoco import rollout
from tqdm import tqdm

from rig.model import params
from rig.hardware.actuators import ActuatorCalibration, DriveChain, unit_list
from rig.hardware.daq import SAMPLE_RATE_HZ, check_drive
from rig.io import atomic_write_text
from rig.paths import MODEL_DIR

STAND_DIR = MODEL_DIR.parent / "calibration_stand"
STAND_XML = STAND_DIR / "stand.xml"
DEFAULT_LOOKUP = STAND_DIR / "actuator_lookup.json"  # the committed stand run (seed 0, units seed 0)

AMPLITUDES_V = tuple(np.round(np.arange(1, 11) * 0.5, 10))      # 0.5 .. 5.0 V
FREQUENCIES_HZ = (0.0, 1.0, 5.0, 10.0, 50.0, 75.0, 100.0, 200.0)
LOAD_CELL_NOISE_N = 0.10   # broadband load-cell + conditioner noise per sample (N, rms), assumed
TARE_S = 0.2               # zero drive before each point; the load cell is zeroed on it
MIN_RECORD_S = 1.0         # each point lasts at least this long ...
MIN_PERIODS = 3            # ... and at least this many periods of the drive
SETTLE_S = 0.05            # left out of each fit (drive switch-on transient)


@dataclass(frozen=True)
class StandRow:
    """One stand point: actuator, drive amplitude (V), frequency (Hz, 0 = DC), fitted force
    amplitude (N), its phase relative to the drive (deg, negative = lag; 0 for DC) and R^2 (1)."""

    actuator: str
    amplitude_v: float
    frequency_hz: float
    force_amplitude_n: float
    phase_deg: float
    r2: float


def build_stand_spec(prm: params.Parameters | None = None) -> mujoco.MjSpec:
    """The calibration stand as an MjSpec (one station; actuators are tested one at a time)."""
    prm = prm or params.load()
    st = prm["stinger"]
    spec = mujoco.MjSpec()
    spec.modelname = "calibration_stand"
    spec.option.timestep = prm["simulation"]["timestep"]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER  # as the article (rig.model.article)
    spec.option.gravity = [0, 0, -9.81]
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    spec.compiler.autolimits = True
    spec.stat.center = [0, 0, 0.12]
    spec.stat.extent = 0.4
    w = spec.worldbody
    w.add_light(pos=[0, -0.4, 0.6], dir=[0, 0.6, -1])
    w.add_geom(name="bench", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.15, 0.1, 0.01], pos=[0, 0, -0.01], rgba=[0.35, 0.3, 0.25, 1])
    w.add_geom(name="housing", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.025, 0.04], pos=[0, 0, 0.04], rgba=[0.15, 0.15, 0.18, 1])
    for sx in (-1, 1):  # the frame that carries the load cell over the armature
        w.add_geom(name=f"frame_post_{'lr'[sx > 0]}", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.008, 0.03, 0.11], pos=[0.08 * sx, 0, 0.11], rgba=[0.55, 0.57, 0.6, 1])
    w.add_geom(name="frame_beam", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.088, 0.03, 0.008], pos=[0, 0, 0.228], rgba=[0.55, 0.57, 0.6, 1])
    w.add_geom(name="load_cell_body", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.016, 0.01], pos=[0, 0, 0.21], rgba=[0.2, 0.45, 0.75, 1])

    arm = w.add_body(name="armature", pos=[0, 0, 0.11])
    arm.add_joint(name="armature", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1], damping=st["armature_damping"])
    arm.add_geom(name="armature", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.012, 0.03], pos=[0, 0, -0.03], mass=st["armature_mass"], rgba=[0.75, 0.45, 0.1, 1])
    arm.add_geom(name="push_rod", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.003, 0.04], pos=[0, 0, 0.04], mass=0.005, rgba=[0.85, 0.85, 0.2, 1])
    button = arm.add_body(name="load_cell", pos=[0, 0, 0.09])
    button.add_geom(name="load_cell_button", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.008, 0.005], pos=[0, 0, 0.005], mass=0.01, rgba=[0.2, 0.45, 0.75, 1])
    button.add_site(name="load_cell", pos=[0, 0, 0], size=[0.004] * 3)
    # The load cell: a connect to ground, as stiff as the step allows (time constant 2 h).
    eq = spec.add_equality(name="load_cell", type=mujoco.mjtEq.mjEQ_CONNECT, objtype=mujoco.mjtObj.mjOBJ_BODY, name1="load_cell", name2="world")
    eq.data[:3] = [0, 0, 0]  # anchor at the button's origin (the load cell's axis)
    eq.solref = [2 * spec.option.timestep, 1.0]
    eq.solimp = [0.99, 0.999, 0.001, 0.5, 2.0]

    coil = spec.add_actuator(name="coil", target="armature", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    coil.gainprm[0] = 1.0  # ctrl is the coil force (N, positive up), from the DriveChain
    coil.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    spec.add_sensor(name="load_cell", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=mujoco.mjtObj.mjOBJ_SITE, objname="load_cell")
    spec.add_sensor(name="encoder", type=mujoco.mjtSensor.mjSENS_JOINTPOS, objtype=mujoco.mjtObj.mjOBJ_JOINT, objname="armature")
    return spec


def write_stand_xml(path=STAND_XML) -> None:
    """Export the stand scene as MJCF (loads in stock MuJoCo: ``python -m mujoco.viewer --mjcf=...``)."""
    atomic_write_text(path, build_stand_spec().to_xml())


def record_seconds(frequency_hz: float) -> float:
    """Length of one point's drive (s): MIN_RECORD_S, or MIN_PERIODS periods if longer."""
    return MIN_RECORD_S if frequency_hz == 0 else max(MIN_RECORD_S, MIN_PERIODS / frequency_hz)


def validate_procedure(amplitudes_v, frequencies_hz) -> tuple[np.ndarray, np.ndarray]:
    """Refuse bad stand inputs before any work, naming the value."""
    amps = np.asarray(amplitudes_v, dtype=float).ravel()
    freqs = np.asarray(frequencies_hz, dtype=float).ravel()
    if len(amps) < 2:
        raise ValueError(f"stand: need at least two drive amplitudes for a calibration curve, got {amps.tolist()}")
    for a in amps:
        if not np.isfinite(a) or a <= 0:
            raise ValueError(f"stand: drive amplitude {a:g} V must be positive")
    check_drive(amps, "stand drive amplitudes")
    if len(set(amps.tolist())) != len(amps):
        raise ValueError(f"stand: repeated drive amplitude in {amps.tolist()}")
    if len(freqs) < 1:
        raise ValueError("stand: need at least one drive frequency")
    nyquist = SAMPLE_RATE_HZ / 2
    for f in freqs:
        if not np.isfinite(f) or f < 0 or f >= nyquist:
            raise ValueError(f"stand: drive frequency {f:g} Hz must lie in [0, {nyquist:g}) Hz (0 = DC, below the 500 Hz DAQ's Nyquist)")
    if len(set(freqs.tolist())) != len(freqs):
        raise ValueError(f"stand: repeated drive frequency in {freqs.tolist()}")
    return amps, freqs


def fit_sinusoid(t: np.ndarray, y: np.ndarray, frequency_hz: float) -> tuple[float, float, float]:
    """Least-squares fit y ~ A sin(w t + phi) + c at the known frequency.

    Returns (A, phi in degrees, R^2). For frequency 0 (DC) returns (mean, 0, uncentred R^2),
    the convention in the module docstring.
    """
    y = np.asarray(y, dtype=float)
    if frequency_hz == 0:
        mean = float(y.mean())
        return mean, 0.0, float(1 - np.sum((y - mean) ** 2) / np.sum(y ** 2))
    w = 2 * np.pi * frequency_hz
    X = np.c_[np.sin(w * t), np.cos(w * t), np.ones_like(t)]
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    resid = y - X @ coef
    r2 = 1 - np.sum(resid ** 2) / np.sum((y - y.mean()) ** 2)
    return float(np.hypot(coef[0], coef[1])), float(np.degrees(np.arctan2(coef[1], coef[0]))), float(r2)


def _rest_state(model: mujoco.MjModel) -> np.ndarray:
    """The stand settled under gravity with no drive (full physics state)."""
    data = mujoco.MjData(model)
    for _ in range(int(0.2 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    state = np.empty(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(model, data, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    state[0] = 0.0  # time
    return state


def run_stand(units, seed: int = 0, amplitudes_v=AMPLITUDES_V, frequencies_hz=FREQUENCIES_HZ,
              progress: bool = True) -> list[StandRow]:
    """The thesis's stand procedure for each unit; rows ordered by actuator, frequency, amplitude.

    Each (actuator, frequency) is one batched ``mujoco.rollout`` over the amplitudes, every
    point starting from rest; load-cell noise is drawn from ``seed`` (one stream per actuator).
    """
    units = unit_list(units)
    amps, freqs = validate_procedure(amplitudes_v, frequencies_hz)
    spec = build_stand_spec()
    base = spec.compile()
    dt = 1 / SAMPLE_RATE_HZ
    sub = int(round(dt / base.opt.timestep))
    if abs(sub * base.opt.timestep - dt) > 1e-12:
        raise ValueError(f"the physics step {base.opt.timestep} s does not divide the DAQ period {dt} s")
    force_axis = base.sensor_adr[base.sensor("load_cell").id] + 2
    streams = np.random.SeedSequence([int(seed), 0x57A4D]).spawn(len(units))
    data = mujoco.MjData(base)
    rows: list[StandRow] = []
    bar = tqdm(total=len(units) * len(freqs), desc="calibration stand", unit="point set", disable=not progress)
    for unit, stream in zip(units, streams):
        model = spec.compile()
        model.dof_frictionloss[model.jnt_dofadr[model.joint("armature").id]] = unit.stiction_n
        x0 = _rest_state(model)
        rng = np.random.default_rng(stream)
        for f in freqs:
            n_tare, n_rec = int(round(TARE_S / dt)), int(round(record_seconds(f) / dt))
            k = np.arange(n_rec)
            wave = np.ones(n_rec) if f == 0 else np.sin(2 * np.pi * f * k * dt)
            volts = np.concatenate([np.zeros((len(amps), n_tare)), amps[:, None] * wave[None, :]], axis=1)
            # The AO holds each sample over the substeps; the amplifier runs at the physics step
            # (one fresh chain per point), so the load cell sees its settled current by the end
            # of each sample interval, as a real one would.
            held = np.repeat(volts.T, sub, axis=0)
            ctrl = DriveChain([unit] * len(amps), base.opt.timestep).run(held).T[..., None]
            _, sens = rollout.rollout(model, data, np.tile(x0, (len(amps), 1)), ctrl)
            # The DAQ reads the load cell at the end of each sample interval (last substep).
            cell = sens[:, sub - 1::sub, force_axis] + rng.normal(0.0, LOAD_CELL_NOISE_N, size=volts.shape)
            cell -= cell[:, :n_tare].mean(axis=1, keepdims=True)  # tare
            t = (k + 1) * dt
            keep = t > SETTLE_S
            for a, rec in zip(amps, cell[:, n_tare:]):
                amp, phase, r2 = fit_sinusoid(t[keep], rec[keep], f)
                rows.append(StandRow(unit.name, float(a), float(f), amp, phase, r2))
            bar.update()
    bar.close()
    return rows


def averaged_curves(rows: list[StandRow]) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
    """Force amplitude (N) averaged over frequency: (actuator names, amplitudes (k,), forces (n, k))."""
    names = tuple(dict.fromkeys(r.actuator for r in rows))
    amps = np.array(sorted({r.amplitude_v for r in rows}))
    F = np.array([[np.mean([r.force_amplitude_n for r in rows if r.actuator == n and r.amplitude_v == a]) for a in amps] for n in names])
    return names, amps, F


def calibration_from_rows(rows: list[StandRow], meta: dict | None = None) -> ActuatorCalibration:
    """The lookup the rig uses: the frequency-averaged curves, linearly interpolated."""
    names, amps, F = averaged_curves(rows)
    m = {"source": "stand", "frequencies_hz": sorted({r.frequency_hz for r in rows})}
    m.update(meta or {})
    return ActuatorCalibration.from_curves(names, amps, F, m)


__all__ = ["StandRow", "build_stand_spec", "write_stand_xml", "run_stand", "fit_sinusoid", "averaged_curves",
           "calibration_from_rows", "validate_procedure", "STAND_XML", "DEFAULT_LOOKUP"]
