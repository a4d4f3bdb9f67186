"""``ironbird wind-tunnel``'s work: a flutter test on the rig in the virtual wind tunnel.

At each air speed the rig runs as it is (stingers attached, accelerometers, encoders, DAQ loop,
interlock) with the tunnel's aerodynamics (``rig.aero.tunnel``) as its physics hook:

1. **Excitation**: a sine burst on the gust stingers (``rig.experiment.signals``' sine dwell,
   ``BURST_CYCLES`` cycles at ``BURST_V``; with a suppression law on, sized to the law's noise floor
   within the stroke, ``law_on.burst_volts``; in the truth's open-loop margin runs, the largest
   calibrated level within the rig's limits, ``rig.aero.burst_level``), at the frequency the pre-test analysis (the p-method on
   the same RFA) gives the watched root at that speed, in phase on the two gusts for a symmetric
   root and in opposition for an antisymmetric one; then zero drive for ``decay_s``.
2. **Identification** of the free decay (from 1 s after the burst): the eigensystem realisation
   algorithm (ERA, Juang and Pappa 1985) on the four stinger encoders (displacement: the
   suspension's sub-hertz roots are far stronger there than in the accelerometers), low-passed
   and decimated to about 12 samples per period of the watched root; the identified pole nearest
   the pre-test root gives the frequency, damping ratio and growth rate (Re p); the nearest other
   pole under ``PARTNER_MAX_ZETA`` damping is the flutter margin's partner mode, except where the
   partner has its own window (next).
   **The margin's partner** (the pre-test choice, ``_partner_mode``): at subcritical speeds in the
   open loop, a burst at the partner's pre-test frequency and a free decay of five of its time
   constants come before the watched root's burst (``partner_block``), and the partner's pole is
   fitted on that window with the watched root held at its identified pole and the window's other
   structural pre-test roots fitted free beside it (``identify_partner``, ``window_roots``,
   ``rig.aero.partner``).
   The heavily damped partner is gone within seconds of a burst at the watched root's frequency,
   so the watched root's 20 s decay holds little of it.
   **The bearings' friction** (truth, the same margin runs): the armatures' Coulomb friction
   biases a linear fit of a free decay, so the watched root is re-fitted from ERA's pole with
   the friction in the model, its size identified on that 20 s decay (``friction_aware``,
   ``rig.aero.coulomb_decay``); the partner's fit then holds that root and that size.
3. **Predictions from the subcritical speeds** (those at or below ``SUBCRITICAL_FRACTION`` of the
   pre-test flutter speed that decayed): the damping trend (growth rate against speed, a
   quadratic through the points, its first zero above the last) and the Zimmerman-Weissenburger
   flutter margin F of the watched root and its partner (F quadratic in the dynamic pressure for
   a binary system; its zero is the flutter dynamic pressure). The tunnel's own flutter speed is
   where the measured growth rate crosses zero between the last decaying and the first growing
   (or interlock-stopped) speed, linearly interpolated.

Above the flutter speed the interlock stops the run on the growing response (its growth rate
identified on-line from the free decay, ``flutter_interlock``), or on the end stops or the
accelerometers' range if they come first; the data up to then are kept and fitted.

Which instability: the tunnel is the rig as it is, so the watched root is the **first
instability of the full model** (lowest p-method crossing, suspension modes included). On the
article that is the oscillating pitch / fore-aft pendulum of the suspended body (config 0:
31.1 m/s, 0.70 Hz), long before the wings' torsion-bending flutter (81 m/s), which this tunnel
cannot reach without a different mount; both are in the pre-test table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from rig.tables import write_csv
from rig.aero import burst_level, coulomb_decay, emulation, ironbird, law_on, pk, rfa as rfas, robust_suppression, suppression, tunnel
from rig.aero.law_on import AT_FLOOR, FELL_TO_FLOOR, closed_loop_root, envelope_growth, fell_to_floor, law_force_lookup
from rig.aero.partner import identify_partner, partner_block, window_roots

WIND_TUNNEL_HEADER = ("config", "mode", "controller", "speed_m_s", "frequency_hz", "damping_ratio", "growth_rate_1_s", "status")
FLUTTER_TEST_HEADER = ("config", "mode", "controller", "flutter_speed_m_s", "method")
MODES = ("truth", "emulated")
BURST_CYCLES = 3
BURST_V = 1.0
DECAY_S = 20.0
SUBCRITICAL_FRACTION = 0.9
# A speed given as 0.9 x V_f counts as subcritical to the rounding of a V_f quoted to four
# significant figures (31.13 m/s for 31.1327 put 0.9 V_f 4e-5 m/s above the line).
SPEED_ROUNDING = 1e-3
PARTNER_MAX_ZETA = 0.3
MAX_MACH = 1.0
ONLINE_FIRST_PERIODS = 4  # the growing-response stop's first estimate: four periods of free decay
ONLINE_CONFIRM = 2  # and its positive estimates in a row (rig.experiment.GrowingResponse)


class WindTunnelInputError(ValueError):
    """A bad input to the wind-tunnel test, named before any work is done."""


def parse_speeds(text: str) -> np.ndarray:
    try:
        return np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise WindTunnelInputError(f"--speeds {text!r}: expected V1,V2,... (m/s)") from None


def check_inputs(speeds, density: float, mach: float, speed_of_sound: float = 340.3) -> None:
    """Refuse negative or non-finite speeds and densities, Mach >= 1 (of the aerodynamics, or of
    any test speed), and a speed list that is empty or not strictly increasing."""
    if not (isinstance(density, (int, float)) and math.isfinite(density) and density > 0):
        raise WindTunnelInputError(f"--density {density!r}: the air density must be a finite positive number (kg/m^3)")
    if not (isinstance(mach, (int, float)) and math.isfinite(mach) and 0 <= mach < MAX_MACH):
        raise WindTunnelInputError(f"Mach {mach!r}: the doublet lattice is subsonic, need 0 <= Mach < 1")
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or len(speeds) == 0:
        raise WindTunnelInputError("--speeds: give at least one speed (m/s)")
    bad = [v for v in speeds if not math.isfinite(v) or v <= 0]
    if bad:
        raise WindTunnelInputError(f"speed {float(bad[0])!r} m/s: speeds must be finite and positive")
    steps = np.flatnonzero(np.diff(speeds) <= 0)
    if len(steps):
        i = steps[0]
        raise WindTunnelInputError(f"speeds not increasing: {float(speeds[i])!r} then {float(speeds[i + 1])!r} m/s")
    if speeds[-1] / speed_of_sound >= 1:
        raise WindTunnelInputError(f"speed {float(speeds[-1])!r} m/s is Mach {speeds[-1] / speed_of_sound:.3f} (sea level): need Mach < 1")


# ---- identification of a free decay
def era_poles(y: np.ndarray, fs: float, order: int, rows: int = 60) -> np.ndarray:
    """Continuous-time poles (1/s) of the free decay ``y`` (n, channels) sampled at ``fs`` (Hz),
    by the eigensystem realisation algorithm with ``order`` states and ``rows`` block rows."""
    n, c = y.shape
    rows = min(rows, max(2, n // 3))
    cols = n - rows
    if cols < order + 2:
        raise ValueError(f"free decay of {n} samples is too short for an order-{order} fit")
    H = np.vstack([y[i:i + cols].T for i in range(rows)])
    U, s, Vt = np.linalg.svd(H[:, :-1], full_matrices=False)
    order = min(order, int(np.sum(s > s[0] * 1e-10)))
    U, s, Vt = U[:, :order], s[:order], Vt[:order]
    Si = np.diag(s ** -0.5)
    z = np.linalg.eigvals(Si @ U.T @ H[:, 1:] @ Vt.T @ Si).astype(complex)
    p = np.log(z[np.abs(z) > 0]) * fs
    return p[p.imag > 0]


@dataclass(frozen=True)
class Identified:
    frequency_hz: float
    damping_ratio: float
    growth_rate: float
    partner: complex | None
    pole: complex


def identify_decay(signal: np.ndarray, rate_hz: float, start: int, p_expected: complex, order: int = 16,
                   p_partner: complex | None = None) -> Identified | None:
    """The pole of the decay ``signal[start:]`` (n, c) nearest ``p_expected`` (1/s), and the
    other pole nearest ``p_partner`` (the flutter margin's partner; default the nearest other
    pole in frequency under ``PARTNER_MAX_ZETA`` damping); None if too short."""
    from scipy import signal as sps

    f_exp = abs(p_expected.imag) / (2 * np.pi)
    y = np.asarray(signal[start:], dtype=float)
    q = max(1, int(rate_hz / (12 * max(f_exp, 0.05))))
    if len(y) < 30 * q:
        return None
    y = y - y.mean(axis=0)
    if q > 1:
        y = sps.decimate(y, q, axis=0, ftype="fir", zero_phase=True)
    scale = y.std(axis=0)
    y = y[:, scale > 0] / scale[scale > 0]
    if y.shape[1] == 0:
        return None
    fs = rate_hz / q
    try:
        poles = era_poles(y, fs, order)
    except (ValueError, np.linalg.LinAlgError):
        return None
    if len(poles) == 0:
        return None
    dist = np.abs(poles.imag - abs(p_expected.imag)) + 0.5 * np.abs(poles.real - p_expected.real)
    i = int(np.argmin(dist))
    p = poles[i]
    others = [x for j, x in enumerate(poles) if j != i and pk.damping_ratio_of(x) < PARTNER_MAX_ZETA and x.imag > 0.2 * p.imag]
    if p_partner is None:
        partner = min(others, key=lambda x: abs(x.imag - p.imag)) if others else None
    else:
        partner = min(others, key=lambda x: abs(x - p_partner)) if others else None
    return Identified(float(p.imag / (2 * np.pi)), pk.damping_ratio_of(p), float(p.real), partner, complex(p))


def friction_aware(ident: Identified, encoders: np.ndarray, rate_hz: float, start: int, excursions, p_watched: complex,
                   p_part: complex, others) -> tuple[Identified, float | None]:
    """The watched root of a margin run re-fitted with the bearings' Coulomb friction in the model
    (``rig.aero.coulomb_decay``): on the encoders' free decay from sample ``start`` to the end,
    the root started at ERA's pole (``ident``), the partner ``p_part`` and the window's other
    structural pre-test roots ``others`` (1/s) fitted free beside it from their pre-test values
    (as the partner's fit does), the friction's forced response from the pre-test model's
    ``excursions`` (``burst_level.Predictor.excursions`` on every stinger), its size fitted.
    Returns the root and the friction's size (N), or ``ident`` and None if the fit fails."""
    fit = coulomb_decay.identify_roots(encoders, rate_hz, start, len(encoders), abs(p_watched.imag) / (2 * np.pi),
                                       [ident.pole, p_part, *others], excursions=excursions)
    if fit is None:
        return ident, None
    p = fit.roots[0]
    return replace(ident, frequency_hz=float(p.imag / (2 * np.pi)), damping_ratio=pk.damping_ratio_of(p), growth_rate=float(p.real),
                   pole=complex(p)), fit.friction_n


# ---- flutter-speed predictions
def zimmerman_weissenburger(p1: complex, p2: complex) -> float:
    """The flutter margin F of two modes' roots p = -beta + i omega (Zimmerman and Weissenburger
    1964): zero when either root's damping is zero, positive while both decay."""
    b1, w1, b2, w2 = -p1.real, abs(p1.imag), -p2.real, abs(p2.imag)
    half_dw2 = (w2 ** 2 - w1 ** 2) / 2
    bm = (b1 + b2) / 2
    return ((half_dw2 + (b2 ** 2 - b1 ** 2) / 2) ** 2 + 4 * b1 * b2 * ((w2 ** 2 + w1 ** 2) / 2 + 2 * bm ** 2)
            - ((b2 - b1) / (b2 + b1) * half_dw2 + 2 * bm ** 2) ** 2)


def _first_zero_above(x: np.ndarray, y: np.ndarray, deg: int) -> float | None:
    """A polynomial of degree ``deg`` through (x, y) (least squares), its first real zero above x's last."""
    if len(x) < deg + 1:
        deg = len(x) - 1
    if deg < 1:
        return None
    c = np.polyfit(x, y, deg)
    roots = [r.real for r in np.roots(c) if abs(r.imag) < 1e-9 * max(1, abs(r)) and r.real > x[-1]]
    return float(min(roots)) if roots else None


def predict_damping_trend(speeds, growth) -> float | None:
    """Flutter speed from the growth rates (1/s) at subcritical speeds: quadratic in speed."""
    return _first_zero_above(np.asarray(speeds, float), np.asarray(growth, float), 2)


def predict_margin(speeds, margins, density: float) -> float | None:
    """Flutter speed from the flutter margins F at subcritical speeds: quadratic in dynamic pressure."""
    q = 0.5 * density * np.asarray(speeds, float) ** 2
    qf = _first_zero_above(q, np.asarray(margins, float), 2)
    return None if qf is None else float(math.sqrt(2 * qf / density))


def tunnel_crossing(speeds, growth, status) -> float | None:
    """The tunnel's flutter speed: where the growth rate turns positive (or the interlock stops a
    run) between neighbouring speeds, linearly interpolated on the growth rate (a stopped run's
    as identified from its data before the stop; the bracket's top when it has none)."""
    for i in range(1, len(speeds)):
        lo_ok = status[i - 1].startswith("decaying")
        stopped = status[i].startswith("stopped by the interlock")
        if lo_ok and (status[i] == "growing" or stopped):
            g0, g1 = growth[i - 1], growth[i]
            if np.isfinite(g1) and g1 > 0 and g1 > g0:  # growing, or stopped with its growth identified before the stop
                return float(speeds[i - 1] + (speeds[i] - speeds[i - 1]) * (-g0) / (g1 - g0))
            return float(speeds[i])  # stopped with no fit: the bracket's top
    return None


# ---- the test
@dataclass
class SpeedResult:
    speed: float
    frequency_hz: float
    damping_ratio: float
    growth_rate: float
    status: str
    run_status: str
    partner: complex | None
    predicted: complex
    predicted_partner: complex | None = None
    friction_n: float | None = None  # the bearings' Coulomb force's size identified on the watched decay (N)
    files: list[Path] = field(default_factory=list)


@dataclass
class WindTunnelTest:
    config: int
    controller: str
    watched: pk.Crossing
    predicted: dict[str, pk.Crossing | None]
    results: list[SpeedResult]
    flutter: dict[str, float | None]
    files: list[Path]
    model: tunnel.TunnelModel


def root_at(tm: tunnel.TunnelModel, density: float, speed: float, sweep: pk.Sweep, mode: int) -> complex:
    """The p-method's root of ``mode`` at ``speed``, continued from the sweep's nearest speed."""
    s = int(np.argmin(np.abs(sweep.speeds - speed)))
    lam = np.linalg.eigvals(tm.rfa.state_matrix(tm.basis, density, speed))
    lam = lam[lam.imag >= 0]
    return complex(lam[int(np.argmin(np.abs(lam - sweep.p[s, mode])))])


def flutter_interlock(burst_s: float, p_pre: complex, rate_hz: float = 500.0, floor_m: np.ndarray | None = None):
    """The rig's interlock with the flutter test's stop on a growing free response: the watched
    root's growth rate identified on-line (``identify_decay``, the same ERA as the speed's
    result) on the free decay from 1 s after the burst (``burst_s``), the identification's start,
    first after ``ONLINE_FIRST_PERIODS`` periods of the pre-test root ``p_pre`` (1/s), then every
    period; stopped at ``ONLINE_CONFIRM`` positive estimates in a row. With a law's noise floor
    ``floor_m`` (4,) m RMS the estimate is the envelope's instead (``law_on.online_growth``, the
    run's own verdict), counted under ``estimate_counts``' rules."""
    from rig import experiment

    period = 2 * np.pi / abs(p_pre.imag)
    period_n = max(1, int(round(period * rate_hz)))

    def estimate(encoders: np.ndarray) -> float | None:
        if floor_m is not None:
            return law_on.online_growth(encoders, period_n, floor_m)
        ident = identify_decay(encoders, rate_hz, 0, p_pre)
        return None if ident is None else ident.growth_rate

    return experiment.Interlock(growth=experiment.GrowingResponse(burst_s + 1.0, period, ONLINE_FIRST_PERIODS * period, estimate,
                                                                  ONLINE_CONFIRM))


def emulated_rig(em: emulation.EmulationModel, article, speed: float, density: float, volts: np.ndarray, interlock=None,
                 force_lookup: str = "deadzone-inverse", **options):
    """(emulator, rig) of the dry wind tunnel at ``speed``: the ``Emulator`` (``options``: match,
    state, apply) told the gust excitation's force (through the rig's calibration curves), and
    the rig with the emulator as its physics hook where it needs the simulation (the breakdown's
    true-state and ideal-force variants; the hardware path reads and writes nothing there)."""
    from rig import experiment

    plain = experiment.Rig(article)
    emu = emulation.Emulator(em, float(speed), density, excitation_n=emulation.actuator_forces(plain.actuator_calibration, volts),
                             delay_substeps=plain.delay_substeps, substeps=plain.substeps, delay_fraction=plain.delay_fraction, **options)
    hook = emulation.as_hook(emu) if (emu.state, emu.apply_mode) != ("estimate", "stingers") else None
    return emu, experiment.Rig(article, physics_hook=hook, interlock=interlock, force_lookup=force_lookup)


def _partner_mode(sweep: pk.Sweep, watched: pk.Crossing) -> int | None:
    """The flutter margin's partner: of the other modes within a factor 2 of the flutter
    frequency at the flutter speed, the one whose damping ratio the air raises most between the
    sweep's first speed and the flutter speed (the root that takes the damping the watched one
    loses); None if there is none."""
    s = int(np.argmin(np.abs(sweep.speeds - watched.speed)))
    f, z = sweep.frequency_hz[s], sweep.damping_ratio
    cand = [j for j in range(len(sweep.names)) if j != watched.mode and 0.5 * watched.frequency_hz <= f[j] <= 2 * watched.frequency_hz]
    if not cand:
        return None
    return max(cand, key=lambda j: z[s, j] - z[0, j])


def antisymmetric(name: str) -> bool:
    return "asym" in name or any(k in name for k in ("_roll", "_yaw", "_y"))


def _fmt(x) -> str:
    return "" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.6g}"


