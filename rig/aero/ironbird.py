"""The Iron Bird article in air: its panel grid, its modes (suspension included) and its flutter.

The lifting surfaces are the article's flat sheets, from the parameter file: the two wings
(each box strip riding on its wing segment), the wing sheet's carry-through across the wing box
(on ``wing_carry_through``) and the horizontal stabiliser (on the last aft-fuselage segment).
The vertical fin is left out: it would load only the lateral suspension modes (sway, yaw,
roll), which the wings' boxes already reach through roll. The free stream comes from the nose
(world -x); the article's own attitude (hanging inverted) does not matter to a flat plate.

The grid and its influence coefficients depend on the planform only, so one table serves all
seven sandbag configurations; the modes and the spline are per configuration.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rig.aero import dlm, gaf as gafs, panels, pk, rfa, spline, structure

# The world's x points to the nose; the free stream runs nose to tail. panelaero's frame turns
# half a revolution about z from the world's (x downstream, y to the right wing), origin at the
# wing plane.
TO_WORLD = np.diag([-1.0, -1.0, 1.0])

AERO_KEYS = {
    "chordwise_boxes": "1", "boxes_per_wing_segment": "1", "carry_through_strips": "1",
    "stabiliser_chordwise_boxes": "1", "stabiliser_strips": "1", "density": "kg/m^3", "mach": "1",
    "max_mode_hz": "Hz", "speed_min": "m/s", "speed_max": "m/s", "speed_count": "1", "rfa_lags": "1", "rfa_k_max": "1",
    "reduced_k_max": "1",
}
AERO_STATUSES = ("assumed", "derived", "design choice")
# Entries whose value is a name from a closed set (no unit): the wind tunnel's load hold in time
# (``rig.aero.tunnel.HOLDS``; here, so the parameter file is checked before any model is built).
AERO_CHOICES = {"load_hold": ("step", "sample", "midpoint")}


class AeroParameterError(ValueError):
    """The parameter file's [aero] table is missing, malformed or holds an unusable value."""


def aero_parameters(path: str | Path) -> dict[str, float | str]:
    """The [aero] table of the parameter file at ``path`` (values, SI; ``AERO_CHOICES``' entries
    as their names), validated."""
    raw = tomllib.loads(Path(path).read_text()).get("aero")
    if not isinstance(raw, dict):
        raise AeroParameterError(f"{path}: no [aero] table")
    out = {}
    for key, unit in AERO_KEYS.items():
        item = raw.get(key)
        where = f"{path}: [aero] {key}"
        if not isinstance(item, dict) or "value" not in item:
            raise AeroParameterError(f"{where}: missing, or not a {{ value = ..., unit = ... }} table")
        if item.get("unit") != unit:
            raise AeroParameterError(f"{where}: unit {item.get('unit')!r}, expected {unit!r}")
        if item.get("status") not in AERO_STATUSES:
            raise AeroParameterError(f"{where}: status {item.get('status')!r}, expected one of {AERO_STATUSES}")
        v = item["value"]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or (v < 0 if key == "mach" else v <= 0):
            raise AeroParameterError(f"{where} = {v!r}: must be a finite positive number")
        out[key] = float(v)
    for key, names in AERO_CHOICES.items():
        item = raw.get(key)
        where = f"{path}: [aero] {key}"
        if not isinstance(item, dict) or "value" not in item:
            raise AeroParameterError(f"{where}: missing, or not a {{ value = ..., status = ... }} table")
        if item.get("status") not in AERO_STATUSES:
            raise AeroParameterError(f"{where}: status {item.get('status')!r}, expected one of {AERO_STATUSES}")
        if item["value"] not in names:
            raise AeroParameterError(f"{where} = {item['value']!r}: expected one of {', '.join(names)}")
        out[key] = item["value"]
    unknown = set(raw) - set(AERO_KEYS) - set(AERO_CHOICES)
    if unknown:
        raise AeroParameterError(f"{path}: [aero] has unknown entries {sorted(unknown)}")
    return out


def grid(params, layout, aero: dict[str, float]) -> panels.PanelGrid:
    """The article's boxes in panelaero's frame. ``params``: ``rig.model.params.Parameters``;
    ``layout``: the built article's ``Layout`` (segment length, chord, root station)."""
    w, f, t, s = params["wing"], params["fuselage"], params["tail"], params["suspension"]
    nx = int(aero["chordwise_boxes"])
    per = int(aero["boxes_per_wing_segment"])
    root, ell, nseg = layout.wing_root_y, layout.wing_segment_length, layout.wing_segments
    surfaces = []
    for side, sign in (("left", 1.0), ("right", -1.0)):
        # Aerodynamic y = -world y: the left wing lies at negative y, strips listed root-first
        # on the right wing and tip-first on the left so every surface's y increases.
        edges = [root + i * ell / per for i in range(nseg * per + 1)]
        bodies = [f"wing_{side}_{min(i // per, nseg - 1) + 1}" for i in range(nseg * per)]
        if sign > 0:
            ys, bodies = [-e for e in reversed(edges)], list(reversed(bodies))
        else:
            ys = edges
        c0, c1 = layout.chord_at(abs(ys[0]) - root), layout.chord_at(abs(ys[-1]) - root)
        surfaces.append(panels.Surface(f"wing_{side}", -c0 / 2, -c1 / 2, c0, c1, tuple(ys), nx, 0.0, tuple(bodies)))
    n_ct = int(aero["carry_through_strips"])
    surfaces.append(panels.Surface("carry_through", -w["root_chord"] / 2, -w["root_chord"] / 2, w["root_chord"], w["root_chord"],
                                   panels.strips(-root, root, n_ct), nx, 0.0, ("wing_carry_through",) * n_ct))
    # The stabiliser sits under the last aft segment, its trailing edge at the fuselage's end
    # (rig/article.py): leading edge at world x = -(centre/2 + aft) + chord.
    x_le = f["centre_length"] / 2 + f["aft_length"] - t["stabiliser_chord"]
    z = -f["height"] / 2 - t["sheet_thickness"] / 2
    n_st = int(aero["stabiliser_strips"])
    surfaces.append(panels.Surface("stabiliser", x_le, x_le, t["stabiliser_chord"], t["stabiliser_chord"],
                                   panels.strips(-t["stabiliser_span"] / 2, t["stabiliser_span"] / 2, n_st),
                                   int(aero["stabiliser_chordwise_boxes"]), z, (f"fuselage_aft_{int(f['segments'])}",) * n_st))
    return panels.build_grid(surfaces, TO_WORLD, origin=(0.0, 0.0, s["article_height"]))


