"""The campaign driver: the loops (open loop, the suite's designs, controller files), one task
per configuration x signal x loop, the executor, the store, and the run of every task whose
result is not stored yet. ``run_campaign`` is the thesis's campaign; Monte Carlo
(``rig.campaign.montecarlo``) drives the same runs over drawn configurations."""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable

from tqdm import tqdm

from rig.campaign import designs
from rig.campaign import executor as tasks
from rig.campaign import runs
from rig.model import configurations, params


class Refused(ValueError):
    """Input refused before any run."""


@dataclass
class LoopRequest:
    """Which loops to run and on what design model. ``controllers``: suite names and/or ``.npz``
    files (None: the whole suite; []: open loop only)."""

    controllers: list[str] | None = None
    model_source: str = "fe-thesis"
    identified: Path | None = None
    parameters: Path | None = None
    configurations: Path | None = None


@dataclass
class Loops:
    """The loops as run: [(name, DiscreteController or None for the open loop)], the failed
    designs (their causes) and the suite's designs by name."""

    loops: list[tuple[str, object]]
    failed: list[str] = field(default_factory=list)
    designs: dict = field(default_factory=dict)
    full: object = None  # the rig's full model of the nominal configuration, when a design built it
    design_s: dict = field(default_factory=dict)  # wall time (s) of each design
    model_s: float = 0.0  # wall time (s) of the design model's build (before any design)

    @property
    def names(self) -> list[str]:
        return [n for n, _ in self.loops]


def open_executor(workers: int | None, scheduler: str | None) -> tasks.Executor:
    """Refuse bad workers / scheduler at once; returns the started executor (a local cluster
    starts its workers while the controllers are designed)."""
    if scheduler is not None and workers is not None:
        raise Refused("give --workers or --scheduler, not both")
    if workers is None:
        workers = 1 if scheduler is not None else tasks.default_workers()
    try:
        return tasks.Executor(workers, scheduler, warm=runs.warm)
    except (tasks.SchedulerError, ValueError) as exc:
        raise Refused(str(exc)) from None


def load_inputs(request: LoopRequest):
    """(Parameters, {id: Configuration}) from the request's files, or Refused."""
    try:
        prm = params.load(request.parameters)
        configs = configurations.load_all(prm, request.configurations)
    except (ValueError, OSError) as exc:
        raise Refused(str(exc)) from None
    return prm, configs


LoopReady = Callable[[str, object], None]  # (name, DiscreteController or None): a loop is ready to run


def prepare_loops(request: LoopRequest, progress: bool = True, ready: LoopReady | None = None,
                  executor: tasks.Executor | None = None) -> Loops:
    """The open loop, the controller files (refused at once when bad), then the suite's designs
    (a failed design is left out with its cause), ``ready`` called with each loop as soon as it
    is made (a campaign starts its runs meanwhile). On a cluster the design model and each design
    are tasks submitted first, ahead of every run (``designs.PRIORITY``; the designs in parallel
    once the model is built), where its workers see the request's files (``on_workers``);
    otherwise they run here. Nothing is written (``save_loops`` does, once the folder is claimed)."""
    from tqdm import tqdm

    from rig.controllers import suite
    from rig.controllers.sources import ModelError
    from rig.experiment import DiscreteController, RigInputError, check_controller

    ready = ready or (lambda name, c: None)
    submit = executor.submit if on_workers(executor, request) else tasks.submit_here
    items = list(suite.NAMES) if request.controllers is None else request.controllers
    loops: list[tuple[str, object]] = [(runs.OPEN_LOOP, None)]
    for item in (i for i in items if i.endswith(".npz")):  # files first: a bad one is refused before designing
        try:
            c = DiscreteController.load(item)
            check_controller(c)
        except (RigInputError, ValueError) as exc:
            raise Refused(f"--controllers: {exc}") from None
        loops.append((c.name, c))
    names = [i for i in items if not i.endswith(".npz")]
    if names:
        built = submit(designs.design_model, request.model_source, request.identified, request.parameters,
                       request.configurations, priority=designs.PRIORITY + len(names) + 1)
        made_f = [submit(designs.design, n, built, priority=designs.PRIORITY + len(names) - k) for k, n in enumerate(names)]
    for name, c in loops:
        ready(name, c)
    failed, made_designs, full, took, model_s = [], {}, None, {}, 0.0
    if names:
        try:
            _, full, model_s = built.result()
        except (ModelError, ValueError, OSError) as exc:
            raise Refused(f"--model-source {request.model_source}: {exc}") from None
        for name, future in tqdm(list(zip(names, made_f)), desc="designs", unit="controller", leave=False, disable=not progress):
            made, causes, took[name] = future.result()
            if name in causes:
                cause = causes[name]
                failed.append(cause if cause.startswith(name) else f"{name}: {cause}")
                continue
            made_designs[name] = made[name]
            loops.append((name, made[name].discrete()))
            ready(*loops[-1])
    seen = [n for n, _ in loops]
    dup = sorted({n for n in seen if seen.count(n) > 1})
    if dup:
        raise Refused(f"--controllers: two loops are named {', '.join(dup)} (a file's stored name clashes); rename one")
    return Loops(loops, failed, made_designs, full, took, model_s)


