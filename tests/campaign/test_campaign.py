"""The disturbance campaign: estimator, run specifications, executors, resumption, bad input, Monte Carlo."""

import csv
import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy import signal as sps

from checks import check_png, rrd_entity_paths

from rig.campaign import runs as campaign
from rig import cli
from rig.model import configurations
from rig.analysis import disturbance_gain
from rig.experiment import signals

SMALL = ["--configs", "0", "--signals", "white-noise", "--controllers", "LQGF", "--duration", "5", "--plots", "off"]


def read_csv(path: Path) -> list[dict]:
    with path.open() as fh:
        return list(csv.DictReader(fh))


# ---------------------------------------------------------------- the estimator

def _two_mode_system(fs: float):
    """A 2-input, 4-output sum of two resonances (4 Hz at 10 %, 12 Hz at 8 % damping, both wider
    than the estimate's 0.24 Hz lines): discrete filters and the exact FRF on a frequency grid."""
    modes = [(4.0, 0.10, np.array([[1.0, 0.6], [0.8, 0.5], [1.0, 0.6], [0.8, 0.5]])),
             (12.0, 0.08, np.array([[0.5, -0.5], [0.3, -0.2], [-0.5, 0.5], [-0.3, 0.2]]))]
    filters = []
    for f0, z, G in modes:
        w = 2 * np.pi * f0
        b, a = sps.bilinear([w ** 2], [1, 2 * z * w, w ** 2], fs)
        filters.append((b, a, G))

    def respond(u):
        return sum(sps.lfilter(b, a, u, axis=0) @ G.T for b, a, G in filters)

    def exact(f_hz):
        zz = np.exp(2j * np.pi * f_hz / fs)
        H = sum((np.polyval(b, zz) / np.polyval(a, zz))[:, None, None] * G for b, a, G in filters)
        return H

    return respond, exact


def test_white_noise_estimate_matches_the_true_sigma_max():
    fs = 500.0
    respond, exact = _two_mode_system(fs)
    u = np.random.default_rng(1).standard_normal((60 * 500, 2))
    y = respond(u) + 0.01 * np.random.default_rng(2).standard_normal((len(u), 4))
    g = disturbance_gain.estimate(u, y, fs, smooth_bins=1)
    sigma = np.linalg.svd(exact(g.f_hz), compute_uv=False)[:, 0]
    k = (g.f_hz >= 2) & (g.f_hz <= 35)
    assert np.all(g.rank[k] == 2)
    err_db = 20 * np.log10(g.sigma[k] / sigma[k])
    assert np.max(np.abs(err_db)) < 1.0, f"worst error {np.max(np.abs(err_db)):.2f} dB"
    smoothed = disturbance_gain.estimate(u, y, fs)  # the campaign's 3-line moving average
    for band, (lo, hi) in disturbance_gain.BANDS_HZ.items():
        m = (g.f_hz >= lo) & (g.f_hz <= hi)
        true_db = 20 * np.log10(sigma[m].max())
        assert abs(g.norm_db(band) - true_db) < 1.0
        # averaging over 0.73 Hz flattens the 0.8 Hz wide 4 Hz peak: lower, never higher
        assert true_db - 4.0 < smoothed.norm_db(band) < true_db + 0.3


def test_symmetric_drive_gives_the_symmetric_direction_only():
    """One signal on both inputs: rank one, and sigma is the response per volt of the 2-norm of
    the drive, |H [1, 1]| / sqrt 2."""
    fs = 500.0
    respond, exact = _two_mode_system(fs)
    d = np.random.default_rng(3).standard_normal(60 * 500)
    u = np.column_stack([d, d])
    g = disturbance_gain.estimate(u, respond(u), fs, smooth_bins=1)
    k = (g.f_hz >= 2) & (g.f_hz <= 35)
    assert np.all(g.rank[k] == 1)
    want = np.linalg.norm(exact(g.f_hz) @ np.ones(2), axis=1) / np.sqrt(2)
    assert np.max(np.abs(20 * np.log10(g.sigma[k] / want[k]))) < 1.0


