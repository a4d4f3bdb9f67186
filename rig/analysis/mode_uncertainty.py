"""The modal uncertainty of the rig-model delta family: U for every elastic mode below the sensor band,
and for the flutter margin the suspension's pendulum modes.

The thesis measured U only for the six table modes (Callahan 2019, section 6: an ordinary least
squares of each mode's frequency against the sandbags' added-mass moment tau, with
delta = tau / tau_max). The sandbags shift the other modes too, by what their shapes carry at the
bags. The rule (``models/ironbird/parameters.toml``, ``[uncertainty]``, with its status and
source): each elastic out-of-table mode of the nominal article below ``out_of_table_max_hz``
takes the thesis's own definition of U, fitted to the twin's modal survey of the seven
configurations (the same moments and normalisation, ``rig.analysis.lft.uncertainty_coefficients``),
each mode followed from configuration 0 by its mass-weighted MAC. The table modes keep the
measured U. ``rig_U`` (the control loops' family: ``ironbird robustness``, the rig check, the
Monte Carlo) leaves the suspension modes and the modes above the band as they are.

The flutter margin (``[uncertainty] flutter_margin_U``): ``"thesis"`` (the measured U on the six
table modes only), ``"twin"`` (those, and the same definition fitted on the twin's survey to
the six suspension modes below ``RIGID_BODY_LIMIT_HZ``, which the flutter analysis retains; the
bags' added mass and moment move these pendulum modes) or ``"bags"`` (not a U: the bags' mass,
damping and stiffness matrices on the nominal flutter modes fitted by the same rule,
``rig.aero.bag_flutter``). Its suspension modes are named as the
flutter analysis names them (``suspension_<dof>``, ``rig.model.modal.suspension_name``).

Mode names are those of ``rig.analysis.modal_model.rig_model`` (``mode_<i>``: the nominal
article's i-th mode in ascending frequency) for ``rig_U``.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.optimize

from rig.analysis import lft
from rig.model.modal import RIGID_BODY_LIMIT_HZ, mac_matrix, suspension_name
from rig.model.reference import CONFIG_IDS, MODE_NAMES
from rig.paths import DEFAULT_PARAMETERS

TRACK_HZ_FACTOR = 1.5  # a configuration's candidates for a tracked mode: elastic modes up to this times the band
FLUTTER_RULES = ("thesis", "twin", "bags")
U_RULES = ("thesis", "twin")  # the rules that are a U (frequency-only); "bags" is rig.aero.bag_flutter's family
SUSPENSION_SOURCE = "twin fit (suspension)"


class UncertaintyParameterError(ValueError):
    """The parameter file's [uncertainty] table is missing or holds an unusable value."""


def _table(parameters):
    path = Path(DEFAULT_PARAMETERS if parameters is None else parameters)
    return path, tomllib.loads(path.read_text()).get("uncertainty") or {}


def uncertainty_entry(name: str, unit: str, valid, requirement: str, parameters=None) -> float:
    """``[uncertainty] name`` of the parameter file, a {{ value, unit }} table in ``unit``, with
    ``valid(value)`` true (else the error says ``requirement``)."""
    path, table = _table(parameters)
    where = f"{path}: [uncertainty] {name}"
    item = table.get(name)
    if not isinstance(item, dict) or item.get("unit") != unit:
        raise UncertaintyParameterError(f"{where}: missing, or not a {{ value = ..., unit = \"{unit}\" }} table")
    value = item.get("value")
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not valid(value):
        raise UncertaintyParameterError(f"{where}: value {value!r} must be {requirement}")
    return float(value)


def max_hz(parameters=None) -> float:
    """``[uncertainty] out_of_table_max_hz`` of the parameter file (Hz), validated."""
    return uncertainty_entry("out_of_table_max_hz", "Hz", lambda v: v > RIGID_BODY_LIMIT_HZ,
                             f"a number above the suspension's {RIGID_BODY_LIMIT_HZ} Hz", parameters)


