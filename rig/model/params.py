"""The article's parameter file: loading, validation and in-place updates.

The file (``models/ironbird/parameters.toml``) holds one entry per line::

    name = { value = 0.75, unit = "m", status = "assumed", note = "..." }

Values are SI. ``status`` says where a value comes from (assumed, derived, calibrated).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from rig.paths import DEFAULT_PARAMETERS

STATUSES = ("assumed", "derived", "calibrated", "design choice")  # design choice: a numerical setting, chosen for a stated reason

# Every entry the model builder reads, with the unit the file must declare for it.
SCHEMA: dict[str, dict[str, str]] = {
    "material": {"youngs_modulus": "Pa", "shear_modulus": "Pa", "density": "kg/m^3"},
    "wing": {
        "semi_span": "m", "root_chord": "m", "tip_chord": "m", "root_thickness": "m",
        "tip_thickness": "m", "edge_flange": "m", "segments": "1", "joint_damping_ratio": "1", "tip_pod_mass": "kg",
    },
    "fuselage": {
        "width": "m", "height": "m", "wall_thickness": "m", "centre_length": "m", "centre_width": "m",
        "forward_length": "m", "aft_length": "m", "segments": "1",
        "forward_bending_stiffness_factor": "1", "aft_bending_stiffness_factor": "1", "torsion_stiffness_factor": "1",
        "nose_ballast": "kg", "nose_ballast_offset": "m", "centre_ballast": "kg", "centre_ballast_offset": "m",
        "centre_ballast_x": "m", "wing_mount_heave_stiffness": "N/m", "wing_mount_pitch_stiffness": "N m/rad",
    },
    "tail": {
        "stabiliser_span": "m", "stabiliser_chord": "m", "fin_height": "m", "fin_chord": "m",
        "sheet_thickness": "m", "ballast": "kg", "ballast_offset": "m",
    },
    "suspension": {
        "leg_length": "m", "leg_diameter": "m", "leg_wall": "m", "leg_x": "m", "leg_y": "m",
        "spring_stiffness": "N/m", "spring_damping": "N s/m", "foot_lateral_damping": "N s/m", "spring_length": "m",
        "article_height": "m",
    },
    "stinger": {
        "length": "m", "axial_stiffness": "N/m", "axial_damping": "N s/m", "armature_mass": "kg",
        "armature_damping": "N s/m", "stroke": "m", "gust_span_fraction": "1",
        "gust_chord_fraction": "1", "aileron_span_fraction": "1", "aileron_chord_fraction": "1",
    },
    "accelerometer": {"edge_inset": "m"},
    "simulation": {"timestep": "s", "modal_damper_floor": "1", "solver_warmstart": "1", "mass_scaling": "1"},
}
INTEGER_ENTRIES = {("wing", "segments"), ("fuselage", "segments")}
FRACTION_ENTRIES = {
    ("stinger", "gust_span_fraction"), ("stinger", "gust_chord_fraction"),
    ("stinger", "aileron_span_fraction"), ("stinger", "aileron_chord_fraction"),
}
# Entries that are positions along an axis, of either sign (checked against the part they sit on).
SIGNED_ENTRIES = {("fuselage", "centre_ballast_x")}
# Entries that may be zero (a ballast left off, a damping switched off).
MAY_BE_ZERO = {
    ("wing", "joint_damping_ratio"), ("wing", "tip_pod_mass"), ("wing", "edge_flange"), ("fuselage", "nose_ballast"),
    ("fuselage", "centre_ballast"), ("tail", "ballast"), ("suspension", "spring_damping"), ("suspension", "foot_lateral_damping"),
    ("stinger", "axial_damping"), ("stinger", "armature_damping"), ("simulation", "solver_warmstart"), ("simulation", "mass_scaling"),
}


class ParameterError(ValueError):
    """A parameter file that is malformed or holds a value the model cannot use."""


@dataclass(frozen=True)
class Entry:
    value: float
    unit: str
    status: str
    note: str = ""


@dataclass
class Parameters:
    """All article parameters, ``params["wing"]["semi_span"]`` -> float (SI)."""

    entries: dict[str, dict[str, Entry]]
    source: str = "<memory>"
    _values: dict[str, dict[str, float]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._values = {s: {k: e.value for k, e in sec.items()} for s, sec in self.entries.items()}

    def __getitem__(self, section: str) -> dict[str, float]:
        return self._values[section]

    def replace(self, updates: dict[tuple[str, str], float], status: str | None = None) -> "Parameters":
        """A copy with some values changed (``{(section, key): value}``), validated."""
        entries = {s: dict(sec) for s, sec in self.entries.items()}
        for (section, key), value in updates.items():
            old = entries[section][key]
            entries[section][key] = Entry(float(value), old.unit, status or old.status, old.note)
        out = Parameters(entries, source=self.source)
        validate(out)
        return out


def load(path: str | Path | None = DEFAULT_PARAMETERS) -> Parameters:
    """Read and validate a parameter file (None: the default one); raises ParameterError naming the bad entry."""
    path = Path(DEFAULT_PARAMETERS if path is None else path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ParameterError(f"parameter file not found: {path}") from None
    return loads(text, path)


def loads(text: str, path: str | Path = "<memory>") -> Parameters:
    """``load`` of a parameter file's text; ``path`` names it in the errors."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{path}: malformed TOML: {exc}") from None
    entries: dict[str, dict[str, Entry]] = {}
    for section, keys in SCHEMA.items():
        if section not in raw or not isinstance(raw[section], dict):
            raise ParameterError(f"{path}: missing section [{section}]")
        entries[section] = {}
        for key, unit in keys.items():
            where = f"{path}: [{section}] {key}"
            item = raw[section].get(key)
            if not isinstance(item, dict) or "value" not in item:
                raise ParameterError(f"{where}: missing, or not a {{ value = ..., unit = ... }} table")
            value = item["value"]
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ParameterError(f"{where}: value {value!r} is not a number")
            if item.get("unit") != unit:
                raise ParameterError(f"{where}: unit {item.get('unit')!r}, expected {unit!r}")
            if item.get("status") not in STATUSES:
                raise ParameterError(f"{where}: status {item.get('status')!r}, expected one of {STATUSES}")
            entries[section][key] = Entry(float(value), unit, item["status"], item.get("note", ""))
        unknown = set(raw[section]) - set(keys)
        if unknown:
            raise ParameterError(f"{path}: [{section}] has unknown entries {sorted(unknown)}")
    params = Parameters(entries, source=str(path))
    validate(params)
    return params