def test_moving_average_keeps_levels_at_the_ends():
    x = np.ones((10, 2, 2))
    assert np.allclose(disturbance_gain.moving_average(x, 5), 1.0)
    ramp = np.arange(7.0)
    assert np.allclose(disturbance_gain.moving_average(ramp, 3)[1:-1], ramp[1:-1])
    with pytest.raises(ValueError, match="odd positive"):
        disturbance_gain.moving_average(ramp, 4)


def test_burst_time_scale_puts_the_envelope_at_the_top_frequency():
    a = signals.burst_time_scale(12.0, 40.0)
    assert a * (1 + a * 12.0) == pytest.approx(2 * np.pi * 40.0)
    v = signals.excitation("sym-sine-burst", 12.0, 1.5, time_scale=a)
    tau = a * signals.times(12.0)
    assert np.allclose(v[:, 0], 1.5 * np.sin(np.sin(tau) * tau)) and np.array_equal(v[:, 0], v[:, 1])
    with pytest.raises(ValueError, match="time scale"):
        signals.excitation("asym-sine-burst", 1.0, time_scale=0.0)


# ---------------------------------------------------------------- specifications

def test_run_keys_and_seeds_follow_the_specification(prm, configs):
    s = campaign.Settings()
    a = campaign.make_spec(configs[1], "OL", None, "white-noise", s, prm)
    assert a.key == campaign.make_spec(configs[1], "OL", None, "white-noise", s, prm).key
    other = campaign.make_spec(configs[1], "OL", None, "white-noise", replace(s, amplitude_v={**s.amplitude_v, "white-noise": 0.9}), prm)
    assert other.key != a.key
    assert campaign.make_spec(configs[2], "OL", None, "white-noise", s, prm).key != a.key
    # every loop on one configuration and signal gets the same seed (common random numbers)
    ctrl = campaign.make_spec(configs[1], "LQG", _gain_controller(0.0), "white-noise", s, prm)
    assert ctrl.seed == a.seed and ctrl.key != a.key
    assert campaign.make_spec(configs[1], "OL", None, "sym-sine-burst", s, prm).seed != a.seed
    with pytest.raises(ValueError, match="unknown signal"):
        campaign.make_spec(configs[1], "OL", None, "gust", s, prm)
    with pytest.raises(ValueError, match="duration"):
        campaign.Settings(duration_s=2.0)


def test_a_run_that_fails_is_reported_not_stored(prm, configs, tmp_path):
    spec = replace(campaign.make_spec(configs[0], "OL", None, "white-noise", campaign.Settings(), prm), signal="gust")
    result = campaign.execute({"spec": spec, "params": prm, "controller": None})
    s = result["summary"]
    assert s["status"].startswith("failed: ValueError: unknown signal 'gust'") and "Traceback" in s["traceback"]
    assert all(np.isnan(v) for v in s["norms_db"].values())
    store = campaign.Store(tmp_path)
    store.save(result)
    assert store.load(spec.key) is None and not (tmp_path / "runs").exists()


def test_random_configurations_are_reproducible_and_within_the_real_ranges(prm, configs):
    a = configurations.random_configurations(configs, prm, 20, seed=7)
    assert a == configurations.random_configurations(configs, prm, 20, seed=7)
    assert a != configurations.random_configurations(configs, prm, 20, seed=8)
    r = configurations.sandbag_ranges(configs)
    for c in a:
        for b in c.sandbags:
            assert r["span"][0] - 1e-4 <= b.span <= r["span"][1] + 1e-4
            assert r["chord_fraction"][0] - 1e-4 <= b.chord_fraction <= r["chord_fraction"][1] + 1e-4
            assert configurations.MIN_DRAWN_KG <= b.mass <= r["mass"][1] + 1e-4
    assert len({c.id for c in a}) == 20


def _gain_controller(gain_n_per_in_s2: float):
    from rig.experiment import DiscreteController

    return DiscreteController(np.zeros((1, 1)), np.zeros((1, 4)), np.zeros((2, 1)), gain_n_per_in_s2 * np.ones((2, 4)),
                              0.002, name=f"gain{gain_n_per_in_s2:g}", output_unit="N")


# ---------------------------------------------------------------- the command

