"""The flutter campaign (``ironbird campaign --wind-tunnel``): every configuration x mode x loop's
flutter speed on the rig in the virtual wind tunnel, as content-addressed runs on the campaign's
executor.

A **series** is one (configuration, mode, controller): the open loop (``none``) or a loop of
``rig.aero.suppression.NAMES`` (or a built-in or ``.npz`` controller), in the tunnel's ``truth`` or
``emulated`` mode. Its flutter speed is found as the open loop's is (``rig.aero.wind_tunnel``):
test points, each one wind-tunnel run at one speed (``run_wind_tunnel`` with one speed: burst,
free decay, ERA), that bracket the growth rate's zero, decaying below and growing (or stopped by
the interlock) above, and the zero interpolated between the bracketing pair
(``wind_tunnel.tunnel_crossing``). The search, with as few runs as it can (``flutter_search``):

1. A prediction p from the model (``predict``, one task per configuration): the open loop's is
   the p-method's first crossing V_f (``rfa.p_sweep``), a suppression law's the sampled closed
   loop's (``suppression.closed_loop_flutter`` on the configuration's aeroelastic model, the law
   redesigned at each speed as the tunnel runs it, from 0.8 to ``max_factor`` x V_f in 5 % steps).
   The first pair is 0.97 p and 1.03 p; when the model's loop is stable up to the maximum,
   1.2 V_f and the maximum (``max_factor`` x V_f); when there is no model prediction (a file's
   controller the model cannot close), 0.97 and 1.03 V_f.
2. Both on one side: extend past the last speed toward the secant's zero of the growth rate
   (+2 %), in steps of at least 3 % and at most 15 %, downward alike; a bracket wider than 7 %
   is narrowed at the secant's zero of its pair. At most ``max_runs`` speeds per series.
   With a law on, a speed whose first run reads growth from a fit is run again at the next two
   seeds and its side is the vote of the three (``flutter_search``: the law damps the response into
   the sensor noise, and one noise realisation can read growth); the open loop is not voted.
3. No instability up to the maximum: the series reports the highest stable speed as a lower
   bound (``method`` says so); unstable at every speed run down to half V_f, an upper bound.

Content addressing: a point's key is a hash of what its result depends on (the configuration's
sandbags, mode, controller and its matrices' digest, the speed to the mm/s, decay, seed, the
parameter and configuration files' hashes and the parameters' digest, the rig's version), and
``runs.Store`` keeps ``runs/<key>.h5`` and ``.json`` (written last, atomically). The search is
deterministic given its results, so a rerun walks the same speeds and reuses every stored point;
the predictions are kept the same way (``predictions/<key>.json``). The folder is claimed with
the settings the keys share (``flutter_campaign.json``); subsets of configurations, modes and
controllers accumulate in one folder.

Workers need no shared file system: a task carries the parameter and configuration files'
text and a controller file's bytes, and returns the run's HDF5 bytes.
"""

from __future__ import annotations

import hashlib
import json
import math
import tempfile
import time
import traceback
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from rig.aero import law_on, suppression, wind_tunnel as wt
from rig.campaign import driver, executor, runs
from rig.campaign.flutter_search import (CROSSING, DESIGN_LIMIT, FIRST_PAIR, JUST_ABOVE, MAX_FACTOR, MAX_RUNS,  # noqa: F401 - the campaign's names
    MAX_STEP, MIN_STEP, OPEN_LOOP, STABLE_START, TIGHT, VOTE_SEEDS, Series, seed_of, speed_of)
from rig.io import atomic_path, atomic_write_text
from rig.tables import write_csv

HEADER = ("config", "mode", "controller", "flutter_speed_m_s", "flutter_frequency_hz", "method")
POINT_HEADER = (*wt.WIND_TUNNEL_HEADER, "run_status", "run_key", "seed")
PREDICTION_STEP = 0.05  # x V_f, the closed-loop prediction's speed grid
FORMAT_VERSION = 2  # 2: the points record their force lookup (a law's commands through the deadzone inverse)
# How a law-on run is excited and judged (rig.aero.law_on: the burst sized to the law's noise floor
# within the stroke, the on-line and final verdicts the envelope's above the floor; FS-Hinf's design
# uncertainty the robust margin's): in the law points' keys, so a folder run before it re-runs them.
LAW_VERDICT = ("burst sized to the floor, envelope verdict on-line and after; FS-Hinf on the margin's U; "
               "a fall to the floor within a period decaying")
