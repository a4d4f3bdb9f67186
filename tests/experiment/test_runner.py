"""The rig's 500 Hz DAQ loop, its test signals, and runs recorded to HDF5 and Rerun (issue 3).

Runs on the nominal article as the parameter file builds it. ``IRONBIRD_TEST_TIMESTEP`` (s),
when set, overrides the physics step: a diagnostic for a model that is not stable at its own
step (the interlock then aborts every run, and these tests say so).
"""

import dataclasses
import math
import os
import subprocess
from pathlib import Path

import h5py
import mujoco
import numpy as np
import pytest
from rerun.chunk import RrdReader

from checks import RERUN_CLI, check_rrd, rrd_series_names, rrd_verify

from rig import experiment
from rig.hardware import accelerometers, actuators, daq, gauges
from rig.model import configurations, params
from rig.experiment import h5, mujoco_warnings, signals
from rig.report import live
from rig.model.article import STINGERS
from rig.model.build import build_article
from rig.experiments import run as run_cli

RATE = daq.SAMPLE_RATE_HZ


def _params():
    prm = params.load()
    if os.environ.get("IRONBIRD_TEST_TIMESTEP"):
        prm = prm.replace({("simulation", "timestep"): float(os.environ["IRONBIRD_TEST_TIMESTEP"])})
    return prm


def _timestep_option() -> list[str]:
    step = os.environ.get("IRONBIRD_TEST_TIMESTEP")
    return ["--timestep", step] if step else []


@pytest.fixture(scope="module")
def article():
    prm = _params()
    return build_article(prm, configurations.load_all(prm)[0])


@pytest.fixture(scope="module")
def rig(article):
    return experiment.Rig(article)


@pytest.fixture(scope="module")
def chirp_run(rig):
    volts = signals.excitation("chirp", 1.0, 1.0, input="both")
    return volts, rig.run(volts, seed=3, metadata={"excitation": "chirp"})


def _static_gain(g: float, output_unit="V") -> experiment.DiscreteController:
    """u = g (y1, y3): a 0-state controller, aileron_left from accel 1, aileron_right from accel 3."""
    D = np.zeros((2, 4))
    D[0, 0] = D[1, 2] = g
    return experiment.DiscreteController(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros((2, 0)), D, 1 / RATE, name="gain", output_unit=output_unit)


# ------------------------------------------------------------------------------ signals

def test_signal_shapes_and_seeds():
    for name in signals.EXCITATIONS:
        x = signals.excitation(name, 1.0, 2.0)
        assert x.shape == (500, 2), name
        peak = 2.0 if name != "white-noise" else 2.0 * 5  # white noise: amplitude is the standard deviation
        assert 0.5 < np.max(np.abs(x)) <= peak + 1e-12, name
    t = signals.times(1.0)
    np.testing.assert_allclose(np.diff(t), 1 / RATE)
    sym = signals.excitation("sym-sine-burst", 2.0)
    np.testing.assert_allclose(sym[:, 0], np.sin(np.sin(signals.times(2.0)) * signals.times(2.0)))
    np.testing.assert_array_equal(sym[:, 0], sym[:, 1])
    asym = signals.excitation("asym-sine-burst", 2.0)
    t2 = signals.times(2.0)
    np.testing.assert_allclose(asym[:, 1], np.sin(np.sin(t2) * (t2 + np.pi)))
    for one, idle in (("1", 1), ("2", 0)):
        for name in ("chirp", "white-noise", "step", "sine-dwell"):
            x = signals.excitation(name, 0.5, input=one)
            assert np.all(x[:, idle] == 0) and np.any(x[:, 1 - idle] != 0), (name, one)
    a, b = signals.excitation("white-noise", 4.0, seed=7), signals.excitation("white-noise", 4.0, seed=7)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, signals.excitation("white-noise", 4.0, seed=8))
    assert abs(a.std() - 1.0) < 0.05 and abs(np.corrcoef(a.T)[0, 1]) < 0.1  # N(0, 1), independent inputs
    step = signals.excitation("step", 1.0, 3.0, start_s=0.2)
    assert np.all(step[:100] == 0) and np.all(step[100:] == 3.0)
    dwell = signals.excitation("sine-dwell", 2.0, frequency_hz=10.0)
    assert np.sum(np.diff(np.sign(dwell[1:, 0])) > 0) in (19, 20)  # 10 Hz for 2 s
    chirp = signals.excitation("chirp", 10.0, f0_hz=1.0, f1_hz=40.0)
    half = len(chirp) // 2  # instantaneous frequency 20.5 Hz at mid-run: about 2 rising zero crossings per 0.1 s
    assert 18 <= np.sum(np.diff(np.sign(chirp[half - 25:half + 25, 0])) > 0) * 10 <= 22


def test_signal_refusals():
    with pytest.raises(ValueError, match=r"unknown excitation 'gust'.*chirp.*sine-dwell"):
        signals.excitation("gust", 1.0)
    with pytest.raises(ValueError, match="duration -1.0 s"):
        signals.excitation("chirp", -1.0)
    with pytest.raises(ValueError, match="input '3'"):
        signals.excitation("chirp", 1.0, input="3")
    with pytest.raises(ValueError, match="drives both"):
        signals.excitation("sym-sine-burst", 1.0, input="1")
    with pytest.raises(ValueError, match="takes no option f0_hz"):
        signals.excitation("step", 1.0, f0_hz=3.0)