@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    assert cli.main(["campaign", "--out", str(out), "--workers", "1"] + SMALL) == 0
    return out


def test_campaign_writes_the_norm_table(serial):
    rows = read_csv(serial / "hinf_norms.csv")
    assert list(rows[0]) == ["config", "controller", "signal", "band", "norm_db", "status"]
    assert {(r["controller"], r["band"]) for r in rows} == {(c, b) for c in ("OL", "LQGF") for b in ("2-6", "2-16", "2-35")}
    assert all(r["status"] == "ok" and r["signal"] == "white-noise" for r in rows)
    norms = {(r["controller"], r["band"]): float(r["norm_db"]) for r in rows}
    # the widest band holds the others: its norm can only be larger
    assert norms[("OL", "2-35")] >= norms[("OL", "2-16")] >= norms[("OL", "2-6")] > 0
    md = (serial / "hinf_tables.md").read_text()
    assert "2-6 Hz OL" in md and "2-35 Hz LQGF" in md and "dB re 1 (in/s^2)/V" in md
    assert (serial / "controllers" / "LQGF.npz").exists()
    h5 = sorted((serial / "runs").glob("*.h5"))
    assert len(h5) == 2 and len(list((serial / "runs").glob("*.json"))) == 2
    assert not list(serial.rglob("*.partial"))
    umask = os.umask(0)
    os.umask(umask)
    for p in (serial / "hinf_norms.csv", serial / "report.md", h5[0]):  # ordinary files, not mkstemp's private ones
        assert p.stat().st_mode & 0o777 == 0o666 & ~umask


def test_rerun_reuses_every_completed_run(serial, capsys):
    before = {p.name: p.stat().st_mtime_ns for p in (serial / "runs").glob("*.json")}
    assert cli.main(["campaign", "--out", str(serial), "--workers", "1"] + SMALL) == 0
    assert "0 ran" in capsys.readouterr().out
    assert before == {p.name: p.stat().st_mtime_ns for p in (serial / "runs").glob("*.json")}


def test_dask_cluster_gives_identical_tables(serial, tmp_path):
    """A Dask cluster of two workers on the loopback address, reached through --scheduler."""
    from rig.campaign.executor import local_cluster

    cluster, client = local_cluster(2)
    try:
        out = tmp_path / "dask"
        assert cli.main(["campaign", "--out", str(out), "--scheduler", cluster.scheduler_address] + SMALL) == 0
    finally:
        client.close()
        cluster.close()
    _same_results(out, serial)


def _same_results(out, serial):
    """The same table, controller files and run keys as the serial campaign's."""
    assert (out / "hinf_norms.csv").read_text() == (serial / "hinf_norms.csv").read_text()
    assert (out / "controllers" / "LQGF.npz").read_bytes() == (serial / "controllers" / "LQGF.npz").read_bytes()
    assert sorted(p.name for p in (out / "runs").glob("*.json")) == sorted(p.name for p in (serial / "runs").glob("*.json"))


def test_a_local_cluster_designs_on_its_workers_with_identical_results(serial, tmp_path):
    """Two local workers (--workers 2): the design model and the design are tasks on the workers,
    ahead of the open loop's run; the controller file, run keys and table are the serial ones."""
    out = tmp_path / "local"
    assert cli.main(["campaign", "--out", str(out), "--workers", "2"] + SMALL) == 0
    _same_results(out, serial)


def test_a_lost_worker_costs_time_not_results(serial, tmp_path):
    """A worker killed in the middle of a run: Dask reruns its task elsewhere, the tables are the same."""
    import threading

    from rig.campaign.executor import local_cluster

    cluster, client = local_cluster(2)
    out, result = tmp_path / "lost", {}
    try:
        pids = client.run(os.getpid)
        job = threading.Thread(target=lambda: result.update(rc=cli.main(
            ["campaign", "--out", str(out), "--scheduler", cluster.scheduler_address] + SMALL)))
        job.start()
        # Wait for the event, a worker executing a run (not merely holding a queued task).
        executing = lambda dask_worker: len(dask_worker.state.executing)  # noqa: E731
        deadline = time.monotonic() + 60
        busy = []
        while time.monotonic() < deadline and not busy:
            busy = [w for w, n in client.run(executing).items() if n]
            time.sleep(0.05)
        assert busy, "no run started on a worker"
        os.kill(pids[busy[0]], signal.SIGKILL)
        job.join(timeout=180)
        assert pids[busy[0]] not in client.run(os.getpid).values()  # that process is gone (its nanny starts another)
    finally:
        client.close()
        cluster.close()
    assert result.get("rc") == 0
    assert (out / "hinf_norms.csv").read_text() == (serial / "hinf_norms.csv").read_text()


