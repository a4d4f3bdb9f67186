"""Model updating: fit structural parameters and sandbag placements to Table A.

Two stages, as a test engineer updates an FE model:
1. the bare article (configuration 0): sheet dimensions, fuselage stiffness and ballast,
   within physically plausible bounds, so the six elastic frequencies match the measured ones;
2. each sandbag configuration: the bags' masses and positions (on the wing surface, a few
   pounds each) so its six frequencies match, with the structure held fixed.
Residuals are relative frequency errors of the classified table modes (by shape, so a fit
that swaps two modes is penalised, not rewarded).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.optimize

from rig.model import linear, modal
from rig.model.article import build_spec
from rig.model.build import add_selective_armature, check_step_stability, set_rest_lengths
from rig.model.configurations import Configuration, ConfigurationError, Sandbag, chord_at, describe_sandbags, validate
from rig.model.params import ParameterError, Parameters
from rig.model.reference import MODE_NAMES, measured_frequencies_hz

# (section, key, lower, upper): what the structure calibration may move, and how far.
STRUCTURE_FREE = (
    ("wing", "semi_span", 0.55, 0.85),
    ("wing", "root_chord", 0.30, 0.78),
    ("wing", "tip_chord", 0.15, 0.60),
    ("wing", "root_thickness", 0.0015, 0.0060),
    ("wing", "tip_thickness", 0.0010, 0.0060),
    ("wing", "tip_pod_mass", 0.0, 2.0),
    ("wing", "edge_flange", 0.0, 0.04),
    ("fuselage", "width", 0.04, 0.16),
    ("fuselage", "height", 0.02, 0.14),
    ("fuselage", "wall_thickness", 0.0010, 0.0040),
    ("fuselage", "centre_width", 0.30, 1.10),
    ("fuselage", "forward_length", 0.35, 0.90),
    ("fuselage", "aft_length", 0.50, 1.10),
    ("fuselage", "forward_bending_stiffness_factor", 0.3, 1.0),
    ("fuselage", "aft_bending_stiffness_factor", 0.3, 1.0),
    ("fuselage", "torsion_stiffness_factor", 0.3, 1.0),
    ("fuselage", "nose_ballast", 0.0, 8.0),
    ("fuselage", "centre_ballast", 0.0, 30.0),
    ("fuselage", "centre_ballast_offset", 0.03, 0.52),
    ("fuselage", "nose_ballast_offset", 0.02, 0.25),
    ("tail", "ballast", 0.0, 8.0),
    ("tail", "ballast_offset", 0.02, 0.27),
    ("fuselage", "wing_mount_heave_stiffness", 2.0e5, 2.0e7),
    ("fuselage", "wing_mount_pitch_stiffness", 3.0e3, 3.0e5),
    ("fuselage", "centre_ballast_x", -0.30, 0.30),
)
# Stiffnesses spanning decades are searched on a log scale (frequency goes as sqrt(k)).
LOG_SCALED = {("fuselage", "wing_mount_heave_stiffness"), ("fuselage", "wing_mount_pitch_stiffness")}
BAG_MASS = (0.45, 2.5)  # kg, 1 to 5.5 lb


VISIBLE_LIMIT_HZ = 32.0  # no other wing mode may show at the tips below this (the 2-29 Hz table band)


# A test engineer hangs the article with the springs loaded alike: the weight's centre within
# the middle quarter of the legs' fore-aft spacing (spring loads no worse than 62/38 %).
HANG_LIMIT = 0.25


def _survey_and_hang(params: Parameters, config: Configuration, wing_segments: int | None = None,
                     stepped: bool = True) -> tuple[modal.Modes, float]:
    """The modes and the weight's fore-aft offset from the legs' centre as a fraction of leg_x."""
    spec, _, _ = build_spec(params, config, wing_segments)
    cg = set_rest_lengths(spec, params)
    model = spec.compile()
    q = linear.equilibrium(model, np.zeros(model.nq))
    if stepped and params["simulation"]["mass_scaling"]:
        # as the builder: the rig steps the mass-scaled article (armature carries no weight, so
        # the equilibrium stands); a convergence study, never stepped, needs none
        model = add_selective_armature(spec, model, q)
    modes = modal.normal_modes(model, q)
    if stepped:  # a trial the rig could not step is no fit (a convergence study need not step)
        check_step_stability(modes, model.opt.timestep)
    return modes, float(abs(cg[0]) / params["suspension"]["leg_x"])


def _survey(params: Parameters, config: Configuration, wing_segments: int | None = None, stepped: bool = True) -> modal.Modes:
    return _survey_and_hang(params, config, wing_segments, stepped)[0]


def table_frequencies(params: Parameters, config: Configuration, wing_segments: int | None = None,
                      stepped: bool = True) -> np.ndarray:
    """The six table-mode frequencies (Hz) of the undamped, settled article (no re-alignment).

    ``stepped=False`` skips the step-stability check (a finer discretisation studied only for
    convergence, never simulated).
    """
    modes = _survey(params, config, wing_segments, stepped)
    return np.array([modes.frequencies_hz[modes.table[n]] for n in MODE_NAMES])


def extra_visible_modes(modes: modal.Modes) -> list[tuple[float, float]]:
    """(frequency Hz, visibility) of non-table modes below VISIBLE_LIMIT_HZ, visibility being
    the tip-displacement norm relative to the weakest table mode's (mass-normalised shapes)."""
    table = {float(modes.frequencies_hz[i]) for i in modes.table.values()}
    weakest = min(np.linalg.norm(m.tip_displacement) for m in modes.described if m.frequency_hz in table)
    return [(m.frequency_hz, float(np.linalg.norm(m.tip_displacement) / weakest)) for m in modes.described
            if m.frequency_hz not in table and m.frequency_hz < VISIBLE_LIMIT_HZ]


