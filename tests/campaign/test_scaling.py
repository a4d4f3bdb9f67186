"""Scaling: parts reused across builds, tasks added in parts, loops started as they are made, the
Monte Carlo on a cluster, and the cluster simulation."""

import numpy as np
import pytest

from rig.campaign import designs, driver, runs, scaling
from rig.campaign.executor import Executor, local_cluster, submit_here
from rig.model import configurations, geometry, params
from rig.model.build import build_article

PARTS = ("tapered_plate", "edge_flange", "box_tube", "centred_tube", "plate", "round_tube")


@pytest.fixture(scope="module")
def prm():
    return params.load(None)


def _arrays(model) -> dict:
    out = {}
    for k in dir(model):
        if not k.startswith("_") and isinstance(v := getattr(model, k, None), np.ndarray):
            out[k] = v.copy()
    return out


def test_reused_parts_give_the_article_of_a_fresh_build(prm, monkeypatch):
    """A Monte Carlo's builds reuse the sheet-metal parts (they do not depend on the sandbags): the
    compiled model, its equilibrium, table-mode frequencies and a run are those of a build that
    makes every part anew."""
    configs = configurations.load_all(prm, None)
    draw = configurations.random_configurations(configs, prm, 1, seed=7)[0]
    for part in PARTS:
        getattr(geometry, part).cache_clear()
    build_article(prm, configs[0])  # fills the memo with the parts
    reused = build_article(prm, draw)
    with monkeypatch.context() as m:
        for part in PARTS:
            m.setattr(geometry, part, getattr(geometry, part).__wrapped__)  # no memo: every part made anew
        fresh = build_article(prm, draw)
    a, b = _arrays(reused.model), _arrays(fresh.model)
    assert a.keys() == b.keys() and len(a) > 50
    assert [k for k in a if not np.array_equal(a[k], b[k], equal_nan=True)] == []
    assert np.array_equal(reused.qpos_eq, fresh.qpos_eq)
    assert runs.table_frequencies(reused) == runs.table_frequencies(fresh)
    from rig.experiment import Rig

    volts = runs.Settings(duration_s=4.1).signal_volts("white-noise", 3)[:500]
    r1, r2 = (Rig(art).run(volts, None, seed=3) for art in (reused, fresh))
    assert np.array_equal(r1["accel_in_s2"], r2["accel_in_s2"])


def test_a_reused_part_is_a_copy_the_caller_may_change():
    m1 = geometry.plate((0.1, 0.2, 0.003), (0.0, 0.0, 0.0))
    m1.apply_translation((1.0, 0.0, 0.0))
    m2 = geometry.plate((0.1, 0.2, 0.003), (0.0, 0.0, 0.0))
    assert abs(float(m2.vertices[:, 0].mean())) < 1e-12


def _twice(x):
    return 2 * x


def test_a_batch_takes_tasks_in_parts():
    with Executor(1) as ex:  # in this process: nothing runs before the batch is iterated
        batch = ex.batch(_twice)
        assert list(batch.add([1, 2])) == [0, 1] and list(batch.add([5])) == [2]
        assert sorted(batch) == [(0, 2), (1, 4), (2, 10)]
    cluster, client = local_cluster(2)
    try:
        ex = Executor(1)
        ex.client = client  # the same Batch on a cluster
        batch = ex.batch(_twice)
        batch.add([1, 2], names=["a", "b"])
        batch.add([5, 7])  # no names: Dask's own keys, distinct from the first part's
        assert sorted(batch) == [(0, 2), (1, 4), (2, 10), (3, 14)]
    finally:
        client.close()
        cluster.close()


def test_loops_are_announced_as_they_are_made():
    """The open loop first (its runs start at once on a cluster), then each design when it is made."""
    seen = []
    loops = driver.prepare_loops(driver.LoopRequest(["LQGF"]), progress=False, ready=lambda n, c: seen.append((n, c)))
    assert [n for n, _ in seen] == ["OL", "LQGF"] and seen[0][1] is None and seen[1][1] is loops.loops[1][1]
    assert loops.full is not None and set(loops.design_s) == {"LQGF"}


def _fails(x):
    raise ValueError(f"bad {x}")