def test_killed_campaign_resumes_with_only_the_missing_runs(tmp_path):
    out = tmp_path / "killed"
    args = [sys.executable, "-m", "rig.experiments.campaign", "--out", str(out), "--workers", "1", "--configs", "0,1",
            "--signals", "white-noise,sym-sine-burst", "--controllers", "none", "--duration", "5", "--plots", "off"]
    root = Path(__file__).resolve().parents[2]
    proc = subprocess.Popen(args, cwd=root, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list((out / "runs").glob("*.json"))) < 1:
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    done = {p.name: p.stat().st_mtime_ns for p in (out / "runs").glob("*.json")}
    assert 1 <= len(done) < 4, f"{len(done)} runs were complete when the campaign was killed"
    res = subprocess.run(args, cwd=root, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert f"{4 - len(done)} ran" in res.stdout and f"{len(done)} reused" in res.stdout
    assert all((out / "runs" / n).stat().st_mtime_ns == t for n, t in done.items())
    assert len(read_csv(out / "hinf_norms.csv")) == 4 * 3
    assert not list(out.rglob("*.partial"))


def test_an_aborted_run_is_recorded_and_the_campaign_goes_on(tmp_path):
    """Positive acceleration feedback of 2 N per in/s^2 drives the article into the interlock."""
    path = _gain_controller(2.0).save(tmp_path / "unstable.npz")
    out = tmp_path / "abort"
    assert cli.main(["campaign", "--out", str(out), "--workers", "1", "--configs", "0", "--signals", "white-noise",
                     "--controllers", str(path), "--duration", "5", "--plots", "off"]) == 0
    status = {r["controller"]: r["status"] for r in read_csv(out / "hinf_norms.csv")}
    assert status["OL"] == "ok" and status["gain2"].startswith("aborted: ")
    assert all(r["norm_db"] == "" for r in read_csv(out / "hinf_norms.csv") if r["controller"] == "gain2")
    assert "Runs that did not complete" in (out / "report.md").read_text()


def test_rerun_recordings_on_request(tmp_path):
    out = tmp_path / "rrd"
    assert cli.main(["campaign", "--out", str(out), "--workers", "1", "--configs", "0", "--signals", "white-noise",
                     "--controllers", "none", "--duration", "5", "--plots", "off", "--rerun", "save"]) == 0
    (rrd,) = (out / "runs").glob("*.rrd")
    assert rrd.stem == next((out / "runs").glob("*.h5")).stem
    paths = rrd_entity_paths(rrd)  # the article and the signals, read with Rerun's own reader
    expected = {f"/rig/accelerometers/accel_{i}/accel_in_s2" for i in range(1, 5)} | {
        "/rig/stingers/gust_left/drive_v", "/rig/stingers/gust_right/drive_v", "/rig/bodies/wing_left_10", "/rig/bodies/wing_right_10"}
    assert expected <= paths, sorted(expected - paths)


# ---------------------------------------------------------------- bad input

@pytest.mark.parametrize("flag,value,message", [
    ("--configs", "9", "unknown configuration 9"),
    ("--controllers", "PID", "neither a controller of the suite"),
    ("--signals", "gust", "unknown signal 'gust'"),
])
def test_unknown_names_are_refused(tmp_path, capsys, flag, value, message):
    with pytest.raises(SystemExit) as exc:
        cli.main(["campaign", "--out", str(tmp_path / "x"), flag, value])
    assert exc.value.code == 2 and message in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_a_controller_file_that_does_not_load_is_refused(tmp_path, capsys):
    bad = tmp_path / "broken.npz"
    bad.write_bytes(b"not a zip archive")
    assert cli.main(["campaign", "--out", str(tmp_path / "x"), "--controllers", str(bad), "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert "broken.npz" in err
    assert not list((tmp_path / "x").glob("runs/*"))


def test_an_unreachable_scheduler_fails_within_seconds(tmp_path, capsys):
    # The bound is the connection's own timeout (said in the message), not a wall clock here.
    from rig.campaign.executor import CONNECT_TIMEOUT_S

    assert cli.main(["campaign", "--out", str(tmp_path / "x"), "--scheduler", "tcp://127.0.0.1:9"] + SMALL) == 2
    assert f"not reachable within {CONNECT_TIMEOUT_S:g} s" in capsys.readouterr().err
    assert cli.main(["campaign", "--out", str(tmp_path / "x"), "--scheduler", "127.0.0.1"] + SMALL) == 2
    assert "expected a Dask scheduler address" in capsys.readouterr().err


def test_a_campaign_folder_simulates_larger_clusters(serial, tmp_path, capsys):
    assert cli.main(["bench-campaign", "--simulate-from", str(serial), "--simulate", "1,2"]) == 0
    out = capsys.readouterr().out
    assert "SIMULATED, not measured" in out and "2 stored runs" in out and "| 2 |" in out and "LQGF" in out
    assert cli.main(["bench-campaign", "--simulate-from", str(tmp_path)]) == 2
    assert "no readable campaign.json" in capsys.readouterr().err
    assert cli.main(["bench-campaign", "--parameters", str(tmp_path / "none.toml"), "--samples", "0"]) == 2
    assert "--parameters" in capsys.readouterr().err


def test_the_benchmark_repeats_its_rounds_and_prints_the_medians(capsys):
    """--repeat: the whole sequence again (each round's cluster from a cold fork server), one row per
    round and executor, the medians of the speed-up and of the Monte Carlo's rate."""
    from rig.campaign import executor

    args = ["bench-campaign", "--configs", "0", "--controllers", "none", "--duration", "5", "--samples", "1",
            "--workers", "1,2", "--repeat", "2"]
    assert cli.main(args) == 0
    out = capsys.readouterr().out
    assert all(f"{what} round {r}" in out for r in (1, 2) for what in ("(in process)", "(local Dask cluster)", "2 workers"))
    assert "2 workers over 1, 2 rounds: median" in out and "Monte Carlo runs/min, 2 rounds: median" in out
    assert "in every round identical: True" in out
    executor.stop_forkserver()
    executor.stop_forkserver()  # stopping a stopped one is harmless


def test_the_machines_ceiling_is_measured_on_separate_processes():
    from rig.campaign.scaling import co_run

    alone, together = co_run(2, steps=2000, repeat=1)
    assert alone > 0 and len(together) == 2 and all(t > 0 for t in together)
    assert 0.2 < alone / (sum(together) / 2) < 5  # the same work: comparable times, whatever the machine


def test_a_folder_of_another_specification_is_refused(serial, capsys):
    before = sorted(p.name for p in (serial / "runs").iterdir())
    ctrl = (serial / "controllers" / "LQGF.npz").read_bytes()
    for other in (["--seed", "5"], ["--model-source", "analytic"]):
        assert cli.main(["campaign", "--out", str(serial), "--workers", "1"] + SMALL + other) == 2
        err = capsys.readouterr().err
        assert "another specification" in err and ("settings" in err or "loops" in err)
    assert sorted(p.name for p in (serial / "runs").iterdir()) == before
    assert (serial / "controllers" / "LQGF.npz").read_bytes() == ctrl  # the folder's controllers stay


# ---------------------------------------------------------------- Monte Carlo

MC_SMALL = ["montecarlo", "--samples", "2", "--controllers", "LQGF", "--duration", "5", "--plots", "off"]


@pytest.fixture(scope="module")
def mc_serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("mc")
    assert cli.main(MC_SMALL + ["--out", str(out), "--workers", "1"]) == 0
    return out


def test_montecarlo_reports_distributions_and_margins(mc_serial):
    out = mc_serial
    rows = read_csv(out / "montecarlo.csv")
    assert len(rows) == 2 * 2 * 3 and {r["draw"] for r in rows} == {"0", "1"}
    summary = {(r["controller"], r["band"]): r for r in read_csv(out / "montecarlo_summary.csv")}
    s = summary[("LQGF", "2-16")]
    assert int(s["completed"]) == 2 and 0.0 <= float(s["fraction_improves_on_ol"]) <= 1.0
    assert float(s["predicted_delta_min"]) < 0 < float(s["predicted_delta_max"])
    # The prediction is scored against the rig: the draws whose run completed as predicted.
    mine = [r for r in rows if r["controller"] == "LQGF" and r["band"] == "2-16"]
    right = [(r["inside_predicted_margin"] == "True") == (r["status"] == "ok") for r in mine]
    assert [r["predicted_correctly"] == "True" for r in mine] == right
    assert float(s["fraction_predicted_correctly"]) == pytest.approx(np.mean(right))
    deltas = [float(r["fitted_delta"]) for r in rows if r["controller"] == "LQGF"]
    assert all(np.isfinite(deltas)) and len(set(deltas)) == 2  # one fitted delta per draw
    draws = read_csv(out / "draws.csv")
    assert len(draws) == 2 and "bending_1_sym_hz" in draws[0]
    assert json.loads((out / "montecarlo.json").read_text())["samples"] == 2


def test_montecarlo_on_a_cluster_gives_identical_tables(mc_serial, tmp_path):
    """Two workers: the design, the uncertainty survey and the margin sweep are tasks on the
    workers ahead of the runs (the open loop's runs start meanwhile); the tables are those of one
    worker."""
    out = tmp_path / "mc2"
    assert cli.main(MC_SMALL + ["--out", str(out), "--workers", "2"]) == 0
    for name in ("montecarlo.csv", "montecarlo_summary.csv", "draws.csv"):
        assert (out / name).read_text() == (mc_serial / name).read_text(), name
    assert (out / "controllers" / "LQGF.npz").read_bytes() == (mc_serial / "controllers" / "LQGF.npz").read_bytes()
    assert sorted(p.name for p in (out / "runs").glob("*.json")) == sorted(p.name for p in (mc_serial / "runs").glob("*.json"))


@pytest.mark.slow
def test_full_campaign(tmp_path):
    """The README's main job in full: 7 configurations x 3 signals x 8 loops (about 3.5 min on 2 cores).
    The open loop completes everywhere; every other run is ok or aborted by the interlock."""
    out = tmp_path / "full"
    assert cli.main(["campaign", "--out", str(out)]) == 0
    rows = read_csv(out / "hinf_norms.csv")
    assert len(rows) == 7 * 3 * 8 * 3
    assert {r["config"] for r in rows} == {str(c) for c in range(7)}
    assert all(r["status"] == "ok" and float(r["norm_db"]) > 0 for r in rows if r["controller"] == "OL")
    assert all(r["status"] == "ok" or r["status"].startswith("aborted: ") for r in rows)
    assert len(list((out / "runs").glob("*.h5"))) == 168
    for sig in campaign.SIGNALS:
        check_png(out / f"range_{sig}.png")
        check_png(out / f"change_{sig}.png")
    # The thesis's hardware record (72 runs, every one completed on the article): on the rig all
    # complete but LQ and LQF on the nominal configuration, unstable in the out-of-table second
    # torsion pair (docs/closed_loop_fidelity.md); the report names each one's frequency and cause.
    thesis = {(c, loop) for c in range(7) for loop in ("LQG", "LQGF", "MS")} | {(0, loop) for loop in ("LQ", "LQF", "InvSens")}
    incomplete = {(int(r["config"]), r["controller"]) for r in rows
                  if (int(r["config"]), r["controller"]) in thesis and r["status"] != "ok"}
    assert incomplete == {(0, "LQ"), (0, "LQF")}, incomplete
    report = (out / "report.md").read_text()
    assert "| 0 | LQ | white-noise | aborted: " in report and "in the out-of-table 3" in report
    assert "Predictions, not reproductions." in report