# A suite law's design revision, in its points' keys (a suite law's digest is its name): FS-Hinf
# designed at the sandbag family's worst member (rig.aero.robust_suppression), the earlier law
# FS-Hinf-nominal.
LAW_DESIGN = {"FS-Hinf": "worst-case iteration over the frequency family, 4 syntheses, the open loop's order when two members trade places",
              "FS-Hinf-set": "worst-case iteration over the frequency family and the bag set's repeated vertices, 4 syntheses, the open loop's order when two members trade places"}
# How the dry tunnel's commands reach the stingers (rig.aero.law_on.law_force_lookup, the loop's
# DeadzoneInverse.superposed): in the emulated points' keys, for the same reason.
EMULATION_DRIVE = "deadzone inverse, gust commands superposed on the burst's drive"
# The interlock's growing-response rule (rig.experiment.interlock.GrowingResponse): in every
# point's key, so a folder run before the record's end was judged re-runs its points.
INTERLOCK_GROWTH = "estimates every period from the first window, and at the record's last sample"


class FlutterCampaignError(ValueError):
    """A bad input to the flutter campaign, named before any run."""


def default_controllers() -> list[str]:
    """The open loop and every suppression law of the suite but the opt-in ones (``suppression.OPT_IN``;
    read at call time: the suite grows)."""
    return [OPEN_LOOP, *(n for n in suppression.NAMES if n not in suppression.OPT_IN)]


def controller_list(text: str) -> list[str]:
    """'all', or a comma list of none, suppression names, built-in names and .npz files."""
    items = default_controllers() if text == "all" else [t.strip() for t in text.split(",") if t.strip()]
    if not items or len(set(items)) != len(items):
        raise FlutterCampaignError(f"--controllers {text!r}: give each controller once (none, {', '.join(suppression.NAMES)}, "
                                   "a built-in name or an .npz file; 'all' for none and every suppression law but the opt-in {', '.join(suppression.OPT_IN)})")
    return items


def mode_list(text: str) -> list[str]:
    items = list(wt.MODES) if text == "all" else [t.strip() for t in text.split(",") if t.strip()]
    bad = [m for m in items if m not in wt.MODES]
    if bad or not items or len(set(items)) != len(items):
        raise FlutterCampaignError(f"--modes {text!r}: expected 'all' or a comma list of {', '.join(wt.MODES)}, each once")
    return items


@dataclass(kw_only=True)
class FlutterCampaignSpec:
    """The campaign: ``configs`` x ``modes`` x ``controllers`` (None: ``default_controllers()``)
    into ``out``; ``decay_s`` (s) of free decay per run, ``seed`` of the runs' noise, at most
    ``max_runs`` runs per series, the search up to ``max_factor`` x V_f (m/s); the runs on
    ``workers`` local processes or a Dask ``scheduler``; ``parameters`` / ``configurations``
    files (None: the model's)."""

    out: Path
    configs: list[int] = field(default_factory=lambda: list(range(7)))
    modes: list[str] = field(default_factory=lambda: list(wt.MODES))
    controllers: list[str] | None = None
    decay_s: float = wt.DECAY_S
    seed: int = 1
    max_runs: int = MAX_RUNS
    max_factor: float = MAX_FACTOR
    workers: int | None = None
    scheduler: str | None = None
    parameters: Path | None = None
    configurations: Path | None = None


@dataclass
class Inputs:
    """What every task carries: the files' text (None: the model's own), the controllers by label
    (suite name, built-in name, or a file's bytes), the digests the keys use."""

    parameters_text: str | None
    configurations_text: str | None
    controllers: dict[str, dict]  # label -> {"kind": "suppression"|"builtin"|"file", "arg": str, "bytes": bytes|None, "digest": str}
    configurations: dict[int, dict]  # id -> runs.configuration_dict
    parameters_digest: str
    files_digest: str