def run_wind_tunnel(config: int, speeds, out: Path, *, mode: str = "truth", controller: str = "none", density: float | None = None,
                    mach: float | None = None, decay_s: float = DECAY_S, seed: int = 1, record=None,
                    parameters=None, configurations=None, progress=None, match: str = "suspension",
                    hold: str | None = None, force_lookup: str | None = None) -> WindTunnelTest:
    """The flutter test of configuration ``config`` at ``speeds`` (m/s, increasing); files under ``out``.

    ``record(article, run, path, name=..., overlay=...)``: writes a speed's Rerun recording (such as
    ``rig.report.live.record_run``); None writes none. ``mode``: ``truth`` (the box forces in the
    physics, ``tunnel``) or ``emulated`` (the dry wind tunnel: the four stingers driven by
    ``emulation.Emulator`` from the accelerometers, its reduction matching the ``match`` modes).
    ``hold``: the truth's load hold in time (``tunnel.HOLDS``; default ``[aero] load_hold``).
    ``force_lookup``: how the commands in N become volts (``rig.experiment.FORCE_LOOKUPS``);
    default ``law_force_lookup(controller, mode)``."""
    from rig import experiment
    from rig.experiment import signals
    from rig.experiment.h5 import write_run
    from rig.model import params as pm

    if mode not in MODES:
        raise WindTunnelInputError(f"--mode {mode!r}: expected one of {', '.join(MODES)}")
    if config not in range(7):
        raise WindTunnelInputError(f"--config {config!r}: expected 0-6")
    if not (math.isfinite(decay_s) and decay_s > 0):
        raise WindTunnelInputError(f"decay time {decay_s!r} s: must be positive")
    prm = pm.load(parameters) if parameters else pm.load()
    aero = ironbird.aero_parameters(prm.source)
    density = aero["density"] if density is None else density
    mach = aero["mach"] if mach is None else mach
    check_inputs(speeds, density, mach)
    speeds = np.asarray(speeds, dtype=float)
    fixed = None if controller in suppression.NAMES else experiment.load_controller(controller)
    if fixed is not None:
        experiment.check_controller(fixed)
    if match not in emulation.MATCH:
        raise WindTunnelInputError(f"--match {match!r}: expected one of {', '.join(emulation.MATCH)}")
    hold = aero["load_hold"] if hold is None else hold
    if hold not in tunnel.HOLDS:
        raise WindTunnelInputError(f"--hold {hold!r}: expected one of {', '.join(tunnel.HOLDS)}")
    ctrl_name = controller if controller in suppression.NAMES else (getattr(fixed, "name", "none") if fixed is not None else "none")
    lookup = law_force_lookup(controller, mode) if force_lookup is None else force_lookup
    if lookup not in experiment.FORCE_LOOKUPS:
        raise WindTunnelInputError(f"force lookup {lookup!r}: expected one of {', '.join(experiment.FORCE_LOOKUPS)}")

    grid_speeds = np.linspace(aero["speed_min"], max(aero["speed_max"], speeds[-1] * 1.05), int(aero["speed_count"]))
    setup = ironbird.FlutterSetup(prm, aero, mach, density, grid_speeds, configurations)
    import rig

    article = rig.build_article(prm, setup.configuration(config))
    tm = tunnel.build(setup, config, article)
    p_rfa = rfas.p_sweep(tm.basis, tm.rfa, density, grid_speeds)
    p_k = pk.pk_sweep(tm.basis, ironbird.gafs.generalized_forces(
        setup.grid, ironbird.spline.box_motion(article.model, article.qpos_eq, setup.grid, tm.basis.shapes),
        mach, setup.b_ref, setup.reduced_k, setup.qjj), density, grid_speeds)
    watched = p_rfa.first
    if watched is None or watched.kind != "flutter":
        raise WindTunnelInputError(f"configuration {config}: the p-method finds no oscillatory instability up to {grid_speeds[-1]:.4g} m/s")
    predicted = {"p-rfa": watched, "p-k": p_k.first, "p-rfa wing": next((c for c in p_rfa.crossings if not c.name.startswith("suspension")
                                                                          and c.kind == "flutter"), None)}
    partner = _partner_mode(p_rfa, watched)
    partner_name = None if partner is None else p_rfa.names[partner]
    em = emulation.build(tm, article) if mode == "emulated" or controller in suppression.NAMES or fixed is not None else None
    design = (lambda U: fixed) if controller not in suppression.NAMES else robust_suppression.schedule(
        controller, em, em if config == 0 or controller == "FS-LQG" else _nominal_model(setup), density, setup.params,
        setup.configs, parameters, configurations)
    laws = [design(U) for U in speeds]  # a law that cannot be designed at some speed refuses the test before any run
    calibration = experiment.Rig(article).actuator_calibration if any(law is not None for law in laws) else None
    out = Path(out)
    results, files = [], []
    burst_em = None
    for U, law in zip(speeds, laws):
        p_pre = root_at(tm, density, U, p_rfa, watched.mode)
        p_part = None if partner is None else root_at(tm, density, U, p_rfa, partner)
        f_burst = abs(p_pre.imag) / (2 * np.pi)
        burst_s = BURST_CYCLES / f_burst
        # The margin's partner gets its own burst and free-decay window first, in the open loop at
        # subcritical speeds only (where the margin is computed): other runs are excited as before.
        block = partner_block(p_part, p_pre) if (p_part is not None and law is None
                                                 and U <= SUBCRITICAL_FRACTION * watched.speed * (1 + SPEED_ROUNDING)) else None
        t0 = 0.0 if block is None else block[2]
        n = int(round((t0 + burst_s + decay_s) * 500))
        volts = np.zeros((n, 2))
        if block is not None:
            pb = signals.sine_dwell(block[0], 1.0, frequency_hz=abs(p_part.imag) / (2 * np.pi))
            if antisymmetric(partner_name):
                pb[:, 1] *= -1
            volts[:len(pb)] = pb
        floor = None if law is None else suppression.noise_floor(em, float(U), density, law)
        # A law-on run's burst is sized to the law's predicted floor within the stroke (law_on.burst_volts).
        amp, sizing = BURST_V, {}
        if floor is not None:
            amp, sizing = law_on.burst_volts(calibration, law_on.burst_response(
                em, float(U), density, law, f_burst, burst_s, antisymmetric(watched.name)), floor)
        b = signals.sine_dwell(burst_s, 1.0, frequency_hz=f_burst)
        if antisymmetric(watched.name):
            b[:, 1] *= -1
        i0 = int(round(t0 * 500))
        watched_unit = np.zeros((n, 2))
        watched_unit[i0:i0 + len(b)] = b
        # The margin's runs in the truth excite as far above the bearing friction as the rig allows
        # (rig.aero.burst_level); the dry tunnel's stingers also carry the emulated air load, which
        # that rule does not budget for, so its runs keep BURST_V, as do all others.
        levels = None
        if block is not None and mode == "truth":
            burst_em = burst_em if burst_em is not None else (em if em is not None else emulation.build(tm, article))
            levels = _margin_burst_levels(burst_em, U, density, volts, watched_unit, article)
        v_part, v_watch = (BURST_V, amp) if levels is None else levels[:2]
        volts = v_part * volts + v_watch * watched_unit
        others = [] if block is None else window_roots(np.linalg.eigvals(tm.rfa.state_matrix(tm.basis, density, U)), 500.0,
                                                       p_part, p_pre)
        ctrl = law
        p_watch = p_pre if law is None else closed_loop_root(em, float(U), density, law, p_pre)
        limits = flutter_interlock(t0 + burst_s, p_watch, floor_m=floor)
        if mode == "truth":
            hook = tunnel.WindTunnel(tm, float(U), density, hold=hold, record_segments=record is not None)
            rig_ = experiment.Rig(article, physics_hook=hook, interlock=limits, force_lookup=lookup)
        else:
            hook = None
            emu, rig_ = emulated_rig(em, article, float(U), density, volts, interlock=limits, match=match, force_lookup=lookup)
            ctrl = emu if ctrl is None else suppression.Superposed(emu, ctrl)
        name = f"cfg{config}_{mode}_{ctrl_name}_" + f"{U:.4g}".replace(".", "p") + "ms"
        meta = {"excitation": "sine-burst", "amplitude_v": v_watch, "burst_frequency_hz": f_burst, "burst_s": burst_s, **sizing,
                "duration_s": n / 500, "airspeed_m_s": float(U), "airspeed_unit": "m/s", "density_kg_m3": density, "mach": mach,
                "wind_tunnel_mode": mode, "run_name": name, **({"aero_load_hold": hold} if mode == "truth" else {}),
                "encoder_noise_floor_m": None if floor is None else [float(x) for x in floor],
                "watched_root_1_s": [float(p_watch.real), float(p_watch.imag)], "watched_burst_start_s": t0,
                **({} if p_part is None else {"partner_root_1_s": [float(p_part.real), float(p_part.imag)]}),
                **({} if levels is None else {"partner_amplitude_v": v_part, "predicted_peak_armature_excursion_m": levels[2],
                                              "predicted_peak_acceleration_g": levels[3]}),
                **({} if block is None else {"partner_burst_s": block[0], "partner_window_s": [block[0], block[2]],
                                             "partner_window_roots_1_s": [[float(p.real), float(p.imag)] for p in others]})}
        run = rig_.run(volts, ctrl, n / 500, seed=seed, metadata=meta)
        tare = run.tare["encoder_m"].data
        enc = run["encoder_m"] - tare.mean(axis=0) if len(tare) else run["encoder_m"]
        start = int(round((t0 + burst_s + 1.0) * 500))
        ident = identify_decay(enc, run.sample_rate_hz, start, p_watch, p_partner=p_part)
        if ident is None:  # a short record (stopped early): from mid-burst
            ident = identify_decay(enc, run.sample_rate_hz, int(round((t0 + burst_s / 2) * 500)), p_watch, p_partner=p_part)
        excursions, friction_n = None, None
        if ident is not None and block is not None and mode == "truth":
            burst_em = burst_em if burst_em is not None else (em if em is not None else emulation.build(tm, article))
            excursions = burst_level.Predictor(burst_em, float(U), density, stingers=range(len(suppression.STINGERS))).excursions
            ident, friction_n = friction_aware(ident, enc, run.sample_rate_hz, start, excursions, p_watch, p_part, others)
        if ident is not None and block is not None:
            ident = replace(ident, partner=identify_partner(enc, run.sample_rate_hz, block, p_part, ident.pole, others, excursions, friction_n))
        fell = False
        if floor is not None:
            burst_end, period_n = int(round((t0 + burst_s) * 500)), int(round(2 * np.pi / abs(p_watch.imag) * 500))
            g = None if ident is None else envelope_growth(enc, burst_end, period_n, floor)
            ident = None if g is None else replace(ident, growth_rate=g, damping_ratio=-g / abs(ident.pole))
            fell = ident is None and fell_to_floor(enc, burst_end, period_n, floor)
        if not run.ok:
            status = "stopped by the interlock" + (" (growing response)" if "growing response" in run.status else "")
        elif ident is None:
            status = "not identified" if floor is None else FELL_TO_FLOOR if fell else AT_FLOOR
        else:
            status = "decaying" if ident.growth_rate < 0 else "growing"
        res = SpeedResult(float(U), *(np.nan,) * 3, status, run.status, None, p_pre) if ident is None else \
            SpeedResult(float(U), ident.frequency_hz, ident.damping_ratio, ident.growth_rate, status, run.status, ident.partner, p_pre)
        res.predicted_partner, res.friction_n = p_part, friction_n
        h5 = write_run(out / f"{name}.h5", run, extra={"airspeed_m_s": float(U), "airspeed_unit": "m/s",
                                                       "density_kg_m3": float(density)},
                       datasets=_aero_datasets(hook) if hook is not None else _emulation_datasets(getattr(ctrl, "emulator", ctrl)))
        res.files.append(h5)
        if record is not None:
            res.files.append(record(article, run, out / f"{name}.rrd", name=f"ironbird_{name}",
                                    overlay=_aero_overlay(tm, hook, U) if hook is not None else None))
        results.append(res)
        files += res.files
        if progress:
            progress(res)

    flutter = _predictions(results, watched.speed, density)
    rows = [(config, mode, ctrl_name, _fmt(r.speed), _fmt(r.frequency_hz), _fmt(r.damping_ratio), _fmt(r.growth_rate), r.status)
            for r in results]
    files.append(write_csv(out / "wind_tunnel.csv", WIND_TUNNEL_HEADER, rows))
    frows = [(config, mode, ctrl_name, _fmt(v), method) for method, v in flutter.items()]
    files.append(write_csv(out / "flutter_test.csv", FLUTTER_TEST_HEADER, frows))
    return WindTunnelTest(config, ctrl_name, watched, predicted, results, flutter, files, tm)