def on_workers(executor: tasks.Executor | None, request: LoopRequest) -> bool:
    """Whether the serial work (designs, the Monte Carlo's sweeps) goes to the cluster: a cluster
    whose workers see this machine's files (a local one), or any cluster when the request names
    no file (the installed package's model and configurations, as the runs use)."""
    if executor is None or executor.client is None:
        return False
    return executor.local or (request.identified is None and request.parameters is None and request.configurations is None)


def save_loops(loops: Loops, out: Path) -> None:
    for name, c in loops.loops:
        if c is not None:
            c.save(Path(out) / "controllers" / f"{name}.npz")


def make_tasks(targets, signals, loops: Loops, settings: runs.Settings, prm, modal_frequencies: bool = False) -> list[dict]:
    """One task per configuration x signal x loop (in that nesting order); with
    ``modal_frequencies`` the open-loop task also surveys the article's table modes."""
    return [task for cfg in targets for signal in signals for name, c in loops.loops
            for task in loop_tasks([cfg], [signal], name, c, settings, prm, modal_frequencies)]


def loop_tasks(targets, signals, name: str, controller, settings: runs.Settings, prm, modal_frequencies: bool = False) -> list[dict]:
    """One loop's tasks, configuration x signal."""
    arrays = None if controller is None else runs.controller_arrays(controller)
    return [{"spec": runs.make_spec(cfg, name, controller, signal, settings, prm), "params": prm, "controller": arrays,
             "modal_frequencies": modal_frequencies and controller is None} for cfg in targets for signal in signals]


class Submitter:
    """Starts each loop's runs as the loop is ready (``prepare_loops(ready=submitter)``), on a
    cluster only: its workers run the open loop while this process designs the controllers. In
    this process (one worker) nothing runs before ``run_all``, as before. Runs already stored
    are not submitted."""

    def __init__(self, executor: tasks.Executor, store: runs.Store, targets, signals, settings: runs.Settings, prm,
                 modal_frequencies: bool = False):
        self.batch = executor.batch(runs.execute)
        self.store, self.overlap = store, executor.client is not None
        self.args = (targets, signals, settings, prm, modal_frequencies)
        self.index: dict[str, int] = {}  # run key -> index in the batch
        self.started: float | None = None
        self.loops = 0

    def __call__(self, name: str, controller) -> None:
        if self.overlap:
            targets, signals, settings, prm, mf = self.args
            todo = loop_tasks(targets, signals, name, controller, settings, prm, mf)
            # Waiting runs go in the campaign's order (configuration, signal, loop), not the loops'
            # order of submission: a worker's runs of one configuration stay together (its cached article).
            loop = self.loops = self.loops + 1
            self.submit(todo, [-((c * len(signals) + s) * 1000 + loop) for c in range(len(targets)) for s in range(len(signals))])

    def submit(self, todo: list[dict], priorities: list[int] | None = None) -> None:
        keep = [k for k, t in enumerate(todo) if t["spec"].key not in self.index and self.store.load(t["spec"].key) is None]
        todo, priorities = [todo[k] for k in keep], None if priorities is None else [priorities[k] for k in keep]
        if todo and self.started is None:
            self.started = time.perf_counter()
        for t, i in zip(todo, self.batch.add(todo, names=[t["spec"].key for t in todo], priorities=priorities)):
            self.index[t["spec"].key] = i


def manifest(kind: str, loops: Loops, settings: runs.Settings, prm, model_source: str, **extra) -> dict:
    """What identifies a campaign's results folder (see ``runs.claim_folder``)."""
    return {"kind": kind, **extra,
            "loops": {n: "" if c is None else runs.digest(runs.controller_arrays(c)) for n, c in loops.loops},
            "model_source": model_source, "settings": asdict(settings),
            "parameters_digest": runs.parameters_digest(prm), "failed_designs": loops.failed}