# ------------------------------------------------------------------------------ runs

def test_article_steps_stably_at_its_physics_step(rig):
    # Every run below needs this; when it fails, the model (not the loop) is the problem.
    r = rig.run(np.zeros((250, 2)), seed=0)
    assert r.ok, (f"the article is not stable at its physics step {rig.model.opt.timestep} s "
                  f"({rig.substeps} substeps per sample): {r.status}")
    assert np.abs(r["encoder_m"]).max() < 1e-5 and np.abs(r["accel_in_s2"].mean(axis=0)).max() < 5



def test_open_loop_chirp_records_every_channel(chirp_run, rig):
    volts, run = chirp_run
    assert run.status == "ok" and run.n == 500 and run.metadata["path"] == "rollout"
    units = {name: ch.unit for name, ch in run.channels.items()}
    assert units == {"time": "s", "drive_v": "V", "accel_v": "V", "accel_in_s2": "in/s^2", "accel_saturated": "1",
                     "force_n": "N", "force_v": "V", "encoder_m": "m", "coil_force_n": "N", "control_output": "N"}
    for name, ch in run.channels.items():
        assert len(ch.data) == 500 and np.all(np.isfinite(ch.data)), name
    np.testing.assert_allclose(np.diff(run["time"]), 1 / RATE)
    assert run.channels["drive_v"].columns == STINGERS
    # Drive: the chirp on the gust pair, written in its own sample (the computational delay is a
    # fraction of a sample), 16-bit codes.
    drive = run["drive_v"]
    assert run.metadata["compute_delay_s"] == daq.COMPUTE_DELAY_S
    np.testing.assert_allclose(drive[:, [0, 2]], daq.quantize(volts))
    assert np.all(drive[:, [1, 3]] == 0)
    # The article moves: accelerations (tared: about zero at the start), force gauges, encoders.
    assert np.all(np.abs(run["accel_in_s2"][:25].mean(axis=0)) < 10) and run["accel_in_s2"].std(axis=0).min() > 5
    np.testing.assert_allclose(run["force_v"], run["force_n"] * gauges.FORCE_GAUGE_V_PER_N, atol=daq.lsb_v(1.0))
    assert np.ptp(run["encoder_m"], axis=0).min() > 1e-5
    assert run.tare["accel_v"].data.shape == (250, 4)  # 0.5 s held still before t = 0
    np.testing.assert_allclose(run.tare["accel_v"].data.mean(axis=0), 2.5 + 1.0, atol=0.15)  # about +1 g at 1 V/g
    assert len(run.poses_time) == 50 and run.poses_qpos.shape == (50, rig.model.nq)


def test_rollout_and_loop_agree(chirp_run, rig):
    volts, fast = chirp_run
    flags = rig.model.opt.disableflags
    slow = rig.run(volts, seed=3, rollout=False)
    assert slow.metadata["path"] == "loop" and slow.status == "ok"
    assert rig.model.opt.disableflags == flags  # the loop's sensors-off substeps leave the model as it was
    for name in fast.channels:
        np.testing.assert_allclose(slow[name], fast[name], atol=1e-6, err_msg=name)


def test_hardware_kernels_match_the_hardware_models(rig):
    rng = np.random.default_rng(0)
    acc = 9.81 + 15.0 * rng.standard_normal((400, 4))  # beyond +/-1.7 g now and then
    bank = accelerometers.ADXL203Bank(5)
    kernel = bank.sampler(400)
    fast = np.array([kernel.step(a, j)[0] for j, a in enumerate(acc)])
    np.testing.assert_allclose(fast, daq.quantize(bank.measure_block(acc)), atol=daq.lsb_v() * 1.01)
    volts = daq.quantize(np.clip(4.0 * rng.standard_normal((400, 4)), -10, 10))
    chain = actuators.DriveChain(rig.units, 1 / RATE)
    drive = chain.stepper()
    np.testing.assert_allclose([drive.step(v) for v in volts], chain.run(volts), atol=1e-12)
    forces = 8.0 * rng.standard_normal((400, 2))
    lookup = rig.actuator_calibration.pair_lookup(experiment.CONTROL_AO)
    ref = rig.actuator_calibration.force_to_volts(np.column_stack([np.zeros(400), forces[:, 0], np.zeros(400), forces[:, 1]]))[:, [1, 3]]
    np.testing.assert_allclose([lookup(f) for f in forces], ref, atol=1e-12)


def test_closed_loop_runs_and_differs_from_open_loop(chirp_run, rig):
    volts, open_loop = chirp_run
    closed = rig.run(volts, experiment.demo_velocity_feedback(), seed=3)
    assert closed.status == "ok" and closed.metadata["path"] == "loop" and closed.metadata["controller"] == "demo-velocity-feedback"
    u = closed["control_output"]
    assert np.abs(u).max() > 0.05  # N
    assert np.abs(closed["drive_v"][:, [1, 3]]).max() > 0.1  # the ailerons are driven
    np.testing.assert_array_equal(closed["drive_v"][:, [0, 2]], open_loop["drive_v"][:, [0, 2]])  # same disturbance
    assert np.abs(closed["accel_in_s2"] - open_loop["accel_in_s2"]).max() > 5.0


