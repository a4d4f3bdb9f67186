"""The disturbance-rejection campaign as independent, content-addressed runs.

A run is one closed-loop disturbance test: one sandbag configuration, one loop (open loop
``OL`` or a controller), one test signal. ``RunSpec`` holds everything its result depends on
(the configuration's sandbags, the parameter values, the controller's matrices through their
digest, the signal and its scaling, the seeds, the estimator's settings, the rig's version), and
its ``key`` is a hash of that: the name under which the run is stored. A campaign rerun with the
same specification finds its completed runs by key and redoes only the missing ones; a changed
setting gives new keys, so results of different specifications never mix.

Seeds come from the specification, not from the order or the process that runs it: the run's
seed (sensor noise and drift, the white-noise draw) is derived from the base seed, the
configuration and the signal, so every loop on one configuration sees the same disturbance and
the same sensor noise (common random numbers: the differences between loops are the loops').

``execute(task)`` is the worker side: it builds (and caches, per process) the article, runs the
test on a fresh ``Rig`` and estimates the disturbance gain (``rig.analysis.disturbance_gain``). It returns
the summary and the recorded Run; the caller stores both (``Store``), so workers need no shared
file system.
"""

from __future__ import annotations

import functools
import hashlib
import json
import time
import traceback
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from rig.analysis import disturbance_gain
from rig.experiment import signals
from rig.model.configurations import Configuration, Sandbag
from rig.io import atomic_write_text
from rig.model.params import Parameters

SIGNALS = ("sym-sine-burst", "asym-sine-burst", "white-noise")
OPEN_LOOP = "OL"
BURSTS = ("sym-sine-burst", "asym-sine-burst")
# Drive levels: the open loop stays inside the rig's limits in every configuration. At 1 V the
# bursts' resonance crossings peak near 210 in/s^2 (a third of the ADXL203's 1.7 g) and the
# asymmetric burst's slow start moves the armatures 2.8 mm; at 1.5 V configuration 2 trips the
# interlock (armatures reach their end stops, whose impacts saturate the accelerometers). White
# noise at 1 V rms peaks near 310 in/s^2.
AMPLITUDE_V = {"sym-sine-burst": 1.0, "asym-sine-burst": 1.0, "white-noise": 1.0}
DURATION_S = 12.0
QUICK_DURATION_S = 8.0
BURST_TOP_HZ = 40.0  # the bursts' frequency envelope reaches this at the end of the run
FORMAT_VERSION = 1


def digest(obj) -> str:
    """SHA-256 of the canonical JSON of ``obj`` (hex)."""
    return hashlib.sha256(json.dumps(obj, sort_keys=True, separators=(",", ":"), default=_plain).encode()).hexdigest()


def _plain(x):
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    raise TypeError(f"{type(x).__name__} is not part of a run specification")


def parameters_digest(params: Parameters) -> str:
    return digest({s: dict(v) for s, v in ((s, params[s]) for s in params.entries)})


def configuration_dict(config: Configuration) -> dict:
    return {"id": config.id, "name": config.name, "sandbags": [asdict(b) for b in config.sandbags]}


def configuration_from_dict(d: dict) -> Configuration:
    return Configuration(int(d["id"]), d["name"], tuple(Sandbag(**b) for b in d["sandbags"]))


def controller_arrays(controller) -> dict:
    """The matrices a worker rebuilds the controller from (plain lists: JSON and pickle safe)."""
    return {"A": controller.A.tolist(), "B": controller.B.tolist(), "C": controller.C.tolist(), "D": controller.D.tolist(),
            "dt": float(controller.dt), "name": controller.name, "output_unit": controller.output_unit}


@functools.cache
def rig_version() -> str:
    """The installed rig's version (read once per process: every run's specification holds it)."""
    import importlib.metadata as md

    try:
        return md.version("ironbird-rig")
    except md.PackageNotFoundError:
        return "unknown"