def _margin_burst_levels(em: emulation.EmulationModel, speed: float, density: float, partner_unit: np.ndarray,
                         watched_unit: np.ndarray, article) -> tuple[float, float, float, float]:
    """The margin run's burst amplitudes (``rig.aero.burst_level``): the partner's burst (unit
    drive ``partner_unit``, (n, 2) V) at the largest level the rule allows alone, then the watched
    root's (``watched_unit``) at the largest the whole run then allows. Returns (partner V,
    watched V, predicted peak armature excursion m, predicted peak acceleration g)."""
    pred = burst_level.Predictor(em, float(speed), density)
    half = article.params["stinger"]["stroke"] / 2
    v_part = burst_level.largest_amplitude(pred, np.zeros_like(partner_unit), partner_unit, half)[0]
    v_watch, z, a = burst_level.largest_amplitude(pred, v_part * partner_unit, watched_unit, half)
    return v_part, v_watch, z, a


def _nominal_model(setup: ironbird.FlutterSetup) -> emulation.EmulationModel:
    """Configuration 0's emulation model (the nominal design model of ``FS-LQG-nominal``)."""
    import rig

    article = rig.build_article(setup.params, setup.configuration(0))
    return emulation.build(tunnel.build(setup, 0, article), article)


def _predictions(results: list[SpeedResult], v_pre: float, density: float) -> dict[str, float | None]:
    sub = [r for r in results if r.status == "decaying" and r.speed <= SUBCRITICAL_FRACTION * v_pre * (1 + SPEED_ROUNDING)]
    speeds = [r.speed for r in sub]
    out = {"pre-test p-method (rfa)": v_pre,
           "tunnel: growth-rate zero crossing": tunnel_crossing([r.speed for r in results], [r.growth_rate for r in results],
                                                                [r.status for r in results]),
           "damping trend (quadratic, subcritical)": predict_damping_trend(speeds, [r.growth_rate for r in sub]) if len(sub) >= 2 else None}
    pairs = [(r.speed, zimmerman_weissenburger(complex(r.growth_rate, 2 * np.pi * r.frequency_hz), r.partner)) for r in sub if r.partner is not None]
    out["flutter margin (Zimmerman-Weissenburger, subcritical)"] = (
        predict_margin([s for s, _ in pairs], [f for _, f in pairs], density) if len(pairs) >= 3 else None)
    # The same margin on the pre-test model's own roots at the same speeds: the method's error
    # apart from the identification's.
    model = [(r.speed, zimmerman_weissenburger(r.predicted, r.predicted_partner)) for r in results
             if r.predicted_partner is not None and r.speed <= SUBCRITICAL_FRACTION * v_pre * (1 + SPEED_ROUNDING)]
    out["flutter margin on the pre-test roots (same speeds)"] = (
        predict_margin([s for s, _ in model], [f for _, f in model], density) if len(model) >= 3 else None)
    return out