def mode_names(model, modes, chosen: np.ndarray) -> list[str]:
    from rig.model.modal import RIGID_BODY_LIMIT_HZ, suspension_name

    table = {i: name for name, i in modes.table.items()}
    names = []
    for i in chosen:
        if i in table:
            names.append(table[i])
        elif modes.frequencies_hz[i] < RIGID_BODY_LIMIT_HZ:  # below the elastic modes: a pendulum on the springs
            names.append(suspension_name(model, modes.M, modes.shapes[:, i]))
        else:
            names.append(f"mode_{i + 1}")
    return names


def modal_basis(article, max_hz: float, damping: bool = True) -> structure.ModalBasis:
    """Every mode of ``article`` (a ``rig`` ArticleModel) below ``max_hz``, suspension modes
    included, with its own damping (joints, springs, the modal dampers) unless ``damping`` is off."""
    import rig

    modes = rig.normal_modes(article.model, article.qpos_eq)
    chosen = np.flatnonzero(modes.frequencies_hz < max_hz)
    basis = structure.project(modes.shapes[:, chosen], modes.M, modes.K, modes.C, mode_names(article.model, modes, chosen))
    return basis if damping else basis.without_damping()


@dataclass(frozen=True)
class ArticleFlutter:
    """One configuration's answer: ``pk`` and ``p_rfa`` sweeps, the RFA fit error (relative,
    up to ``rfa_k_max``), the basis and the table."""

    config: int
    pk: pk.Sweep
    p_rfa: pk.Sweep
    rfa_error: float
    basis: structure.ModalBasis
    gaf: gafs.GAFTable


def reduced_k_table(k_max: float) -> tuple[float, ...]:
    """The default table extended geometrically to ``k_max`` (the article's stiff modes at low speed)."""
    base = tuple(k for k in gafs.DEFAULT_REDUCED_K if k < k_max)
    top = base[-1]
    extra = tuple(np.geomspace(top, k_max, max(2, int(math.ceil(math.log(k_max / top) / math.log(1.3))) + 1))[1:])
    return base + extra


class FlutterSetup:
    """The configuration-independent part: the grid, its influence coefficients (one DLM run
    per reduced frequency) and the options; ``solve(config)`` does one configuration."""

    def __init__(self, params, aero: dict[str, float], mach: float, density: float, speeds, configurations_path=None):
        import rig
        from rig.model import configurations as cf

        self.params, self.aero, self.mach, self.density = params, aero, float(mach), float(density)
        self.speeds = np.asarray(speeds, dtype=float)
        self.configs = cf.load_all(params, configurations_path) if configurations_path else cf.load_all(params)
        nominal = rig.build_article(params, self.configuration(0))
        self.grid = grid(params, nominal.layout, aero)
        self.b_ref = params["wing"]["root_chord"] / 2
        self.reduced_k = np.array(reduced_k_table(aero["reduced_k_max"]))
        self.qjj = dlm.aic(self.grid, self.mach, self.reduced_k, self.b_ref)

    def configuration(self, config_id: int):
        """The sandbag configuration ``config_id`` (refused with a clear error when unknown)."""
        from rig.model import configurations as cf

        return cf.get(self.configs, config_id)

    def aeroelastic(self, article) -> tuple[structure.ModalBasis, gafs.GAFTable, rfa.RogerRFA]:
        """The built ``article``'s modal basis, generalised-force table and Roger fit: the p-method's model."""
        basis = modal_basis(article, self.aero["max_mode_hz"])
        motion = spline.box_motion(article.model, article.qpos_eq, self.grid, basis.shapes)
        table = gafs.generalized_forces(self.grid, motion, self.mach, self.b_ref, self.reduced_k, self.qjj)
        return basis, table, rfa.fit_roger(table, int(self.aero["rfa_lags"]), k_max=self.aero["rfa_k_max"])

    def solve(self, config_id: int, article=None) -> ArticleFlutter:
        import rig

        article = article or rig.build_article(self.params, self.configuration(config_id))
        basis, table, approx = self.aeroelastic(article)
        sweep = pk.pk_sweep(basis, table, self.density, self.speeds)
        return ArticleFlutter(config_id, sweep, rfa.p_sweep(basis, approx, self.density, self.speeds),
                              approx.fit_error(table, self.aero["rfa_k_max"]), basis, table)