@dataclass(frozen=True)
class Settings:
    """What every run of a campaign shares (durations in s, amplitudes in V, top in Hz)."""

    duration_s: float = DURATION_S
    amplitude_v: dict = field(default_factory=lambda: dict(AMPLITUDE_V))
    burst_top_hz: float = BURST_TOP_HZ
    seed: int = 0
    hardware_seed: int = 0
    nperseg: int = disturbance_gain.NPERSEG
    overlap: float = disturbance_gain.OVERLAP
    smooth_bins: int = disturbance_gain.SMOOTH_BINS
    rcond: float = disturbance_gain.RCOND

    def __post_init__(self) -> None:
        n = signals.n_samples(self.duration_s)
        if n < self.nperseg:
            raise ValueError(f"duration {self.duration_s!r} s: the estimate needs at least one {self.nperseg / signals.RATE_HZ:.3g} s "
                             f"segment ({self.nperseg} samples at {signals.RATE_HZ:g} Hz)")
        for s, a in self.amplitude_v.items():
            if s not in SIGNALS or not (np.isfinite(a) and a > 0):
                raise ValueError(f"amplitude {a!r} V for signal {s!r}: expected a positive level for one of {', '.join(SIGNALS)}")

    def signal_volts(self, signal: str, seed: int) -> np.ndarray:
        """The disturbance pair's volts (n, 2) for ``signal``."""
        if signal not in SIGNALS:
            raise ValueError(f"unknown signal {signal!r}: expected one of {', '.join(SIGNALS)}")
        options = {"time_scale": signals.burst_time_scale(self.duration_s, self.burst_top_hz)} if signal in BURSTS else {}
        return signals.excitation(signal, self.duration_s, self.amplitude_v[signal], seed=seed, **options)


@dataclass(frozen=True)
class RunSpec:
    """One run's full specification; ``key`` names its stored result."""

    configuration: dict  # configuration_dict
    loop: str  # "OL" or the controller's name
    controller_digest: str  # "" for the open loop
    signal: str
    settings: dict  # asdict(Settings)
    parameters_digest: str
    rig_version: str
    format_version: int = FORMAT_VERSION

    @property
    def key(self) -> str:
        c = self.configuration
        return f"cfg{c['id']}_{self.loop}_{self.signal}_{digest(asdict(self))[:16]}"

    @property
    def seed(self) -> int:
        """Seed of the run's randomness, from the base seed, configuration and signal only."""
        d = digest({"seed": self.settings["seed"], "sandbags": self.configuration["sandbags"], "signal": self.signal})
        return int(d[:15], 16)


def make_spec(config: Configuration, loop: str, controller, signal: str, settings: Settings, params: Parameters) -> RunSpec:
    if signal not in SIGNALS:
        raise ValueError(f"unknown signal {signal!r}: expected one of {', '.join(SIGNALS)}")
    return RunSpec(configuration_dict(config), loop, "" if controller is None else digest(controller_arrays(controller)),
                   signal, asdict(settings), parameters_digest(params), rig_version())


# ------------------------------------------------------------------ worker side

_ARTICLES: dict[tuple[str, str], object] = {}
_ARTICLE_CACHE = 8


def article_for(params: Parameters, config: Configuration):
    """The built article, cached per process (a worker builds each configuration once)."""
    from rig.model.build import build_article

    key = (parameters_digest(params), digest(configuration_dict(config)))
    if key not in _ARTICLES:
        if len(_ARTICLES) >= _ARTICLE_CACHE:
            _ARTICLES.pop(next(iter(_ARTICLES)))
        _ARTICLES[key] = build_article(params, config, source="campaign")
    return _ARTICLES[key]


_CONTROLLERS: dict[str, object] = {}


def controller_for(arrays: dict | None):
    """The DiscreteController of ``controller_arrays``, cached per process by its digest (a warm
    worker rebuilds each loop's controller once per campaign; the loop resets its state at each
    run's start); None for the open loop."""
    from rig.experiment import DiscreteController

    if arrays is None:
        return None
    key = digest(arrays)
    if key not in _CONTROLLERS:
        if len(_CONTROLLERS) >= _ARTICLE_CACHE:
            _CONTROLLERS.pop(next(iter(_CONTROLLERS)))
        a = arrays
        _CONTROLLERS[key] = DiscreteController(np.array(a["A"]), np.array(a["B"]), np.array(a["C"]), np.array(a["D"]), a["dt"],
                                               name=a["name"], output_unit=a["output_unit"])
    return _CONTROLLERS[key]


def warm() -> None:
    """Import what a run needs (a worker's first task then starts simulating at once)."""
    import importlib

    for module in ("rig.model.build", "rig.experiment.loop", "rig.analysis.disturbance_gain"):
        importlib.import_module(module)


def table_frequencies(article) -> dict[str, float]:
    """The article's table modes (Hz) by name, from its normal modes (linear survey)."""
    from rig.analysis import modal_model
    from rig.model import modal

    f = modal_model.analytic_model(article, modal.normal_modes(article.model, article.qpos_eq))
    return {n: float(x) for n, x in zip(f.names, f.frequencies_hz)}