def _sha(data: bytes | None) -> str:
    return "model default" if data is None else hashlib.sha256(data).hexdigest()


def check(spec: FlutterCampaignSpec) -> Inputs:
    """Refuse a bad specification (FlutterCampaignError naming the value) before any work."""
    from rig.experiment import RigInputError, check_controller, load_controller
    from rig.experiment.controller import BUILTIN_CONTROLLERS
    from rig.model import configurations as cf, params as pm
    from rig.model.reference import CONFIG_IDS

    configs = list(spec.configs)
    bad = [c for c in configs if c not in CONFIG_IDS]
    if not configs or bad or len(set(configs)) != len(configs):
        raise FlutterCampaignError(f"--configs {configs}: expected configurations 0-6, each once (unknown: {bad})")
    mode_list(",".join(spec.modes))
    if not (isinstance(spec.decay_s, (int, float)) and math.isfinite(spec.decay_s) and spec.decay_s > 0):
        raise FlutterCampaignError(f"--decay {spec.decay_s!r} s: the free decay must be a finite positive time")
    if isinstance(spec.max_runs, bool) or int(spec.max_runs) != spec.max_runs or spec.max_runs < 2:
        raise FlutterCampaignError(f"--max-runs {spec.max_runs!r}: at least 2 runs per series (the first pair)")
    if not (math.isfinite(spec.max_factor) and spec.max_factor >= STABLE_START * MIN_STEP):
        raise FlutterCampaignError(f"maximum speed factor {spec.max_factor!r} x V_f: must be at least {STABLE_START * MIN_STEP:.3g}")
    if isinstance(spec.seed, bool) or int(spec.seed) != spec.seed:
        raise FlutterCampaignError(f"--seed {spec.seed!r}: expected a whole number")
    try:  # the executor's own checks, before the folder is claimed and a cluster started
        if spec.scheduler is not None and spec.workers is not None:
            raise FlutterCampaignError("give --workers or --scheduler, not both")
        if spec.workers is not None:
            executor.check_workers(spec.workers)
        if spec.scheduler is not None:
            executor.check_address(spec.scheduler)
    except (executor.SchedulerError, ValueError) as exc:
        raise FlutterCampaignError(str(exc)) from None
    try:
        ptext = None if spec.parameters is None else Path(spec.parameters).read_text()
        ctext = None if spec.configurations is None else Path(spec.configurations).read_text()
        prm = pm.load(spec.parameters) if spec.parameters else pm.load()
        table = cf.load_all(prm, spec.configurations) if spec.configurations else cf.load_all(prm)
    except (ValueError, OSError) as exc:
        raise FlutterCampaignError(str(exc)) from None
    ctrls = {}
    for item in spec.controllers if spec.controllers is not None else default_controllers():
        if item == OPEN_LOOP or item in suppression.NAMES:
            ctrls[item] = {"kind": "suppression" if item != OPEN_LOOP else "open loop", "arg": item, "bytes": None, "digest": ""}
            continue
        if item not in BUILTIN_CONTROLLERS and not item.endswith(".npz"):
            raise FlutterCampaignError(f"--controllers: unknown controller {item!r}: expected none, a suppression law "
                                       f"({', '.join(suppression.NAMES)}), a built-in ({', '.join(n for n in BUILTIN_CONTROLLERS if n != OPEN_LOOP)}) "
                                       "or an .npz file")
        try:
            c = load_controller(item)
            check_controller(c)
        except (RigInputError, ValueError, OSError) as exc:
            raise FlutterCampaignError(f"--controllers {item!r}: {exc}") from None
        label = getattr(c, "name", item)
        if label in ctrls:
            raise FlutterCampaignError(f"--controllers: two controllers are named {label!r}; rename one")
        builtin = item in BUILTIN_CONTROLLERS
        ctrls[label] = {"kind": "builtin" if builtin else "file", "arg": item, "bytes": None if builtin else Path(item).read_bytes(),
                        "digest": runs.digest(runs.controller_arrays(c))}
    return Inputs(ptext, ctext, ctrls, {c: runs.configuration_dict(cf.get(table, c)) for c in configs},
                  runs.parameters_digest(prm), runs.digest([_sha(None if ptext is None else ptext.encode()),
                                                            _sha(None if ctext is None else ctext.encode())]))