def validate(params: Parameters) -> None:
    """Physical sanity of the values; raises ParameterError naming the entry."""
    for section, sec in params.entries.items():
        for key, entry in sec.items():
            where = f"{params.source}: [{section}] {key} = {entry.value!r}"
            v = entry.value
            if not math.isfinite(v):
                raise ParameterError(f"{where}: not finite")
            if (section, key) in MAY_BE_ZERO:
                if v < 0:
                    raise ParameterError(f"{where}: must not be negative")
            elif (section, key) not in SIGNED_ENTRIES and v <= 0:
                raise ParameterError(f"{where}: must be positive")
            if (section, key) in INTEGER_ENTRIES and (v != int(v) or v < 2):
                raise ParameterError(f"{where}: must be an integer >= 2")
            if (section, key) in FRACTION_ENTRIES and not 0 < v < 1:
                raise ParameterError(f"{where}: must lie strictly between 0 and 1")
    w, f = params["wing"], params["fuselage"]
    for key in ("root_thickness", "tip_thickness"):
        if w[key] > 0.05 * min(w["root_chord"], w["tip_chord"]):
            raise ParameterError(f"{params.source}: [wing] {key} = {w[key]!r} m is not a sheet (over 5% of chord)")
    if 2 * f["wall_thickness"] >= min(f["width"], f["height"]):
        raise ParameterError(f"{params.source}: [fuselage] wall_thickness = {f['wall_thickness']!r} m fills the box")
    if not f["width"] <= f["centre_width"]:
        raise ParameterError(f"{params.source}: [fuselage] centre_width = {f['centre_width']!r} m is narrower than the fuselage")
    if not f["centre_ballast_offset"] <= f["centre_width"] / 2 - 0.03:
        raise ParameterError(f"{params.source}: [fuselage] centre_ballast_offset = {f['centre_ballast_offset']!r} m lies outside the wing box")
    if not abs(f["centre_ballast_x"]) <= f["centre_length"] / 2 - 0.08:
        raise ParameterError(f"{params.source}: [fuselage] centre_ballast_x = {f['centre_ballast_x']!r} m puts the ballast blocks outside the wing box")
    t = params["tail"]
    if not t["ballast_offset"] <= t["stabiliser_span"] / 2 - 0.03:
        raise ParameterError(f"{params.source}: [tail] ballast_offset = {t['ballast_offset']!r} m lies off the stabiliser")
    if not f["nose_ballast_offset"] <= 0.25:
        raise ParameterError(f"{params.source}: [fuselage] nose_ballast_offset = {f['nose_ballast_offset']!r} m: the cross bar is at most 0.5 m long")
    if w["root_chord"] > f["centre_length"]:
        raise ParameterError(
            f"{params.source}: [wing] root_chord = {w['root_chord']!r} m is longer than the wing box "
            f"([fuselage] centre_length = {f['centre_length']!r} m)")
    if w["tip_chord"] > w["root_chord"]:
        raise ParameterError(f"{params.source}: [wing] tip_chord = {w['tip_chord']!r} m exceeds the root chord")


def write_values(path: str | Path, updates: dict[tuple[str, str], float]) -> None:
    """Rewrite the given entries' values in place (comments, notes and layout kept: tomlkit),
    validated before the file is replaced, atomically."""
    import tomlkit

    from rig.io import atomic_write_text

    path = Path(path)
    doc = tomlkit.parse(path.read_text())
    missing = [(s, k) for s, k in updates if s not in doc or k not in doc[s]]
    if missing:
        raise ParameterError(f"{path}: entries not found for update: {sorted(missing)}")
    for (section, key), value in updates.items():
        doc[section][key]["value"] = float(f"{value:.6g}")
    text = tomlkit.dumps(doc)
    loads(text, path)  # the new file must validate before it replaces the old one
    atomic_write_text(path, text)