def test_computational_delay(rig):
    # A static gain from the measurement to the aileron drive (volts): the drive follows y in the
    # same sample with the default delay (a fraction of a sample) or none, and whole samples late
    # with a delay of whole samples (plus a fraction).
    volts = signals.excitation("step", 0.3, 1.0)
    g = 0.01  # V per in/s^2
    h = rig.model.opt.timestep
    for delay_s, late in ((daq.COMPUTE_DELAY_S, 0), (0.0, 0), (1 / RATE, 1), (2 / RATE + 3 * h, 2)):
        r = experiment.Rig(rig.article, delay_s=delay_s).run(volts, _static_gain(g), seed=1)
        y, drive = r["accel_in_s2"], r["drive_v"]
        assert r.metadata["compute_delay_s"] == pytest.approx(delay_s)
        np.testing.assert_array_equal(drive[:late, 1], 0)
        np.testing.assert_allclose(drive[late:, 1], daq.quantize(g * y[:len(y) - late, 0]), atol=1e-12)
        np.testing.assert_allclose(drive[late:, 3], daq.quantize(g * y[:len(y) - late, 2]), atol=1e-12)
    # The step in the disturbance reaches the coils in the sample it is commanded, the hardware's
    # 0.25 ms into it (at the 0.5 ms step: half a physics step, that step taking the mean of the old
    # and new force): stepping MuJoCo by hand with the recorded forces, each switched on as the
    # rig's delay says, gives the recorded poses; switched on at the sample's start, not.
    k0 = int(np.argmax(volts[:, 0] > 0))
    run = rig.run(volts, seed=1)
    coil = run["coil_force_n"]
    assert r.n == 150 and np.all(coil[:k0, 0] == 0) and coil[k0, 0] > 0.5
    assert (rig.delay_substeps + rig.delay_fraction) * h == pytest.approx(daq.COMPUTE_DELAY_S)
    forces = np.vstack([np.zeros((rig.n_tare, 4)), coil])
    for split, frac, agrees in ((rig.delay_substeps, rig.delay_fraction, True), (0, 0.0, False)):
        data = rig.article_data()
        poses, prev = [], np.zeros(4)
        for s, f in enumerate(forces):
            if s >= rig.n_tare:
                poses.append(data.qpos.copy())
            for i in range(rig.substeps):
                data.ctrl[rig.coil_ids] = prev if i < split else (frac * prev + (1.0 - frac) * f if i == split and frac else f)
                mujoco.mj_step(rig.model, data)
            prev = f
        poses = np.array(poses)[::rig.pose_every]
        assert np.allclose(poses, run.poses_qpos, atol=1e-8) == agrees, split
    loop = rig.run(volts, seed=1, rollout=False)  # the per-sample loop splits the sample alike
    np.testing.assert_allclose(loop.poses_qpos, run.poses_qpos, atol=1e-8)


def test_callable_disturbance_sees_the_measurements(rig):
    seen = []

    def feedback(k, m):
        seen.append((k, m.time_s, m.accel_in_s2.copy()))
        return np.array([0.5, -0.5]) if k >= 10 else np.zeros(2)

    r = rig.run(feedback, duration_s=0.1, seed=2)
    assert r.status == "ok" and r.n == 50 and [s[0] for s in seen] == list(range(50))
    np.testing.assert_allclose(np.array([s[2] for s in seen]), r["accel_in_s2"])
    np.testing.assert_allclose(r["drive_v"][11:, 0], daq.quantize(0.5))
    np.testing.assert_allclose(r["drive_v"][11:, 2], daq.quantize(-0.5))


def test_saturation_aborts_and_keeps_the_data(rig):
    # A 10 V dwell near the second bending pair shakes the tips beyond +/-1.7 g.
    volts = signals.excitation("sine-dwell", 1.0, 10.0, frequency_hz=23.5)
    only_saturation = experiment.Rig(rig.article, interlock=experiment.Interlock(stroke_hits=10 ** 6))
    fast, slow = only_saturation.run(volts, seed=1), only_saturation.run(volts, seed=1, rollout=False)
    for r in (fast, slow):
        assert r.status.startswith("aborted: accelerometer") and "saturated for 0.050 s" in r.status, r.status
        assert 10 < r.n < 500 and r["accel_saturated"].sum() >= 25
        assert all(len(ch.data) == r.n for ch in r.channels.values()) and np.all(np.isfinite(r["accel_in_s2"]))
    assert fast.status == slow.status and fast.n == slow.n


