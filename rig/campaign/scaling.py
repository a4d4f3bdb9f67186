"""What a larger cluster would give a campaign: a list-scheduling simulation from measured costs.

Not a measurement. The model: the design model (``model_s``) and then each loop's design
(``design_s``, one per loop, in parallel once the model is built) are tasks the workers take
before any run (``rig.campaign.designs.PRIORITY``); each loop's runs become ready when its
design is done (the open loop's at once), and ``workers`` single-threaded workers take the ready
tasks, the designs first, then the runs in submission order, each run taking the wall time it
took on one worker (``run_s``). Added: the cluster's start-up (``startup_s``, before a worker
takes anything) and the client's storing of each result (``store_s`` per run, serial, overlapped
with the runs but bounding them from below). It assumes one core per worker, no contention for
memory or the network, and per-run costs that do not change with the cluster's size; it says
what the campaign's structure allows, not what a machine gives.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Simulated:
    workers: int
    wall_s: float
    bound: str  # what limits it: "runs" (all of them over the workers), "design" (a loop's runs after its design) or "store"


def simulate(run_s: list[tuple[int, float]], design_s: list[float], workers: int, startup_s: float = 0.0,
             store_s: float = 0.0, model_s: float = 0.0) -> Simulated:
    """Wall time (s) of the campaign on ``workers``. ``run_s``: (loop index, wall s) per run in
    submission order, loop 0 the open loop (ready at once); ``design_s``: the design time (s) of
    loops 1.., each ready when the design model (``model_s``) is built."""
    if workers < 1:
        raise ValueError(f"workers {workers!r}: expected at least 1")
    start = max(startup_s, 0.0)
    free = [start] * workers
    heapq.heapify(free)
    model_end = start + model_s if design_s else start
    if design_s:
        heapq.heapreplace(free, model_end)  # the design model on the first worker
    designs, ready_at = list(range(1, len(design_s) + 1)), {0: 0.0}
    left, end = list(range(len(run_s))), start  # runs in submission order
    while designs or left:
        t = heapq.heappop(free)
        if designs and t >= model_end:  # a design is taken before any run
            k = designs.pop(0)
            ready_at[k] = t + design_s[k - 1]
            heapq.heappush(free, ready_at[k])
            continue
        i = next((i for i in left if ready_at.get(run_s[i][0], float("inf")) <= t), None)
        if i is not None:
            left.remove(i)
            heapq.heappush(free, t + run_s[i][1])
            end = max(end, t + run_s[i][1])
            continue
        # Nothing ready: this worker waits for the model, or for a design in progress.
        later = ([model_end] if designs else []) + [ready_at[run_s[i][0]] for i in left if run_s[i][0] in ready_at]
        heapq.heappush(free, min(x for x in later if x > t))
    ready = [ready_at[k] for k in range(len(design_s) + 1)]
    storing = start + store_s * len(run_s)
    # What bounds it: from loop k's design on, the runs of loops k.. remain (k = 0: all of them).
    remaining = [[c for j, c in run_s if j >= k] for k in range(len(ready))]
    lower = [max(start, ready[k]) + max(sum(c) / workers, max(c)) if c else 0.0 for k, c in enumerate(remaining)]
    bound = "store" if storing >= end else ("design" if int(np.argmax(lower)) > 0 else "runs")
    return Simulated(workers, max(end, storing), bound)


def amdahl(serial_s: float, parallel_s: float, workers: int) -> float:
    """Amdahl's wall time (s): the serial part plus the parallel part over ``workers``."""
    return serial_s + parallel_s / workers


def folder_costs(folder) -> tuple[list[tuple[int, float]], list[float], list[str], float]:
    """(run_s, design_s, loop names, model_s) of a campaign folder: each stored run's wall time
    (s, as it ran there) and the suite's designs of its loops and their design model, made again
    here and timed (s)."""
    import json
    from pathlib import Path

    from rig.campaign import runs
    from rig.campaign.driver import LoopRequest, prepare_loops
    from rig.controllers import suite

    path = Path(folder) / "campaign.json"
    try:
        manifest = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"--simulate-from {folder}: no readable campaign.json ({exc})") from None
    stored = set(manifest["loops"])  # a sorted mapping: the loops' order is the campaign's (open loop, files, the suite's)
    designed = [n for n in suite.NAMES if n in stored]
    names = [runs.OPEN_LOOP] + sorted(stored - set(designed) - {runs.OPEN_LOOP}) + designed
    loops = prepare_loops(LoopRequest(designed, manifest["model_source"]), progress=False)
    summaries = [json.loads(p.read_text()) for p in sorted((Path(folder) / "runs").glob("*.json"))]
    if not summaries:
        raise ValueError(f"--simulate-from {folder}: no stored runs under runs/")
    run_s = [(names.index(s["spec"]["loop"]), float(s["wall_s"])) for s in summaries]
    return run_s, [loops.design_s.get(n, 0.0) for n in names[1:]], names, loops.model_s


# ------------------------------------------------------------------ what the machine gives

def _step_cpu_s(steps: int, barrier, out) -> None:
    """A process's part of ``co_run``: the nominal article's bare ``mj_step``, ``steps`` of them
    once every process has passed ``barrier``; puts its CPU time (s) on ``out``."""
    import time

    import mujoco

    from rig.model import configurations, params
    from rig.model.build import build_article

    prm = params.load(None)
    article = build_article(prm, configurations.load_all(prm)[0])
    m, d = article.model, mujoco.MjData(article.model)
    d.qpos[:] = article.qpos_eq
    mujoco.mj_step(m, d, nstep=200)  # caches warm before the clock starts
    barrier.wait()
    c = time.process_time()
    mujoco.mj_step(m, d, nstep=steps)
    out.put(time.process_time() - c)


def co_run(workers: int, steps: int = 60_000, repeat: int = 3) -> tuple[float, list[float]]:
    """The machine's own parallel efficiency for this work: CPU time (s) of ``steps`` bare physics
    steps of the nominal article in one process alone, and of each of ``workers`` processes
    stepping at the same time (released together by a barrier; nothing else of the rig runs),
    the best of ``repeat`` tries each (alone: the least time; together: the try of the least
    mean). A process's time grows when the cores share what they run on (caches, memory
    bandwidth, a host's hyperthreads behind a virtual machine's cores), so ``workers`` x alone /
    mean(together) is the speed-up no scheduling can beat on this machine."""
    import multiprocessing

    ctx = multiprocessing.get_context("spawn")

    def once(n: int) -> list[float]:
        out, barrier = ctx.Queue(), ctx.Barrier(n)
        procs = [ctx.Process(target=_step_cpu_s, args=(steps, barrier, out)) for _ in range(n)]
        for p in procs:
            p.start()
        times = [out.get(timeout=600) for _ in procs]
        for p in procs:
            p.join()
        return times

    alone = min(once(1)[0] for _ in range(repeat))
    together = min((once(workers) for _ in range(repeat)), key=lambda t: sum(t))
    return alone, together