N_PENALTIES = 2  # the entries _fit_residual appends to the frequency errors


def _fit_residual(params: Parameters, config: Configuration, target: np.ndarray) -> np.ndarray:
    """Relative frequency errors (len(target)), plus N_PENALTIES smooth penalties for other modes that the tip
    accelerometers would see inside the table band (they would crowd the identification) and
    for a hang that loads the springs unevenly (beyond HANG_LIMIT)."""
    modes, hang = _survey_and_hang(params, config)
    f = np.array([modes.frequencies_hz[modes.table[n]] for n in MODE_NAMES])
    penalty = sum(max(0.0, vis - 0.3) * (1.0 - fx / VISIBLE_LIMIT_HZ) for fx, vis in extra_visible_modes(modes))
    return np.append(f / target - 1.0, [0.5 * penalty, max(0.0, hang - HANG_LIMIT)])


@dataclass
class FitResult:
    frequencies_hz: np.ndarray
    errors_pct: np.ndarray
    evaluations: int


def _residual(fn, target: np.ndarray):
    """Wrap a _fit_residual so trial points the model cannot take (unclassifiable, off-wing) score badly."""
    def wrapped(x):
        try:
            return fn(x)
        except (modal.ClassificationError, linear.EquilibriumError, ParameterError, ConfigurationError, ValueError):
            return np.full(len(target) + N_PENALTIES, 1.0)
    return wrapped