def test_nonfinite_physics_aborts_and_keeps_the_data(rig, article, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo would append its warnings to ./MUJOCO_LOG.TXT
    # Mid-run corruption (from a disturbance function, which runs every sample): the wing's
    # bending joints become a thousand times stiffer than the step can integrate.
    bad = experiment.Rig(article)
    joints = [j for j in range(bad.model.njnt) if bad.model.joint(j).name.endswith("_bending")]

    def corrupt(k, m):
        if k == 100:
            bad.model.jnt_stiffness[joints] *= 1e6
        return np.zeros(2)

    r = bad.run(corrupt, duration_s=1.0, seed=0)
    assert r.status.startswith("aborted: ") and ("MuJoCo reset" in r.status or "non-finite" in r.status), r.status
    assert 100 <= r.n < 500 and np.all(np.isfinite(r["accel_in_s2"])) and np.all(np.isfinite(r["force_n"]))
    # Corrupt from the start, open loop (rollout): aborted during the tare, nothing after it.
    model = bad.model  # already corrupted
    r2 = experiment.Rig(dataclasses.replace(article, model=model)).run(np.zeros((100, 2)), seed=0)
    assert r2.status.startswith("aborted: ") and r2.n == 0 and r2.metadata["path"] == "rollout"
    assert "(MuJoCo: " in r2.status and list(tmp_path.iterdir()) == []  # warnings caught, no log file


def test_bad_inputs_refused(rig):
    with pytest.raises(daq.DriveLimitError, match=r"disturbance signal: drive \+12 V"):
        rig.run(np.full((10, 2), 12.0))
    with pytest.raises(experiment.RigInputError, match=r"duration -1.0 s"):
        rig.run(lambda k, m: np.zeros(2), duration_s=-1.0)
    with pytest.raises(experiment.RigInputError, match=r"shape \(10, 3\)"):
        rig.run(np.zeros((10, 3)))
    wrong = experiment.DiscreteController(np.zeros((1, 1)), np.zeros((1, 3)), np.zeros((2, 1)), np.zeros((2, 3)), 1 / RATE, name="three-in")
    with pytest.raises(experiment.RigInputError, match=r"'three-in' has 3 inputs and 2 outputs; the rig has 4 accelerometers in and 2"):
        rig.run(np.zeros((10, 2)), wrong)
    slow = experiment.DiscreteController(np.zeros((1, 1)), np.zeros((1, 4)), np.zeros((2, 1)), np.zeros((2, 4)), 0.01, name="slow")
    with pytest.raises(experiment.RigInputError, match=r"sampled every 0.01 s; the rig runs at 500 Hz"):
        rig.run(np.zeros((10, 2)), slow)
    with pytest.raises(experiment.RigInputError, match="inconsistent state-space sizes"):
        experiment.DiscreteController(np.zeros((2, 2)), np.zeros((1, 4)), np.zeros((2, 2)), np.zeros((2, 4)), 1 / RATE)
    with pytest.raises(experiment.RigInputError, match=r"unknown controller 'pid'.*none, demo-velocity-feedback"):
        experiment.load_controller("pid")
    with pytest.raises(experiment.RigInputError, match="computational delay of -0.001 s"):
        experiment.Rig(rig.article, delay_s=-0.001)
    with pytest.raises(experiment.RigInputError, match=r"computational delay of nan s: must be a non-negative number"):
        experiment.Rig(rig.article, delay_s=float("nan"))
    h = rig.model.opt.timestep
    assert experiment.Rig(rig.article, delay_s=1e-4).delay_fraction == pytest.approx(1e-4 / h)  # within a step: the mean force
    with pytest.raises(experiment.RigInputError, match=r"force lookup 'linear': expected one of amplitude, deadzone-inverse"):
        experiment.Rig(rig.article, force_lookup="linear")


def test_deadzone_inverse_lets_small_commands_through(article):
    """A control law's commands of tenths of a newton: through the amplitude curves' inverse the
    coil force follows them at well under their size; through the deadzone inverse it follows
    them whole (what ``rig.aero.wind_tunnel.law_force_lookup`` relies on)."""
    t = np.arange(2000) / RATE
    u = 0.08 * np.column_stack([np.sin(2 * np.pi * 0.7 * t), np.cos(2 * np.pi * 1.1 * t)])  # N

    class Replay:
        name, output_unit, n_inputs, n_outputs, dt = "replay", "N", 4, 2, 1 / RATE

        def reset(self):
            self.k = 0

        def step(self, y):
            self.k += 1
            return u[min(self.k - 1, len(u) - 1)]

    slopes = {}
    for lookup in experiment.FORCE_LOOKUPS:
        run = experiment.Rig(article, force_lookup=lookup).run(np.zeros((len(t), 2)), Replay(), seed=1)
        assert run.metadata["force_lookup"] == lookup
        cmd, coil = run["control_output"], run["coil_force_n"][:, [1, 3]]
        slopes[lookup] = [float(np.polyfit(cmd[5:, j], coil[5:, j], 1)[0]) for j in range(2)]
    assert max(slopes["amplitude"]) < 0.8, slopes
    np.testing.assert_allclose(slopes["deadzone-inverse"], 1.0, atol=0.02)


def test_controller_file_round_trip(tmp_path):
    c = experiment.random_stable_controller(10, seed=4)
    assert c.spectral_radius() < 1 and (c.n_states, c.n_inputs, c.n_outputs) == (10, 4, 2)
    path = c.save(tmp_path / "k.npz")
    back = experiment.load_controller(str(path))
    for m in "ABCD":
        np.testing.assert_array_equal(getattr(back, m), getattr(c, m))
    assert back.dt == c.dt and back.name == c.name and back.output_unit == "N"
    y = np.arange(4.0)
    np.testing.assert_allclose(back.step(y), c.C @ np.zeros(10) + c.D @ y)
    np.savez(tmp_path / "bad.npz", A=np.eye(2))
    with pytest.raises(experiment.RigInputError, match="missing arrays B, C, D, dt"):
        experiment.load_controller(str(tmp_path / "bad.npz"))


def test_controller_step_is_the_stacked_product_in_its_buffers():
    """``DiscreteController.step`` (no allocation but its output) gives [u; x+] = [C D; A B] [x; y]
    bit for bit, sample after sample; an output kept is not overwritten by the next step; reset
    zeroes the state."""
    c = experiment.random_stable_controller(10, seed=5, gain=0.3)
    rng = np.random.default_rng(5)
    x, kept = np.zeros(10), []
    for y in rng.standard_normal((50, 4)):
        u = c.step(y)
        want = np.block([[c.C, c.D], [c.A, c.B]]) @ np.concatenate((x, y))
        np.testing.assert_array_equal(u, want[:2])
        np.testing.assert_array_equal(c.x, want[2:])
        x = want[2:]
        kept.append((u, u.copy()))
    assert np.abs(x).max() > 0.01 and all(np.array_equal(a, b) for a, b in kept)
    c.reset()
    assert not c.x.any()
    np.testing.assert_array_equal(c.step(np.ones(4)), c.D @ np.ones(4))


# ------------------------------------------------------------------------------ files

def test_hdf5_round_trip(chirp_run, tmp_path):
    _, run = chirp_run
    path = h5.write_run(tmp_path / "run.h5", run, {"seed": 3})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.h5"]
    with h5py.File(path) as f:
        assert f.attrs["status"] == "ok" and f.attrs["configuration"] == 0 and f.attrs["excitation"] == "chirp"
        assert f.attrs["controller"] == "none" and f.attrs["seed"] == 3 and f.attrs["complete"]
        for name in run.channels:
            ds = f[f"channels/{name}"]
            assert ds.attrs["unit"] == run.channels[name].unit and ds.attrs["sample_rate_hz"] == 500.0
    back = h5.read_run(path)
    assert back.status == run.status and back.metadata["versions"]["mujoco"] and "numpy" in back.metadata["versions"]
    assert "rig" in back.metadata["versions"] and back.metadata["seed"] == 3
    for name, ch in run.channels.items():
        np.testing.assert_array_equal(back[name], ch.data)
        assert back.channels[name].unit == ch.unit and back.channels[name].columns == ch.columns
    np.testing.assert_array_equal(back.tare["accel_v"].data, run.tare["accel_v"].data)
    np.testing.assert_array_equal(back.poses_qpos, run.poses_qpos)


def test_hdf5_interrupted_write_leaves_no_file(chirp_run, tmp_path, monkeypatch):
    _, run = chirp_run
    real = h5._write_channels
    calls = []

    def crash(group, channels, rate):
        real(group, channels, rate)
        calls.append(group.name)
        if len(calls) == 2:  # after the channels and the tare: the file is nearly done
            raise KeyboardInterrupt("simulated crash")

    monkeypatch.setattr(h5, "_write_channels", crash)
    with pytest.raises(KeyboardInterrupt):
        h5.write_run(tmp_path / "run.h5", run)
    assert list(tmp_path.iterdir()) == []
    # A file cut short some other way (no ``complete`` mark) is refused by the reader.
    with h5py.File(tmp_path / "cut.h5", "w") as f:
        f.attrs["format"] = h5.FORMAT
    with pytest.raises(ValueError, match="incomplete run file"):
        h5.read_run(tmp_path / "cut.h5")


def _frames(reader: RrdReader, timeline: str) -> dict[str, list]:
    out: dict[str, list] = {}
    for chunk in reader.stream():
        if not chunk.is_static and timeline in chunk.timeline_names:
            out.setdefault(chunk.entity_path, []).extend(chunk.to_record_batch().column(timeline).to_pylist())
    return out


def test_cli_run_writes_hdf5_and_a_verified_rerun_recording(tmp_path, capsys):
    argv = ["--config", "0", "--excitation", "asym-sine-burst", "--duration", "0.4", "--seed", "5",
            "--out", str(tmp_path), "--controller", "demo-velocity-feedback"] + _timestep_option()
    assert run_cli.main(argv) == 0, capsys.readouterr().err
    name = "cfg0_asym-sine-burst_inboth_demo-velocity-feedback_seed5"
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"{name}.h5", f"{name}.rrd"]
    run = h5.read_run(tmp_path / f"{name}.h5")
    assert run.status == "ok" and run.n == 200 and run.metadata["controller"] == "demo-velocity-feedback"

    rrd = tmp_path / f"{name}.rrd"
    reader, entities = check_rrd(rrd, live.TIMELINE)
    expected = ({f"/rig/accelerometers/accel_{i}/{c}" for i in range(1, 5) for c in ("accel_in_s2", "accel_v", "site")}
                | {f"/rig/stingers/{s}/{c}" for s in STINGERS for c in ("drive_v", "force_n", "force_v", "encoder_mm", "force_arrow")}
                | {f"/rig/truth/coil_force/{s}" for s in STINGERS} | {"/rig/controller/aileron_left"}
                | {"/rig/bodies/wing_left_1", "/rig/visual_geometries/wing_left_1/wing_left_1", "/rig/log"})
    assert expected <= entities, expected - entities
    frames = _frames(reader, live.TIMELINE)
    assert len(frames["/rig/accelerometers/accel_1/accel_in_s2"]) == 200 and len(frames["/rig/stingers/aileron_left/drive_v"]) == 200
    assert len(set(frames["/rig/bodies/wing_left_10"])) == 20 and len(frames["/rig/stingers/gust_left/force_arrow"]) == 20  # 50 Hz
    # Legends name the physical thing, with its unit.
    names = rrd_series_names(rrd)
    assert names["/rig/accelerometers/accel_1/accel_in_s2"] == ["accel_1 (LE left) (in/s^2)"]
    assert names["/rig/accelerometers/accel_4/accel_v"] == ["accel_4 (TE right) (V)"]
    assert names["/rig/stingers/aileron_left/drive_v"] == ["aileron_left drive (V)"]
    assert names["/rig/stingers/gust_right/encoder_mm"] == ["gust_right encoder (mm)"]


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_listening(port: int, proc: subprocess.Popen, timeout_s: float = 30.0) -> None:
    import socket
    import time

    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        assert proc.poll() is None, proc.stderr.read()
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.1)
    raise AssertionError(f"nothing listens on port {port} after {timeout_s} s")