def test_a_task_here_raises_where_a_future_would():
    done = submit_here(_twice, 4)
    assert submit_here(_twice, done).result() == 16  # a task's result as another's argument, as on a cluster
    bad = submit_here(_fails, 1)
    with pytest.raises(ValueError, match="bad 1"):
        bad.result()
    with pytest.raises(ValueError, match="bad 1"):
        submit_here(_twice, bad).result()


def test_designs_and_sweeps_on_workers_are_those_of_this_process(prm):
    """The design model, the designs and the Monte Carlo's uncertainty and margin sweeps as tasks on
    a local cluster (workers forked from a fork server, one BLAS thread each, as here): the same
    bits. A worker starts with empty caches, whatever this process built."""
    request = driver.LoopRequest(["LQGF", "InvSens"])
    here = driver.prepare_loops(request, progress=False)
    surveyed = designs.uncertainty(None, None)
    swept = {n: designs.margins(n, d, surveyed) for n, d in here.designs.items()}
    runs.article_for(prm, configurations.load_all(prm)[1])  # in this process's cache before the cluster starts
    assert runs._ARTICLES
    with Executor(2, warm=runs.warm) as ex:
        assert ex.local
        for f in ex._warming:
            f.result()
        assert set(ex.client.run(lambda: len(runs._ARTICLES)).values()) == {0}
        there = driver.prepare_loops(request, progress=False, executor=ex)
        surveyed_f = ex.submit(designs.uncertainty, None, None, priority=designs.PRIORITY)
        swept_there = {n: ex.submit(designs.margins, n, d, surveyed_f).result() for n, d in there.designs.items()}
        U, full = surveyed_f.result()
    assert there.names == here.names == ["OL", "LQGF", "InvSens"]
    for (n, a), (_, b) in zip(here.loops[1:], there.loops[1:]):
        for m in "ABCD":
            assert np.array_equal(getattr(a, m), getattr(b, m)), (n, m)
        assert runs.digest(runs.controller_arrays(a)) == runs.digest(runs.controller_arrays(b))
    assert all(np.array_equal(getattr(here.full, k), getattr(there.full, k)) for k in ("frequencies_hz", "damping_matrix", "v_in", "v_out"))
    assert U == surveyed[0] and np.array_equal(full.frequencies_hz, surveyed[1].frequencies_hz)
    assert swept_there == swept
    assert set(there.design_s) == {"LQGF", "InvSens"} and all(t > 0 for t in there.design_s.values())


def test_controllers_are_rebuilt_once_per_process():
    c = driver.prepare_loops(driver.LoopRequest(["LQGF"]), progress=False).loops[1][1]
    arrays = runs.controller_arrays(c)
    k1 = runs.controller_for(arrays)
    assert runs.controller_for(dict(arrays)) is k1 and runs.controller_for(None) is None
    assert np.array_equal(k1.A, c.A) and k1.name == c.name


def test_the_simulated_cluster_schedules_the_runs():
    run_s = [(0, 1.0)] * 4 + [(1, 2.0)] * 4  # open loop ready at once, loop 1 after its 3 s design
    one = scaling.simulate(run_s, [3.0], 1)
    assert one.wall_s == pytest.approx(15.0) and one.bound == "runs"  # the design, 4 x 1 s, then 4 x 2 s
    two = scaling.simulate(run_s, [3.0], 2)
    assert two.wall_s == pytest.approx(3.0 + 1.0 + 4.0)  # one worker designs while the other runs the open loop
    assert two.bound == "design"
    many = scaling.simulate(run_s, [3.0], 64, startup_s=0.5)
    assert many.wall_s == pytest.approx(5.5) and many.bound == "design"  # the start, the design and one run
    modelled = scaling.simulate(run_s, [3.0, 3.0], 64, model_s=1.0)
    assert modelled.wall_s == pytest.approx(1.0 + 3.0 + 2.0)  # the designs in parallel after the model
    waits = scaling.simulate([(1, 2.0)] * 2, [3.0], 2, model_s=1.0)
    assert waits.wall_s == pytest.approx(1.0 + 3.0 + 2.0)  # the second worker waits for the model, then the design
    stored = scaling.simulate(run_s, [0.0], 64, store_s=1.0)
    assert stored.wall_s == pytest.approx(8.0) and stored.bound == "store"
    assert scaling.amdahl(2.0, 8.0, 4) == pytest.approx(4.0)
    with pytest.raises(ValueError, match="workers 0"):
        scaling.simulate(run_s, [3.0], 0)