def _aero_datasets(hook: tunnel.WindTunnel) -> dict:
    """The per-segment aero load, for ``write_run``'s ``datasets``."""
    loads = hook.segment_array()
    if not len(loads):
        return {}
    return {"aero/segment_force_n": (loads, {
        "unit": "N", "sample_rate_hz": 500.0, "columns": ",".join(hook.tm.segment_bodies),
        "description": "air load on each body carrying boxes (world frame), per DAQ sample from the tare's start"})}


def _emulation_datasets(emu: emulation.Emulator) -> dict:
    """The emulator's four force commands (N, per experiment sample), for ``write_run``."""
    c = np.array(emu.commands) if emu.commands else np.zeros((0, 4))
    return {"emulation/stinger_force_command_n": (c, {
        "unit": "N", "sample_rate_hz": 500.0, "columns": "gust_left,aileron_left,gust_right,aileron_right",
        "description": f"the dry wind tunnel's least-squares stinger forces ({emu.name}), before the calibration lookup"})}


def _aero_overlay(tm: tunnel.TunnelModel, hook: tunnel.WindTunnel, speed: float):
    """A ``record_run`` overlay: the airspeed as a scalar and the air load per segment as arrows."""
    loads = hook.segment_array()
    n_tare = None

    def overlay(rec, root: str, timeline: str, run) -> None:
        import rerun as rr

        nonlocal n_tare
        n_tare = len(loads) - run.n if len(loads) >= run.n else 0
        t = run["time"]
        if not run.n:
            return
        rec.log(f"{root}/aero/airspeed", rr.SeriesLines(names=["airspeed (m/s)"]), static=True)
        rr.send_columns(f"{root}/aero/airspeed", indexes=[rr.TimeColumn(timeline, duration=t)],
                        columns=rr.Scalars.columns(scalars=np.full(run.n, speed)), recording=rec)
        k = np.arange(0, run.n, 25)
        vec = loads[n_tare + k] * 0.02  # 2 cm per N
        origins = np.broadcast_to(tm.segment_points, vec.shape)
        rr.send_columns(f"{root}/aero/segment_loads", indexes=[rr.TimeColumn(timeline, duration=t[k])],
                        columns=rr.Arrows3D.columns(origins=origins.reshape(-1, 3), vectors=vec.reshape(-1, 3)).partition(
                            [len(tm.segment_bodies)] * len(k)), recording=rec)
        rec.log(f"{root}/aero/segment_loads", rr.Arrows3D.from_fields(colors=[[30, 144, 255]], radii=[0.003]), static=True)

    return overlay if len(loads) else None