# ------------------------------------------------------------------ worker side

class _Files:
    """The task's files on the worker, in a temporary folder: (parameters, configurations, the
    controller argument run_wind_tunnel takes, the folder)."""

    def __init__(self, task: dict, label: str | None = None):
        self.task, self.label = task, label

    def __enter__(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="flutter_campaign_")
        d = Path(self._tmp.name)
        p = c = None
        if self.task["parameters_text"] is not None:
            (p := d / "parameters.toml").write_text(self.task["parameters_text"])
        if self.task["configurations_text"] is not None:
            (c := d / "configurations.toml").write_text(self.task["configurations_text"])
        arg = None
        if self.label is not None:
            ctrl = self.task["controllers"][self.label]
            arg = ctrl["arg"]
            if ctrl["bytes"] is not None:
                (f := d / "controller.npz").write_bytes(ctrl["bytes"])
                arg = str(f)
        return p, c, arg, d

    def __exit__(self, *exc):
        self._tmp.cleanup()


def _design(label: str, ctrl: dict, arg, em, nominal, density: float, setup, parameters=None, configurations=None):
    """speed -> the loop's controller (None for the open loop), as run_wind_tunnel runs it (the H-infinity
    laws' design uncertainty from the task's ``parameters`` and ``configurations`` files, FS-Hinf's
    design set from ``setup``'s, the ``ironbird.FlutterSetup``)."""
    from rig.aero import robust_suppression
    from rig.experiment import load_controller

    if ctrl["kind"] == "open loop":
        return lambda U: None
    if ctrl["kind"] == "suppression":
        return robust_suppression.schedule(label, em, nominal, density, setup.params, setup.configs, parameters, configurations)
    fixed = load_controller(arg)
    return lambda U: fixed


def predict(task: dict) -> dict:
    """One configuration's predictions {config, v_f (m/s), f_f (Hz), watched, loops: {label:
    (speed m/s or None, frequency Hz or None, status)}}: the p-method's first crossing, each
    loop's sampled closed-loop flutter on the configuration's own aeroelastic model."""
    import rig
    from rig.aero import emulation, ironbird, rfa as rfas, tunnel
    from rig.model import params as pm

    cid = task["config"]
    with _Files(task) as (ppath, cpath, _, _d):
        prm = pm.load(ppath) if ppath else pm.load()
        aero = ironbird.aero_parameters(prm.source)
        density = aero["density"]
        speeds = np.linspace(aero["speed_min"], aero["speed_max"], int(aero["speed_count"]))  # run_wind_tunnel's grid
        setup = ironbird.FlutterSetup(prm, aero, aero["mach"], density, speeds, cpath)
        article = rig.build_article(prm, setup.configuration(cid))
        tm = tunnel.build(setup, cid, article)
        watched = rfas.p_sweep(tm.basis, tm.rfa, density, speeds).first
        if watched is None or watched.kind != "flutter":
            return {"config": cid, "v_f": None, "f_f": None, "watched": "", "loops": {},
                    "error": f"configuration {cid}: the p-method finds no oscillatory instability up to {speeds[-1]:.4g} m/s"}
        out = {"config": cid, "v_f": watched.speed, "f_f": watched.frequency_hz, "watched": watched.name, "loops": {}}
        em = nominal = None
        grid = watched.speed * np.arange(0.8, task["max_factor"] + 1e-9, PREDICTION_STEP)
        for label in task["labels"]:
            ctrl = task["controllers"][label]
            if ctrl["kind"] == "open loop":
                out["loops"][label] = (watched.speed, watched.frequency_hz, "p-method first crossing")
                continue
            em = em or emulation.build(tm, article)
            if ctrl["kind"] == "suppression" and nominal is None:
                nominal = em if cid == 0 else _nominal_model(setup, prm)
            with _Files(task, label) as (_, _, arg, _d2):
                try:
                    v, f = suppression.closed_loop_flutter(em, density, grid, _design(label, ctrl, arg, em, nominal, density, setup, ppath, cpath))
                except (ValueError, TypeError, np.linalg.LinAlgError) as exc:  # a loop the model cannot close (sizes)
                    out["loops"][label] = (None, None, f"no model prediction ({type(exc).__name__}: {exc})")
                    continue
            out["loops"][label] = (v, f, "sampled closed loop" if v is not None else
                                   f"model stable up to {grid[-1]:.4g} m/s")
    return out