def execute(task: dict) -> dict:
    """Run one task {spec, params, controller (arrays or None)}; returns {summary, run}.

    A Python error inside the run is caught and returned as status ``failed: ...`` (the
    campaign goes on and reports it); an interlock trip is status ``aborted: ...`` with no norms.
    """
    from rig.experiment import DISTURBANCE_AO, Rig

    spec: RunSpec = task["spec"]
    t0 = time.perf_counter()
    run, extra = None, {}
    try:
        settings = Settings(**spec.settings)
        config = configuration_from_dict(spec.configuration)
        article = article_for(task["params"], config)
        controller = controller_for(task["controller"])
        rig = Rig(article, hardware_seed=settings.hardware_seed)
        volts = settings.signal_volts(spec.signal, spec.seed)
        run = rig.run(volts, controller, seed=spec.seed, metadata={
            "excitation": spec.signal, "amplitude_v": settings.amplitude_v[spec.signal], "duration_s": settings.duration_s,
            "loop": spec.loop, "run_key": spec.key, "campaign_spec": json.dumps(asdict(spec), default=_plain)})
        status, norms, curve = run.status, {b: float("nan") for b in disturbance_gain.BANDS_HZ}, None
        if run.ok:
            g = disturbance_gain.estimate(run["drive_v"][:, DISTURBANCE_AO], run["accel_in_s2"], run.sample_rate_hz,
                                          nperseg=settings.nperseg, overlap=settings.overlap,
                                          smooth_bins=settings.smooth_bins, rcond=settings.rcond)
            norms = g.band_norms_db()
            g = g.below()
            curve = {"f_hz": g.f_hz.tolist(), "sigma_db": g.sigma_db.tolist(), "rank": g.rank.tolist()}
        if task.get("modal_frequencies"):
            extra["table_frequencies_hz"] = table_frequencies(article)
    except Exception as exc:  # noqa: BLE001 - reported per run, the campaign goes on
        status, norms, curve = f"failed: {type(exc).__name__}: {exc}", {b: float("nan") for b in disturbance_gain.BANDS_HZ}, None
        extra["traceback"] = traceback.format_exc()
    summary = {"key": spec.key, "spec": asdict(spec), "status": status, "norms_db": norms, "curve": curve,
               "seed": spec.seed, "wall_s": time.perf_counter() - t0,
               "simulated_s": (run.n + int(run.metadata.get("tare_s", 0) * run.sample_rate_hz)) / run.sample_rate_hz if run else 0.0}
    summary.update(extra)
    return {"summary": summary, "run": run}


# ------------------------------------------------------------------ client side

class Store:
    """Completed runs under ``root/runs``: ``<key>.h5`` (the recorded data) and ``<key>.json``
    (the summary), the JSON written last and atomically, so it marks a complete run."""

    def __init__(self, root: Path):
        self.root = Path(root)
        self.runs = self.root / "runs"

    def h5(self, key: str) -> Path:
        return self.runs / f"{key}.h5"

    def summary_path(self, key: str) -> Path:
        return self.runs / f"{key}.json"

    def load(self, key: str) -> dict | None:
        p = self.summary_path(key)
        if not (p.exists() and self.h5(key).exists()):
            return None
        try:
            return json.loads(p.read_text())
        except (OSError, json.JSONDecodeError):
            return None  # unreadable: redo the run

    def save(self, result: dict, extra: dict | None = None) -> dict:
        from rig.experiment.h5 import write_run

        s = result["summary"]
        if s["status"].startswith("failed"):
            return s  # not stored: a rerun tries again
        write_run(self.h5(s["key"]), result["run"], {"wall_time_s": s["wall_s"], **(extra or {})})
        atomic_write_text(self.summary_path(s["key"]), json.dumps(s, default=_plain, indent=1))
        return s


class SpecMismatch(ValueError):
    """A results folder written by a campaign of another specification."""


def claim_folder(root: Path, manifest: dict, kind: str) -> None:
    """Write ``root/<kind>.json`` or check that the one there holds the same specification."""
    path = Path(root) / f"{kind}.json"
    if path.exists():
        try:
            old = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise SpecMismatch(f"{path}: unreadable ({exc}); use another --out") from None
        if old != json.loads(json.dumps(manifest, default=_plain)):
            diff = sorted(k for k in set(old) | set(manifest) if json.dumps(old.get(k), default=_plain, sort_keys=True)
                          != json.dumps(manifest.get(k), default=_plain, sort_keys=True))
            raise SpecMismatch(f"{root} holds a {kind} of another specification (differs in: {', '.join(diff)}); "
                               "results are never mixed: give another --out, or delete the folder to start over")
        return
    other = [p.name for p in Path(root).glob("*.json") if p.name != path.name] if Path(root).exists() else []
    if other:
        raise SpecMismatch(f"{root} holds {', '.join(other)}, not a {kind}: give another --out")
    atomic_write_text(path, json.dumps(manifest, default=_plain, indent=1, sort_keys=True))