def flutter_rule(parameters=None, key: str = "flutter_margin_U", rules=FLUTTER_RULES) -> str:
    """``[uncertainty] <key>`` of the parameter file (default the margin's ``flutter_margin_U``): one
    of ``rules``, validated (``fs_hinf_design_U``: one of ``U_RULES``)."""
    path, table = _table(parameters)
    item = table.get(key)
    value = item.get("value") if isinstance(item, dict) else None
    if value not in rules or not item.get("status") or not item.get("source"):
        raise UncertaintyParameterError(f"{path}: [uncertainty] {key}: {item!r}; need {{ value = one of "
                                        f"{rules}, status = ..., source = ... }}")
    return value


@dataclass(frozen=True)
class Surveyed:
    """One configuration's article and its normal modes (``rig.model.modal.normal_modes``)."""

    article: object
    modes: object
    moment_kg_m: float  # added-mass moment tau


def survey(parameters=None, configurations_file=None, configs=CONFIG_IDS) -> dict[int, Surveyed]:
    """{config: Surveyed} for the thesis's configurations (each built once; the rig check reuses them)."""
    from rig.model import configurations, modal, params
    from rig.model.build import build_article

    prm = params.load(parameters)
    table = configurations.load_all(prm, configurations_file)
    out = {}
    for c in configs:
        cfg = configurations.get(table, c)
        article = build_article(prm, cfg, source=str(configurations_file))
        out[c] = Surveyed(article, modal.normal_modes(article.model, article.qpos_eq), cfg.added_mass_moment(prm))
    return out


def mass_mac(A: np.ndarray, B: np.ndarray, M: np.ndarray) -> np.ndarray:
    """Mass-weighted MAC of the columns of A (rows) and B (columns): the plain MAC of L^T a, M = L L^T."""
    L = np.linalg.cholesky(M)
    return mac_matrix((L.T @ A).T, (L.T @ B).T)


def _follow(m0, rows: list[int], modes, cols: list[int]) -> np.ndarray:
    """Hz of the modes among ``cols`` of ``modes`` matched one to one to the nominal ``m0``'s ``rows``
    by mass-weighted MAC (on the nominal mass matrix; the configurations share the degrees of freedom)."""
    mac = mass_mac(m0.shapes[:, rows], modes.shapes[:, cols], m0.M)
    r, k = scipy.optimize.linear_sum_assignment(-mac)
    return np.asarray(modes.frequencies_hz)[np.asarray(cols)[k[np.argsort(r)]]]


def tracked_frequencies(surveyed: dict[int, Surveyed], band_hz: float) -> tuple[list[str], dict[int, np.ndarray]]:
    """(names, {config: Hz}) of the nominal article's elastic out-of-table modes below ``band_hz``,
    each configuration's mode assigned by MAC."""
    if 0 not in surveyed:
        raise ValueError(f"tracking the out-of-table modes needs the nominal configuration 0 (have {sorted(surveyed)})")
    m0 = surveyed[0].modes
    f0 = np.asarray(m0.frequencies_hz)
    table0 = set(m0.table.values())
    rows = [i for i in range(len(f0)) if RIGID_BODY_LIMIT_HZ < f0[i] < band_hz and i not in table0]
    freqs = {}
    for c, s in surveyed.items():
        f = np.asarray(s.modes.frequencies_hz)
        table = set(s.modes.table.values())
        cols = [j for j in range(len(f)) if RIGID_BODY_LIMIT_HZ < f[j] < TRACK_HZ_FACTOR * band_hz and j not in table]
        if len(cols) < len(rows):
            raise ValueError(f"configuration {c}: {len(cols)} out-of-table modes below {TRACK_HZ_FACTOR * band_hz:g} Hz "
                             f"to follow the nominal's {len(rows)}")
        freqs[c] = _follow(m0, rows, s.modes, cols)
    return [f"mode_{i}" for i in rows], freqs