def _nominal_model(setup, prm):
    """Configuration 0's emulation model: the nominal design model (``FS-LQG-nominal``)."""
    import rig
    from rig.aero import emulation, tunnel

    article = rig.build_article(prm, setup.configuration(0))
    return emulation.build(tunnel.build(setup, 0, article), article)


def execute_point(task: dict) -> dict:
    """One test point {point (the key's fields), key, files...}: ``run_wind_tunnel`` at one speed;
    returns {summary, h5 (the run's HDF5 bytes, None when it failed)}. A Python error is status
    ``failed: ...`` (the campaign goes on and reports it)."""
    pt, key = task["point"], task["key"]
    t0, c0 = time.perf_counter(), time.process_time()
    h5 = None
    try:
        with _Files(task, pt["controller"]) as (ppath, cpath, arg, d):
            test = wt.run_wind_tunnel(pt["config"], [pt["speed_m_s"]], d / "run", mode=pt["mode"], controller=arg,
                                      decay_s=pt["decay_s"], seed=pt["seed"], record=None, parameters=ppath, configurations=cpath)
            r = test.results[0]
            h5 = next(f for f in r.files if f.suffix == ".h5").read_bytes()
        summary = {"frequency_hz": r.frequency_hz, "damping_ratio": r.damping_ratio, "growth_rate_1_s": r.growth_rate,
                   "status": r.status, "run_status": r.run_status, "watched": test.watched.name}
    except suppression.DesignLimitError as exc:  # the law's own limit: the series ends there
        summary = {"frequency_hz": math.nan, "damping_ratio": math.nan, "growth_rate_1_s": math.nan,
                   "status": f"{DESIGN_LIMIT}: {exc}", "run_status": ""}
    except Exception as exc:  # noqa: BLE001 - reported per point, the campaign goes on
        summary = {"frequency_hz": math.nan, "damping_ratio": math.nan, "growth_rate_1_s": math.nan,
                   "status": f"failed: {type(exc).__name__}: {exc}", "run_status": "", "traceback": traceback.format_exc()}
    # cpu_s: the worker's CPU time, what the run costs on an idle core (wall_s depends on the load)
    summary.update({"key": key, "point": pt, "wall_s": time.perf_counter() - t0, "cpu_s": time.process_time() - c0})
    summary = {k: (float(v) if isinstance(v, (np.floating, float)) else v) for k, v in summary.items()}
    return {"summary": summary, "h5": h5}


# ------------------------------------------------------------------ client side

def point_spec(series: Series, speed: float, spec: FlutterCampaignSpec, inputs: Inputs, seed: int | None = None) -> tuple[dict, str]:
    """(the point's fields, its key) at ``seed`` (None: the campaign's; a vote's runs take others,
    ``flutter_search``)."""
    seed = int(spec.seed if seed is None else seed)
    ctrl = inputs.controllers[series.controller]
    pt = {"kind": "wind-tunnel point", "config": series.config, "configuration": inputs.configurations[series.config],
          "mode": series.mode, "controller": series.controller, "controller_digest": ctrl["digest"], "speed_m_s": float(speed),
          "decay_s": float(spec.decay_s), "seed": seed, "force_lookup": law_on.law_force_lookup(series.controller, series.mode),
          **({} if series.controller == OPEN_LOOP else {"law_verdict": LAW_VERDICT}),
          **({"law_design": LAW_DESIGN[series.controller]} if series.controller in LAW_DESIGN else {}),
          **({"emulation_drive": EMULATION_DRIVE} if series.mode == "emulated" else {}),
          "interlock_growth": INTERLOCK_GROWTH, "parameters_digest": inputs.parameters_digest,
          "files_digest": inputs.files_digest, "rig_version": runs.rig_version(), "format_version": FORMAT_VERSION}
    name = f"cfg{series.config}_{series.mode}_{series.controller}_{speed:.4g}".replace(".", "p") + ("" if seed == spec.seed else f"_s{seed}")
    return pt, f"{name}_{runs.digest(pt)[:16]}"