@pytest.mark.filterwarnings("ignore:RRD file has no footer")  # the receiver's stream copy, read whole
def test_cli_rerun_spawn_streams_to_the_viewer_and_saves(tmp_path, capsys):
    # No display here: Rerun's own receiver (``rerun --port P --save FILE``) stands in for the
    # viewer; spawn finds it listening and streams to it instead of starting a window.
    port, received = _free_port(), tmp_path / "viewer" / "received.rrd"
    received.parent.mkdir()
    viewer = subprocess.Popen([str(RERUN_CLI), "--port", str(port), "--save", str(received)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        _wait_listening(port, viewer)
        argv = ["--config", "0", "--excitation", "step", "--duration", "0.2", "--seed", "1", "--out", str(tmp_path / "run"),
                "--rerun", "spawn", "--viewer-port", str(port)] + _timestep_option()
        assert run_cli.main(argv) == 0, capsys.readouterr().err
        streamed = _wait_streamed(received, "/rig/accelerometers/accel_1/accel_in_s2", 100)  # the receiver writes as data arrives
    finally:
        viewer.send_signal(2)  # Ctrl-C
        try:
            viewer.wait(timeout=10)
        except subprocess.TimeoutExpired:
            viewer.kill()
            viewer.wait(timeout=10)
    name = "cfg0_step_inboth_none_seed1"
    local = tmp_path / "run" / f"{name}.rrd"
    rrd_verify(local)
    for frames in (_frames(RrdReader(local), live.TIMELINE), streamed):
        assert len(frames["/rig/accelerometers/accel_1/accel_in_s2"]) == 100 and len(frames["/rig/stingers/gust_left/drive_v"]) == 100
        assert "/rig/bodies/wing_left_1" in frames


@pytest.mark.filterwarnings("ignore:RRD file has no footer")
def test_spawn_streams_while_the_run_is_in_progress(tmp_path, article):
    # Live, not a replay: part-way through the run (a callable disturbance stands in for the
    # loop's work), Rerun's own receiver already holds the samples sent so far; it would wait in
    # vain (and fail) if the recording were sent only once the run had ended.
    port, received = _free_port(), tmp_path / "received.rrd"
    viewer = subprocess.Popen([str(RERUN_CLI), "--port", str(port), "--save", str(received)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seen_during_run = {}

    def disturbance(k, m):
        if k == 150:
            frames = _wait_streamed(received, "/rig/accelerometers/accel_1/accel_in_s2", 100)
            seen_during_run["samples"] = len(frames["/rig/accelerometers/accel_1/accel_in_s2"])
        return np.zeros(2)

    try:
        _wait_listening(port, viewer)
        rig = experiment.Rig(article, tare_s=0.0)
        with live.LiveRecording(article, tmp_path / "run.rrd", spawn=True, port=port) as stream:
            run = rig.run(disturbance, duration_s=0.5, observer=stream)
            stream.finish(run)
        after = _wait_streamed(received, "/rig/accelerometers/accel_1/accel_in_s2", 250)
    finally:
        viewer.send_signal(2)
        try:
            viewer.wait(timeout=10)
        except subprocess.TimeoutExpired:
            viewer.kill()
            viewer.wait(timeout=10)
    assert run.ok and 100 <= seen_during_run["samples"] <= 150  # sent in 50 ms slices as the run went on
    assert len(after["/rig/accelerometers/accel_1/accel_in_s2"]) == 250
    saved = _frames(RrdReader(tmp_path / "run.rrd"), live.TIMELINE)
    np.testing.assert_array_equal(sorted(saved["/rig/stingers/gust_left/force_n"]), sorted(after["/rig/stingers/gust_left/force_n"]))


def _wait_streamed(path: Path, entity: str, n: int, timeout_s: float = 30.0) -> dict[str, list]:
    """The frames of a recording that another process is still writing, once ``entity`` has ``n``."""
    import time

    end, frames = time.monotonic() + timeout_s, {}
    while time.monotonic() < end:
        try:
            frames = _frames(RrdReader(path), live.TIMELINE)
        except (OSError, ValueError, RuntimeError):
            frames = {}
        if len(frames.get(entity, [])) >= n:
            return frames
        time.sleep(0.2)
    raise AssertionError(f"{path}: {entity} has {len(frames.get(entity, []))} of {n} samples after {timeout_s} s")


def test_cli_refuses_bad_input_before_running(tmp_path, capsys):
    base = ["--config", "0", "--duration", "0.2", "--seed", "0", "--out", str(tmp_path), "--rerun", "off"]
    cases = [
        (["--excitation", "gust"], "unknown excitation 'gust'"),
        (["--excitation", "chirp", "--controller", "pid"], "unknown controller 'pid'"),
        (["--excitation", "step", "--amplitude", "12"], "outside the DAQ's +/-10 V"),
        (["--excitation", "chirp", "--duration", "-1"], "duration -1.0 s"),
        (["--excitation", "chirp", "--controller", str(tmp_path / "missing.npz")], "controller file not found"),
    ]
    for extra, message in cases:
        assert run_cli.main(base + extra) == 2, extra
        assert message in capsys.readouterr().err, extra
    assert list(tmp_path.iterdir()) == []


def test_rerun_shows_the_sandbags(tmp_path):
    prm = _params()
    loaded = build_article(prm, configurations.load_all(prm)[1])
    rig1 = experiment.Rig(loaded, tare_s=0.0)
    run = rig1.run(np.zeros((5, 2)), seed=0)
    path = live.record_run(loaded, run, tmp_path / "bags.rrd")
    bags = [loaded.model.geom(g) for g in range(loaded.model.ngeom) if loaded.model.geom(g).name.startswith("sandbag_")]
    assert bags
    entities = set(RrdReader(path).store().schema().entity_paths())
    for g in bags:
        assert f"/rig/visual_geometries/{loaded.model.body(g.bodyid[0]).name}/{g.name}" in entities


def test_mujoco_warnings_go_to_the_thread_whose_run_raised_them():
    # MuJoCo's warning handler is process-global; runs in threads (Dask workers) must each see
    # only their own warnings, and the handler is installed once, not swapped per run.
    import threading

    xml = "<mujoco><worldbody><body><joint/><geom size='0.1'/></body></worldbody></mujoco>"
    m = mujoco.MjModel.from_xml_string(xml)
    inside, seen = threading.Barrier(2), {}

    def run(name: str, bad: bool):
        with mujoco_warnings.collect() as caught:
            inside.wait()  # both runs are collecting at once
            d = mujoco.MjData(m)
            if bad:
                d.qvel[0] = np.nan
            mujoco.mj_step(m, d)
            inside.wait()
        seen[name] = list(caught)

    threads = [threading.Thread(target=run, args=("bad", True)), threading.Thread(target=run, args=("good", False))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert seen["good"] == [] and len(seen["bad"]) == 1 and seen["bad"][0].startswith("Nan, Inf or huge value in QVEL")
    assert mujoco.get_mju_user_warning() is mujoco_warnings.dispatch


def test_interlock_rules_are_the_same_streamed_or_on_a_whole_record():
    # One set of rules: a record handed over whole trips where the sample-by-sample check does,
    # for the same reason, on saturation windows and end-stop arrivals alike.
    limits = experiment.Interlock(saturation_s=0.02, saturation_window_s=0.1, stroke_hits=3)
    rng = np.random.default_rng(4)
    outcomes = set()
    for trial in range(20):
        sat = rng.random((400, 4)) < rng.uniform(0.0, 0.25)
        enc = 0.004 * np.sin(np.arange(400)[:, None] * rng.uniform(0.05, 0.3, 4)) * rng.uniform(0.3, 1.4, 4)
        streamed = limits.monitor(500.0, 0.005)
        expect = None
        for k in range(400):
            try:
                streamed.check(k, sat[k] if sat[k].any() else None, enc[k])
            except experiment.InterlockTrip as trip:
                expect = (k, str(trip))
                break
        whole = limits.monitor(500.0, 0.005)
        assert whole.first_trip(sat, enc) == expect
        np.testing.assert_array_equal(whole.hits, streamed.hits)
        outcomes.add("none" if expect is None else expect[1].split()[0])
    assert outcomes == {"none", "accelerometer", "armature"}, outcomes  # the draws exercise every rule


def test_growing_response_rule_stops_on_confirmed_positive_estimates():
    # The rule's bookkeeping with a stand-in estimator (the wind tunnel's is ERA, tested there):
    # the record it is handed starts at start_s and grows by one window per estimate; the run
    # stops at the second positive estimate in a row, not at a lone one; streamed or whole, the
    # same sample; the estimates land in the run's metadata form.
    from rig.experiment.interlock import growth_metadata

    rate = 500.0
    seen = []

    def estimate(y):
        seen.append((len(y), float(y[0, 0])))
        return [-0.1, 0.2, -0.1, None, 0.1, 0.3, 0.5][len(seen) - 1]

    limits = experiment.Interlock(growth=experiment.GrowingResponse(start_s=1.0, every_s=0.5, first_s=2.0, estimate=estimate))
    enc = np.repeat(np.arange(3000.0)[:, None], 4, axis=1)
    mon = limits.monitor(rate, 1e9)
    k, why = mon.first_trip(np.zeros(enc.shape, bool), enc)
    assert why.startswith("growing response") and "+0.1000 at" in why and "+0.3000 at" in why
    assert [n for n, _ in seen] == [1000 + 250 * i for i in range(6)] and {y0 for _, y0 in seen} == {500.0}
    assert k == 500 + 1000 + 5 * 250 - 1
    md = growth_metadata(limits, mon)
    assert md["interlock_growth_confirm"] == 2 and [r for _, r in md["interlock_growth_rates_1_s"]] == [-0.1, 0.2, -0.1, None, 0.1, 0.3]
    seen.clear()
    streamed = limits.monitor(rate, 1e9)
    with pytest.raises(experiment.InterlockTrip, match="growing response"):
        for j in range(len(enc)):
            streamed.check(j, None, enc[j])
    assert j == k and growth_metadata(experiment.Interlock(), streamed) == {}
    # The record's last sample is judged too: a growth that shows after the last regular estimate
    # (here the record ends 0.2 s after it) is caught there, on the whole record, when the run's
    # length is known; with it unknown, the stretch is not judged.
    rates = [-0.1, 0.2, 0.3]
    seen.clear()
    est = lambda y: (seen.append(len(y)), rates[len(seen) - 1])[1]
    closing = experiment.Interlock(growth=experiment.GrowingResponse(start_s=1.0, every_s=0.5, first_s=2.0, estimate=est))
    n = 500 + 1000 + 250 + 100  # regular estimates at 1000 and 1250 samples of the decay, then 100 more
    k, why = closing.monitor(rate, 1e9, samples=n).first_trip(np.zeros((n, 4), bool), enc[:n])
    assert k == n - 1 and seen == [1000, 1250, 1350] and "+0.3000 at 3.70 s" in why
    seen.clear()
    assert closing.monitor(rate, 1e9).first_trip(np.zeros((n, 4), bool), enc[:n]) is None and seen == [1000, 1250]
    for bad in (dict(start_s=-1.0), dict(every_s=0.0), dict(first_s=math.nan), dict(estimate=3), dict(confirm=0)):
        args = dict(start_s=1.0, every_s=0.5, first_s=2.0, estimate=estimate) | bad
        with pytest.raises(experiment.RigInputError, match="growing-response"):
            experiment.GrowingResponse(**args)
    with pytest.raises(experiment.RigInputError, match="growth"):
        experiment.Interlock(growth=2.0)


def test_a_long_run_is_not_read_as_a_reset():
    # MuJoCo adds h per step, the loop counts samples: the two clocks part by rounding (by 1e-9 s
    # after about 119 s at 0.25 ms, where a 120 s run at 25 m/s once stopped as "reset"); a real
    # reset sets the clock back to 0.
    from rig.experiment.loop import was_reset

    h, t_mujoco, t_loop, flagged = 0.00025, 0.0, 0.0, False
    for _ in range(150 * 500):  # 150 s of samples
        for _ in range(8):
            t_mujoco += h
        t_loop += 8 * h
        flagged |= bool(was_reset(t_mujoco, t_loop, h))
    assert abs(t_mujoco - t_loop) > 1e-9 and not flagged
    assert was_reset(0.0, t_loop, h) and was_reset(np.array([t_loop, 0.0]), np.array([t_loop, t_loop]), h).tolist() == [False, True]


def test_a_delay_between_two_steps_gives_that_step_the_mean_force(rig):
    # A longer physics step (selective mass scaling) keeps the hardware's delay this way: the
    # substep in which the output changes takes the impulse-matched mean of the old and new force.
    volts = signals.excitation("step", 0.3, 1.0)
    h = rig.model.opt.timestep
    for delay_s in (0.5 * h, 1 / RATE + 2.5 * h):
        r = experiment.Rig(rig.article, delay_s=delay_s)
        assert r.delay_fraction == pytest.approx(0.5) and r.delay_s == pytest.approx(delay_s)
        fast, loop = r.run(volts, seed=1), r.run(volts, seed=1, rollout=False)
        assert (fast.metadata["path"], loop.metadata["path"]) == ("rollout", "loop")
        assert fast.metadata["compute_delay_s"] == pytest.approx(delay_s)
        np.testing.assert_allclose(loop.poses_qpos, fast.poses_qpos, atol=1e-10)
        np.testing.assert_allclose(loop["accel_in_s2"], fast["accel_in_s2"], atol=1e-9)
        for every in (True, False):  # a physics hook that adds nothing takes the same steps
            hooked = experiment.Rig(rig.article, delay_s=delay_s, physics_hook=_NullHook(every)).run(volts, seed=1)
            np.testing.assert_allclose(hooked.poses_qpos, fast.poses_qpos, atol=1e-10)
            np.testing.assert_allclose(hooked["accel_in_s2"], fast["accel_in_s2"], atol=1e-9)
    r = experiment.Rig(rig.article, delay_s=0.5 * h)
    run = r.run(volts, seed=1)
    coil = np.vstack([np.zeros((r.n_tare, 4)), run["coil_force_n"]])
    prev = np.vstack([np.zeros((1, 4)), coil[:-1]])
    data, poses = r.article_data(), []
    for s in range(len(coil)):
        if s >= r.n_tare:
            poses.append(data.qpos.copy())
        for i in range(r.substeps):
            data.ctrl[r.coil_ids] = 0.5 * (prev[s] + coil[s]) if i == 0 else coil[s]
            mujoco.mj_step(r.model, data)
    np.testing.assert_allclose(np.array(poses)[::r.pose_every], run.poses_qpos, atol=1e-8)


class _NullHook:
    reads_sensors = False

    def __init__(self, every_substep: bool):
        self.every_substep = every_substep

    def reset(self, model, data):
        data.qfrc_applied[:] = 0.0

    def apply(self, model, data, i):
        data.qfrc_applied[:] = 0.0


def test_a_hook_counting_other_substeps_is_refused_before_the_run(rig):
    class Hook:  # as emulation.SampledHook built for the unscaled 0.25 ms model
        name, substeps = "sampled tunnel", 2 * rig.substeps

        def reset(self, model, data): ...

        def apply(self, model, data, i): ...

    with pytest.raises(experiment.RigInputError, match=rf"'sampled tunnel' counts {2 * rig.substeps} physics steps per sample; "
                                                       rf"this rig takes {rig.substeps} .*substeps={rig.substeps}"):
        experiment.Rig(rig.article, physics_hook=Hook())
    Hook.substeps = rig.substeps
    assert experiment.Rig(rig.article, physics_hook=Hook()).substeps == rig.substeps