def suspension_frequencies(surveyed: dict[int, Surveyed]) -> tuple[list[str], dict[int, np.ndarray]]:
    """(names, {config: Hz}) of the nominal article's pendulum modes (below ``RIGID_BODY_LIMIT_HZ``),
    named ``suspension_<dof>`` as the flutter analysis names them, each configuration's assigned by MAC."""
    if 0 not in surveyed:
        raise ValueError(f"tracking the suspension modes needs the nominal configuration 0 (have {sorted(surveyed)})")
    m0 = surveyed[0].modes
    rows = [i for i, f in enumerate(m0.frequencies_hz) if f < RIGID_BODY_LIMIT_HZ]
    names = [suspension_name(surveyed[0].article.model, m0.M, m0.shapes[:, i]) for i in rows]
    freqs = {}
    for c, s in surveyed.items():
        cols = [j for j, f in enumerate(s.modes.frequencies_hz) if f < RIGID_BODY_LIMIT_HZ]
        if len(cols) != len(rows):
            raise ValueError(f"configuration {c}: {len(cols)} modes below {RIGID_BODY_LIMIT_HZ} Hz against the nominal's {len(rows)}")
        freqs[c] = _follow(m0, rows, s.modes, cols)
    return names, freqs


TABLE_HEADER = ("mode", "nominal_hz", "U", "U_source", "U_twin_fit", "twin_fit_r2")


def table_rows(surveyed: dict[int, Surveyed]) -> list[tuple]:
    """TABLE_HEADER rows of the six table modes: the measured U beside the twin's fit of it."""
    moments = {c: s.moment_kg_m for c, s in surveyed.items()}
    m0 = surveyed[0].modes
    table = {c: [s.modes.frequencies_hz[s.modes.table[n]] for n in MODE_NAMES] for c, s in surveyed.items()}
    measured = lft.measured_U(MODE_NAMES)
    return [(r["name"], float(m0.frequencies_hz[m0.table[r["name"]]]), measured[r["name"]], "measured (Table A, thesis)", r["U"], r["r2"])
            for r in lft.uncertainty_coefficients(moments, table)]


def coefficient_table(surveyed: dict[int, Surveyed], band_hz: float) -> list[tuple]:
    """TABLE_HEADER rows: each mode the family perturbs, the U it takes and where from, beside the
    twin's own fit (for the table modes the check of the rule: the twin's fit against the measured U)."""
    moments = {c: s.moment_kg_m for c, s in surveyed.items()}
    m0 = surveyed[0].modes
    rows = table_rows(surveyed)
    names, freqs = tracked_frequencies(surveyed, band_hz)
    if names:
        rows += [(r["name"], float(m0.frequencies_hz[int(r["name"].split("_")[1])]), r["U"], "twin fit (out of table)", r["U"], r["r2"])
                 for r in lft.uncertainty_coefficients(moments, freqs, names=names)]
    return rows


def rig_U(surveyed: dict[int, Surveyed], band_hz: float) -> dict[str, float]:
    """The rig-model family's U: the measured U on the table modes, the twin's fitted U on the
    elastic out-of-table modes below ``band_hz`` (names as in ``modal_model.rig_model``)."""
    return {r[0]: r[2] for r in coefficient_table(surveyed, band_hz)}


def suspension_table(surveyed: dict[int, Surveyed]) -> list[tuple]:
    """TABLE_HEADER rows of the suspension modes: the thesis's definition fitted on the twin's survey."""
    moments = {c: s.moment_kg_m for c, s in surveyed.items()}
    names, freqs = suspension_frequencies(surveyed)
    return [(r["name"], float(freqs[0][k]), r["U"], SUSPENSION_SOURCE, r["U"], r["r2"])
            for k, r in enumerate(lft.uncertainty_coefficients(moments, freqs, names=names))]


def flutter_table(surveyed: dict[int, Surveyed], rule: str) -> list[tuple]:
    """TABLE_HEADER rows of the flutter margin's U under ``rule`` (``FLUTTER_RULES``): the six table
    modes' measured U ("thesis"), and the suspension modes' twin fit besides ("twin")."""
    if rule not in U_RULES:
        raise UncertaintyParameterError(f"flutter margin U rule {rule!r}: expected one of {U_RULES} "
                                        "(\"bags\" is a matrix family: rig.aero.bag_flutter)")
    return table_rows(surveyed) + (suspension_table(surveyed) if rule == "twin" else [])


def flutter_U(rows: list[tuple]) -> dict[str, float]:
    """{mode name: U} of ``flutter_table`` rows (the names of ``rig.aero.ironbird.modal_basis``)."""
    return {r[0]: r[2] for r in rows}