def manifest(spec: FlutterCampaignSpec, inputs: Inputs) -> dict:
    """The settings every key of the folder shares (``runs.claim_folder``): one folder, one rig
    and run length; the search's limits (--max-runs) may differ between calls, the points are
    keyed by content."""
    return {"kind": "flutter campaign", "decay_s": float(spec.decay_s), "seed": int(spec.seed),
            "parameters_digest": inputs.parameters_digest, "files_digest": inputs.files_digest,
            "search": {"first_pair": FIRST_PAIR, "just_above": JUST_ABOVE, "stable_start": STABLE_START, "steps": [MIN_STEP, MAX_STEP],
                       "tight": TIGHT, "law_on_vote": {"seeds": VOTE_SEEDS, "on": "the first run's growth read from a fit (growing, or "
                       "stopped on the growing-response rule)", "side": "decaying when more records decay than grow; not identified: no vote; "
                       "tie: growing", "rate": "the upper median of the majority's fitted rates"}},
            "format_version": FORMAT_VERSION}


@dataclass
class FlutterCampaignResult:
    spec: FlutterCampaignSpec
    rows: list[tuple]  # HEADER
    points: list[tuple]  # POINT_HEADER
    series: list[Series]
    predictions: dict[int, dict]
    counts: dict  # ran, reused, failed, wall_s
    files: list[Path]
    executor: str


def _task_base(inputs: Inputs, spec: FlutterCampaignSpec) -> dict:
    return {"parameters_text": inputs.parameters_text, "configurations_text": inputs.configurations_text,
            "controllers": inputs.controllers, "max_factor": float(spec.max_factor)}


def _predictions(spec, inputs, pool, root: Path, say) -> dict[int, dict]:
    labels = list(inputs.controllers)
    base = _task_base(inputs, spec)
    tasks, keys, out = [], [], {}
    for c in spec.configs:
        k = runs.digest({"config": inputs.configurations[c], "loops": {n: inputs.controllers[n]["digest"] or n for n in labels},
                         "law_design": {n: LAW_DESIGN[n] for n in labels if n in LAW_DESIGN}, "max_factor": spec.max_factor, "parameters_digest": inputs.parameters_digest,
                         "files_digest": inputs.files_digest, "rig_version": runs.rig_version(), "format_version": FORMAT_VERSION})
        path = root / f"cfg{c}_{k[:16]}.json"
        if path.exists():
            try:
                out[c] = json.loads(path.read_text())
                continue
            except (OSError, json.JSONDecodeError):
                pass
        tasks.append({**base, "config": c, "labels": labels})
        keys.append(path)
    for i, p in pool.run(predict, tasks, names=[k.stem for k in keys]):
        atomic_write_text(keys[i], json.dumps(p, indent=1))
        out[p["config"]] = p
        say(f"predicted configuration {p['config']}: " + ", ".join(
            f"{n} {'-' if v is None else f'{v:.2f} m/s'}" for n, (v, _, _) in p["loops"].items()))
    return out


def _save(store: runs.Store, result: dict) -> dict:
    s = result["summary"]
    if result["h5"] is None:
        return s  # failed: not stored, a rerun tries again
    with atomic_path(store.h5(s["key"])) as tmp:
        tmp.write_bytes(result["h5"])
    atomic_write_text(store.summary_path(s["key"]), json.dumps(s, indent=1, default=str))
    return s


