"""A run as one HDF5 file (h5py), and back.

Layout::

    /                         attrs: format, format_version, status, configuration, excitation,
                                     controller, seed, sample_rate_hz, versions (JSON), metadata
                                     (JSON: everything in Run.metadata), complete = True (last)
    /channels/<name>          one dataset per channel, (n,) or (n, c); attrs unit, sample_rate_hz,
                              description, columns (JSON list, e.g. the stinger names)
    /tare/<name>              the still samples taken before t = 0 (same attrs)
    /poses/time, /poses/qpos  joint positions (m,) s and (m, nq) at the viewer rate

The file is written under a temporary name beside the target and renamed into place only when
complete (``rig.io.atomic_path``), so an interrupted run leaves no file that looks complete;
``read_run`` also refuses a file without ``complete``.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

import h5py
import numpy as np

from rig.io import atomic_path
from rig.experiment.record import Channel, Run

FORMAT = "ironbird-run"
FORMAT_VERSION = 1


def software_versions() -> dict[str, str]:
    """Versions of what produced a run: mujoco, numpy, scipy, h5py, the rig (and its git commit),
    found once per process (the code that runs is the code imported; a campaign's client stores
    every run and asked git twice per run)."""
    return dict(_software_versions())


@functools.cache
def _software_versions() -> dict[str, str]:
    import importlib.metadata as md
    import subprocess

    import mujoco
    import scipy

    out = {"mujoco": mujoco.__version__, "numpy": np.__version__, "scipy": scipy.__version__, "h5py": h5py.__version__}
    try:
        out["rig"] = md.version("ironbird-rig")
    except md.PackageNotFoundError:
        out["rig"] = "unknown (not installed)"
    try:
        root = Path(__file__).resolve().parent.parent
        rev = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True, text=True, timeout=5)
        if rev.returncode == 0:
            dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                                   capture_output=True, text=True, timeout=5).stdout.strip()
            out["rig_git"] = rev.stdout.strip() + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        pass
    return out


def _write_channels(group: h5py.Group, channels: dict[str, Channel], rate_hz: float) -> None:
    for name, ch in channels.items():
        ds = group.create_dataset(name, data=np.asarray(ch.data), compression="gzip", compression_opts=4, shuffle=True)
        ds.attrs["unit"] = ch.unit
        ds.attrs["sample_rate_hz"] = float(rate_hz)
        ds.attrs["description"] = ch.description
        ds.attrs["columns"] = json.dumps(list(ch.columns))


def _read_channels(group: h5py.Group) -> dict[str, Channel]:
    return {name: Channel(ds[()], str(ds.attrs["unit"]), str(ds.attrs.get("description", "")),
                          tuple(json.loads(ds.attrs.get("columns", "[]"))))
            for name, ds in group.items()}


def write_run(path: str | Path, run: Run, extra: dict | None = None, datasets: dict | None = None) -> Path:
    """Write ``run`` to ``path`` (.h5) atomically; ``extra`` adds root attributes, ``datasets``
    more data: {"group/name": (array, {attribute: value})} (units among the attributes), written
    inside the same atomic write. Returns the path."""
    path = Path(path)
    md = dict(run.metadata)
    md.update(extra or {})
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as f:
            f.attrs["format"] = FORMAT
            f.attrs["format_version"] = FORMAT_VERSION
            f.attrs["status"] = run.status
            f.attrs["sample_rate_hz"] = float(run.sample_rate_hz)
            for key in ("configuration", "configuration_name", "excitation", "controller", "seed", "input", "amplitude_v", "duration_s"):
                if key in md:
                    f.attrs[key] = md[key]
            f.attrs["versions"] = json.dumps(md.pop("versions", None) or software_versions())
            f.attrs["metadata"] = json.dumps(md, default=_jsonable)
            _write_channels(f.create_group("channels"), run.channels, run.sample_rate_hz)
            _write_channels(f.create_group("tare"), run.tare, run.sample_rate_hz)
            poses = f.create_group("poses")
            poses.create_dataset("time", data=run.poses_time).attrs["unit"] = "s"
            q = poses.create_dataset("qpos", data=run.poses_qpos, compression="gzip", compression_opts=4)
            q.attrs["unit"] = "m, rad (MuJoCo qpos: slides in m, hinges in rad)"
            for name, (array, attrs) in (datasets or {}).items():
                ds = f.create_dataset(name, data=array)
                for k, v in attrs.items():
                    ds.attrs[k] = v
            for k, v in (extra or {}).items():
                if k not in f.attrs and isinstance(v, (int, float, str, bool)):
                    f.attrs[k] = v
            f.attrs["complete"] = True  # last: a file without it was cut short
    return path


def read_run(path: str | Path) -> Run:
    """Read a run written by ``write_run``; refuses files that are not complete runs."""
    path = Path(path)
    with h5py.File(path, "r") as f:
        if f.attrs.get("format") != FORMAT:
            raise ValueError(f"{path}: not an Iron Bird run file (format {f.attrs.get('format')!r})")
        if not f.attrs.get("complete", False):
            raise ValueError(f"{path}: incomplete run file (the write was interrupted)")
        md = json.loads(f.attrs["metadata"])
        md["versions"] = json.loads(f.attrs["versions"])
        md["status"] = str(f.attrs["status"])
        return Run(_read_channels(f["channels"]), str(f.attrs["status"]), md, float(f.attrs["sample_rate_hz"]),
                   f["poses/time"][()], f["poses/qpos"][()], _read_channels(f["tare"]))


def _jsonable(x):
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, Path):
        return str(x)
    raise TypeError(f"cannot store {type(x).__name__} in run metadata")