Recorder = Callable[[dict, dict, Path], None]  # (task, result, runs folder): e.g. a Rerun recording


def run_all(specs_tasks: list[dict], store: runs.Store, executor: tasks.Executor, desc: str,
            recorder: Recorder | None = None, submitted: Submitter | None = None) -> tuple[list[dict], dict]:
    """Run the tasks whose results are not stored yet (those ``submitted`` already runs are not
    submitted again); returns (summaries in task order, counts: reused, ran, wall_s from the
    first run's submission, store_s storing the results)."""
    summaries: list[dict | None] = [store.load(t["spec"].key) for t in specs_tasks]
    todo = [i for i, s in enumerate(summaries) if s is None]
    counts = {"reused": len(specs_tasks) - len(todo), "ran": 0, "store_s": 0.0}
    sub = submitted or Submitter(executor, store, [], [], None, None)
    sub.submit([specs_tasks[i] for i in todo])
    where: dict[int, list[int]] = {}  # batch index -> task indices (a repeated specification runs once)
    for i in todo:
        where.setdefault(sub.index[specs_tasks[i]["spec"].key], []).append(i)
    bar = tqdm(total=len(todo), desc=desc, unit="run")
    for j, result in sub.batch:
        if j not in where:
            continue  # submitted early, then not needed (cannot happen with the loops as designed)
        t = time.perf_counter()
        summary = store.save(result)
        counts["store_s"] += time.perf_counter() - t
        for i in where[j]:
            summaries[i] = summary
            if recorder is not None and result["run"] is not None:
                recorder(specs_tasks[i], result, store.runs)
            counts["ran"] += 1
            bar.update(1)
    bar.close()
    counts["wall_s"] = time.perf_counter() - (sub.started or time.perf_counter())
    return summaries, counts


@dataclass(kw_only=True)
class Execution:
    """What a campaign's and a Monte Carlo's runs share: the loops, the run length (s), the seeds,
    and where the runs go (``workers`` local processes or a Dask ``scheduler``)."""

    loops: LoopRequest = field(default_factory=LoopRequest)
    duration_s: float = runs.DURATION_S
    seed: int = 0
    hardware_seed: int = 0
    workers: int | None = None
    scheduler: str | None = None


@dataclass(kw_only=True)
class CampaignSpec(Execution):
    """The thesis's campaign: ``configs`` x ``signals`` x the loops, into ``out``."""

    out: Path
    configs: list[int]
    signals: list[str]


@dataclass
class CampaignResult:
    spec: CampaignSpec
    summaries: list[dict]
    counts: dict
    loops: Loops
    settings: runs.Settings
    params: object
    configurations: dict
    executor: str  # where the runs ran, in words


def run_campaign(spec: CampaignSpec, recorder: Recorder | None = None) -> CampaignResult:
    """Claim ``spec.out`` (refusing a folder of another specification), design the loops, run
    every task not stored yet and return the summaries. Raises Refused (or runs.SpecMismatch)
    before any run; an interrupt keeps the completed runs (a rerun finishes them)."""
    executor = None
    try:
        settings = runs.Settings(duration_s=spec.duration_s, seed=spec.seed, hardware_seed=spec.hardware_seed)
        prm, configs = load_inputs(spec.loops)
        executor = open_executor(spec.workers, spec.scheduler)
        targets, store = [configs[c] for c in spec.configs], runs.Store(spec.out)
        submitter = Submitter(executor, store, targets, spec.signals, settings, prm)
        loops = prepare_loops(spec.loops, ready=submitter, executor=executor)
        todo = make_tasks(targets, spec.signals, loops, settings, prm)
        runs.claim_folder(spec.out, manifest("campaign", loops, settings, prm, spec.loops.model_source, configs=spec.configs,
                                             signals=spec.signals,
                                             configurations={str(c): runs.configuration_dict(configs[c]) for c in spec.configs}),
                          "campaign")
        save_loops(loops, spec.out)
        summaries, counts = run_all(todo, store, executor, "campaign", recorder, submitter)
        counts["start_s"] = executor.start_s
    finally:
        if executor is not None:
            executor.close()
    counts["workers_cpu_s"] = executor.workers_cpu_s
    where = f"Dask scheduler {spec.scheduler}" if spec.scheduler else f"{executor.workers} worker process(es)"
    return CampaignResult(spec, summaries, counts, loops, settings, prm, configs, where)


def failed_runs(summaries: list[dict]) -> list[dict]:
    """The runs that failed (an error, not an interlock abort)."""
    return [s for s in summaries if s["status"].startswith("failed")]