def run_flutter_campaign(spec: FlutterCampaignSpec, progress: Callable[[str], None] | None = None) -> FlutterCampaignResult:
    """Every series' search on the executor, round by round (each round: every series' next
    speeds, the stored ones reused); writes flutter_campaign.csv and wind_tunnel.csv (every point
    of the requested series) under ``spec.out``. Raises FlutterCampaignError, driver.Refused or
    runs.SpecMismatch before any run."""
    say = progress or (lambda text: None)
    inputs = check(spec)
    out = Path(spec.out)
    runs.claim_folder(out, manifest(spec, inputs), "flutter_campaign")
    t0 = time.perf_counter()
    pool = driver.open_executor(spec.workers, spec.scheduler)
    counts = {"ran": 0, "reused": 0, "failed": 0}
    try:
        store = runs.Store(out)
        preds = _predictions(spec, inputs, pool, out / "predictions", say)
        bad = [p["error"] for p in preds.values() if p.get("error")]
        if bad:
            raise FlutterCampaignError("; ".join(bad))
        series = []
        for c in spec.configs:
            p = preds[c]
            for mode in spec.modes:
                for label in inputs.controllers:
                    v, _, why = p["loops"][label]
                    series.append(Series(c, mode, label, p["v_f"], v, v is None and why.startswith("model stable"),
                                         int(spec.max_runs), float(spec.max_factor), seed=int(spec.seed)))
        base = _task_base(inputs, spec)
        while True:
            todo, owners = [], []
            for s in series:
                for v, seed in s.next_runs():
                    pt, key = point_spec(s, v, spec, inputs, seed)
                    stored = store.load(key)
                    if stored is not None:
                        s.points.append(stored)
                        counts["reused"] += 1
                    else:
                        todo.append({**base, "point": pt, "key": key})
                        owners.append(s)
            if not todo:
                if not any(s.next_runs() for s in series):
                    break
                continue
            for i, result in pool.run(execute_point, todo, names=[t["key"] for t in todo]):
                summ = _save(store, result)
                s = owners[i]
                if summ["status"].startswith(DESIGN_LIMIT):
                    s.design_limit = summ["point"]["speed_m_s"]
                elif summ["status"].startswith("failed"):
                    s.failed = f"{summ['point']['speed_m_s']:.4g} m/s: {summ['status']}"
                    counts["failed"] += 1
                else:
                    s.points.append(summ)
                counts["ran"] += 1
                seed = summ["point"]["seed"]
                say(f"cfg {s.config} {s.mode} {s.controller} {summ['point']['speed_m_s']:.3f} m/s"
                    f"{'' if seed == spec.seed else f' (seed {seed}, a vote)'}: {summ['status']}, "
                    f"growth {summ['growth_rate_1_s']:+.4f} 1/s ({summ['wall_s']:.1f} s)")
    finally:
        pool.close()
    counts["wall_s"] = time.perf_counter() - t0
    counts["cpu_s"] = sum(p.get("cpu_s", math.nan) for s in series for p in s.points)  # the requested series' runs, reused ones too
    rows = [s.result() for s in series]
    points = [(s.config, s.mode, s.controller, p["point"]["speed_m_s"], *(_blank(p[k]) for k in ("frequency_hz", "damping_ratio", "growth_rate_1_s")),
               p["status"], p["run_status"], p["key"], seed_of(p, spec.seed)) for s in series
              for p in sorted(s.points, key=lambda q: (speed_of(q), seed_of(q, spec.seed)))]
    files = [write_csv(out / "flutter_campaign.csv", HEADER, rows), write_csv(out / "wind_tunnel.csv", POINT_HEADER, points)]
    where = f"Dask scheduler {spec.scheduler}" if spec.scheduler else f"{pool.workers} worker process(es)"
    return FlutterCampaignResult(spec, rows, points, series, preds, counts, files, where)


def _blank(v):
    return "" if isinstance(v, float) and not math.isfinite(v) else v


def spec_dict(spec: FlutterCampaignSpec) -> dict:
    return {k: (str(v) if isinstance(v, Path) else v) for k, v in asdict(spec).items()}