def _structure_bounds() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lower and upper bounds of STRUCTURE_FREE in search units (log10 for LOG_SCALED) and the log mask."""
    log = np.array([(s, k) in LOG_SCALED for s, k, _, _ in STRUCTURE_FREE])
    lo, hi = (np.array([b[i] for b in STRUCTURE_FREE], dtype=float) for i in (2, 3))
    lo[log], hi[log] = np.log10(lo[log]), np.log10(hi[log])
    return lo, hi, log


def _structure_unit(x: np.ndarray) -> np.ndarray:
    """Parameter values -> unit variables in [1, 2] (clipped to the bounds)."""
    lo, hi, log = _structure_bounds()
    x = np.array(x, dtype=float)
    x[log] = np.log10(np.maximum(x[log], 10.0 ** lo[log]))
    return 1.0 + (np.clip(x, lo, hi) - lo) / (hi - lo)


def _structure_params(u: np.ndarray, params: Parameters) -> Parameters:
    """Unit variables in [1, 2] (relative finite-difference steps never vanish) -> parameters."""
    lo, hi, log = _structure_bounds()
    x = lo + (hi - lo) * (np.asarray(u) - 1.0)
    x = np.where(log, 10.0 ** x, x)
    values = {(s, k): v for (s, k, _, _), v in zip(STRUCTURE_FREE, x)}
    box = values[("fuselage", "centre_width")]
    values[("fuselage", "centre_ballast_offset")] = min(values[("fuselage", "centre_ballast_offset")], box / 2 - 0.03)
    values[("wing", "tip_chord")] = min(values[("wing", "tip_chord")], values[("wing", "root_chord")])
    return params.replace(values)


def _structure_cost(u: np.ndarray, params: Parameters, target: np.ndarray) -> float:
    try:
        r = _fit_residual(_structure_params(u, params), Configuration(0, "nominal"), target)
    except (modal.ClassificationError, linear.EquilibriumError, ParameterError, ConfigurationError, ValueError):
        return 10.0
    return float(r @ r)


def calibrate_structure(params: Parameters, max_nfev: int = 200, verbose: int = 0, x0: np.ndarray | None = None,
                        global_iterations: int = 0, workers: int = 1, seed: int = 0) -> tuple[Parameters, FitResult]:
    """Fit STRUCTURE_FREE to the nominal Table A column.

    With ``global_iterations`` > 0 a seeded differential evolution (scipy, ``workers``
    processes) searches the whole box first: the residual has walls where a trial model's
    modes change order or type, which stall a gradient method started far away. A bounded
    least-squares run then polishes the best point.
    """
    target = measured_frequencies_hz(0)
    u0 = _structure_unit(np.array([params[s][k] for s, k, _, _ in STRUCTURE_FREE] if x0 is None else x0, dtype=float))
    nominal = Configuration(0, "nominal")
    nfev = 0
    if global_iterations > 0:
        de = scipy.optimize.differential_evolution(
            _structure_cost, [(1.0, 2.0)] * len(u0), args=(params, target), x0=u0, seed=seed,
            maxiter=global_iterations, popsize=8, tol=1e-8, polish=False, workers=workers,
            updating="deferred" if workers != 1 else "immediate", disp=bool(verbose))
        u0, nfev = de.x, de.nfev
    fn = _residual(lambda u: _fit_residual(_structure_params(u, params), nominal, target), target)
    res = scipy.optimize.least_squares(fn, u0, bounds=(1, 2), diff_step=3e-3,
                                       xtol=1e-12, ftol=1e-12, max_nfev=max_nfev, verbose=verbose)
    fitted = _structure_params(res.x, params)
    f = table_frequencies(fitted, nominal)
    return fitted, FitResult(f, 100 * (f / target - 1), nfev + res.nfev)


def _bags_from(u: np.ndarray, params: Parameters, wings: tuple[str, ...]) -> tuple[Sandbag, ...]:
    """Unit-box variables (span, chord, mass per bag) -> sandbags kept on the wing surface."""
    semi = params["wing"]["semi_span"]
    bags = []
    for i, wing in enumerate(wings):
        us, uc, um = u[3 * i: 3 * i + 3]
        mass = BAG_MASS[0] + (BAG_MASS[1] - BAG_MASS[0]) * um
        half = Sandbag(wing, 0.0, 0.5, mass).footprint / 2 + 1e-4
        span = half + (semi - 2 * half) * us
        c = chord_at(params, span)
        chord = half / c + (1 - 2 * half / c) * uc
        bags.append(Sandbag(wing, float(span), float(chord), float(mass)))
    return tuple(bags)


def _unit_from(bags: tuple[Sandbag, ...], params: Parameters) -> np.ndarray:
    semi = params["wing"]["semi_span"]
    u = []
    for b in bags:
        half = b.footprint / 2 + 1e-4
        c = chord_at(params, b.span)
        u += [(b.span - half) / (semi - 2 * half), (b.chord_fraction - half / c) / (1 - 2 * half / c),
              (b.mass - BAG_MASS[0]) / (BAG_MASS[1] - BAG_MASS[0])]
    return np.clip(u, 0, 1)


def calibrate_configuration(params: Parameters, config: Configuration, max_nfev: int = 60,
                            global_iterations: int = 25, seed: int = 0, verbose: int = 0) -> tuple[Configuration, FitResult]:
    """Fit the bags' (span, chord fraction, mass) of ``config`` to its Table A column.

    A seeded differential evolution over the unit box (started with the current placement in
    its population) and a bounded least-squares polish, keeping the better: the residual has
    walls where two modes trade labels, on which a gradient method started elsewhere stops
    after a few steps (multi-start least squares left configurations 1, 4, 5 and 6 at 5-12 %).
    """
    target = measured_frequencies_hz(config.id)
    wings = tuple(b.wing for b in config.sandbags)
    fn = _residual(lambda u: _fit_residual(params, replace(config, sandbags=_bags_from(u, params, wings)), target), target)
    u0 = _unit_from(config.sandbags, params)
    de = scipy.optimize.differential_evolution(lambda u: float(np.sum(fn(u) ** 2)), [(0.0, 1.0)] * len(u0), x0=u0, seed=seed,
                                               maxiter=global_iterations, popsize=10, tol=1e-10, polish=False, disp=bool(verbose))
    res = scipy.optimize.least_squares(fn, de.x, bounds=(0, 1), diff_step=1e-3, max_nfev=max_nfev, verbose=verbose)
    u = res.x if 2 * res.cost < de.fun else de.x
    bags = _bags_from(u, params, wings)
    fitted = replace(config, sandbags=bags, description=describe_sandbags(bags))
    validate(fitted, params)
    f = table_frequencies(params, fitted)
    return fitted, FitResult(f, 100 * (f / target - 1), de.nfev + res.nfev)


def calibrate_configuration_task(payload: tuple) -> tuple[Configuration, FitResult]:
    """``calibrate_configuration(*payload)``: one executor task (``rig.campaign.executor.Executor.run``)."""
    return calibrate_configuration(*payload)
