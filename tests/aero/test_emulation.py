"""The dry wind tunnel (rig/aero/emulation.py, emulation_error.py) and the loop's all-stinger controllers."""

from __future__ import annotations

import numpy as np
import pytest

from rig import experiment
from rig.experiment.errors import RigInputError


class ConstantForces:
    """A controller commanding fixed forces (N) on the four stingers."""

    dt, output_unit, n_inputs, n_outputs, outputs, name = 1 / 500, "N", 4, 4, "all", "constant-4"

    def __init__(self, f):
        self.f = np.asarray(f, dtype=float)

    def reset(self):
        pass

    def step(self, y):
        return self.f


def test_an_all_stinger_controller_drives_the_four_aos_through_their_lookups(nominal):
    """The aileron commands through the rig's lookup; the gust commands superposed on the
    disturbance's drive on the units' deadzone law (one inverse of the pair's total force)."""
    f = np.array([1.0, -2.0, 0.5, 3.0])
    volts = np.zeros((40, 2))
    volts[:, 1] = 0.7  # the gust_right disturbance: the gust command rides on it
    rig_ = experiment.Rig(nominal, tare_s=0.02)
    run = rig_.run(volts, ConstantForces(f), seed=3)
    cal = rig_.actuator_calibration
    want = cal.force_to_volts(f)
    want[[0, 2]] = cal.deadzone_inverse((0, 2)).superposed((0.0, 0.7), f[[0, 2]])
    drive = run["drive_v"]
    k = 5  # past the loop's delay
    np.testing.assert_allclose(drive[k], want, atol=2 * 20 / 2 ** 16)
    d, g = cal.deadzone_model(2)
    assert g * (drive[k, 2] - d) == pytest.approx(g * (0.7 - d) + f[2], abs=2e-3 * g)  # the burst's force plus the command
    np.testing.assert_allclose(run["control_output"][k], f[[1, 3]])


def test_all_stinger_contract_checked():
    c = ConstantForces(np.zeros(4))
    experiment.check_controller(c)
    c.outputs = "aileron"
    with pytest.raises(RigInputError, match="4 outputs"):
        experiment.check_controller(c)
    c.outputs = "everything"
    with pytest.raises(RigInputError, match="outputs"):
        experiment.check_controller(c)




def test_stinger_participation_matches_the_coils_input_matrix(emulation_model, nominal):
    """The attachment sites' J^T z projected on the retained modes is the coils' path to them
    (the stingers are stiff below 40 Hz) within 3 %."""
    from rig.analysis.modal_model import input_matrix

    em, _ = emulation_model
    coil = em.tm.basis.shapes.T @ input_matrix(nominal.model, nominal.qpos_eq)
    assert np.max(np.abs(coil - em.Bh)) < 0.03 * np.max(np.abs(em.Bh))


def test_least_squares_reduction(emulation_model):
    from rig.aero import emulation

    em, _ = emulation_model
    names = em.tm.basis.names
    for match in emulation.MATCH:
        rows = emulation.match_rows(names, match)
        R = em.reduction(match)
        f = np.array([0.3, -1.0, 0.7, 0.2])
        # A modal force the stingers can make is reproduced exactly on the matched rows.
        np.testing.assert_allclose((em.Bh @ (R @ (em.Bh @ f)))[rows], (em.Bh @ f)[rows], atol=1e-10)
    assert len(emulation.match_rows(names, "suspension")) == 6
    with pytest.raises(ValueError):
        emulation.match_rows(names, "wings")
    # The reduced tunnel model's generalised force is Batt R of the box forces' modal projection.
    R = em.reduction("suspension")
    red = emulation.reduced_tunnel_model(em.tm, em.Batt, R)
    Phi = em.tm.basis.shapes
    np.testing.assert_allclose(red.G[0], em.Batt @ R @ (Phi.T @ em.tm.G[0]), atol=1e-12)


def test_observer_recovers_the_modal_state_of_its_model(emulation_model):
    """On its own discrete model, driven by known and unknown forces, with the accelerometer
    noise, the estimate converges on the modes the accelerometers see."""
    from rig.aero import emulation

    em, _ = emulation_model
    obs = emulation.Observer(em.tm.basis, em.Jy, em.Bh, em.noise, 0.002)
    rng = np.random.default_rng(0)
    m = em.tm.basis.m
    x = np.zeros(2 * m)
    x[m:] = 0.01 * rng.standard_normal(m)
    L = np.linalg.cholesky(em.noise)
    errs, amps = [], []
    names = em.tm.basis.names
    seen = [names.index(n) for n in ("suspension_z", "bending_1_sym", "torsion_1_sym")]
    for k in range(3000):
        F = em.Bh @ (0.5 * np.sin(2 * np.pi * 0.9 * k * 0.002) * np.ones(4))
        y = obs.Cy @ x + obs.Dy @ F + L @ rng.standard_normal(4)
        eta, deta, _ = obs.update(y, None, F)
        if k > 2000:
            errs.append(np.abs(deta - x[m:])[seen])
            amps.append(np.abs(x[m:])[seen])
        x = obs.Ad @ x + obs.Bd @ F
    assert np.max(errs) < 0.05 * np.max(amps)
    assert np.all(obs.error_time_constants() > 0)


def test_the_collapsed_update_commands_the_per_step_forces(emulation_model):
    """The hardware path's one state-space update (``linear_update``) against the per-step
    formulation on the same random readings and known excitation (shorter than the run, so it
    ends inside it), with a suppression controller's forces told to both (``add_applied``) on
    every other sample: the same force commands to floating-point reassociation (1e-12 of their
    peak), the same modal force applied, and again after a reset."""
    from rig.aero import emulation

    em, aero = emulation_model
    rng = np.random.default_rng(7)
    n = 600
    exc = 0.5 * rng.standard_normal((n - 150, 2))
    Y, extra = 40.0 * rng.standard_normal((n, 4)), 0.2 * rng.standard_normal((n, 4))
    new = emulation.Emulator(em, 25.0, aero["density"], excitation_n=exc)
    old = emulation.Emulator(em, 25.0, aero["density"], excitation_n=exc, per_step=True)
    assert new.linear is not None and old.linear is None
    for _ in range(2):
        new.reset(), old.reset()
        f_new, f_old = [], []
        for k, y in enumerate(Y):
            f_new.append(new.step(y)), f_old.append(old.step(y))
            if k % 2:
                new.add_applied(extra[k]), old.add_applied(extra[k])
        f_new, f_old = np.array(f_new), np.array(f_old)
        peak = np.abs(f_old).max()
        assert peak > 0.01
        np.testing.assert_allclose(f_new, f_old, rtol=0, atol=1e-12 * peak)
        np.testing.assert_allclose(np.array(new.commands), f_old, rtol=0, atol=1e-12 * peak)
        np.testing.assert_allclose(new.F_applied, old.F_applied, rtol=0, atol=1e-12 * np.abs(old.F_applied).max())
    # The other error-source variants keep the per-step path (they read the simulation data).
    assert emulation.Emulator(em, 25.0, aero["density"], apply="ideal").linear is None
    with pytest.raises(ValueError, match=r"excitation_n of shape \(450, 4\)"):
        emulation.Emulator(em, 25.0, aero["density"], excitation_n=np.zeros((450, 4)))


def test_a_short_dry_tunnel_run_records_what_the_per_step_emulator_gave(emulation_model, nominal):
    """A 0.6 s chirp through the dry wind tunnel at 25 m/s (``wind_tunnel.emulated_rig``, the
    hardware path): the collapsed emulator's accelerometer record and force commands are the
    per-step formulation's to 1e-12 of their peaks."""
    from rig.aero import wind_tunnel as wt
    from rig.experiment import signals

    em, aero = emulation_model
    volts = signals.excitation("chirp", 0.6, 1.0, input="both")
    runs = []
    for per_step in (False, True):
        emu, rig_ = wt.emulated_rig(em, nominal, 25.0, aero["density"], volts, per_step=per_step)
        assert (emu.linear is None) == per_step
        runs.append((rig_.run(volts, emu, seed=2), np.array(emu.commands)))
    (new, c_new), (old, c_old) = runs
    assert new.status == old.status == "ok"
    acc_new, acc_old = new["accel_in_s2"], old["accel_in_s2"]
    assert acc_old.shape == acc_new.shape == (len(volts), 4) and np.abs(acc_old).max() > 1.0
    np.testing.assert_allclose(acc_new, acc_old, rtol=0, atol=1e-12 * np.abs(acc_old).max())
    np.testing.assert_allclose(c_new, c_old, rtol=0, atol=1e-12 * np.abs(c_old).max())


def test_the_hardware_path_needs_no_physics_hook_and_records_the_same(emulation_model, nominal):
    """The dry tunnel as the hardware runs it (the estimate, the four stingers) reads and writes
    nothing in the simulation, so ``emulated_rig`` gives its rig no physics hook; run with the
    emulator's hook anyway (the hooked loop) the record is the same to the last bit; the
    true-state variant keeps its hook."""
    from rig import experiment
    from rig.aero import emulation, wind_tunnel as wt
    from rig.experiment import signals

    em, aero = emulation_model
    volts = signals.excitation("chirp", 0.4, 1.0, input="both")
    emu, rig_ = wt.emulated_rig(em, nominal, 25.0, aero["density"], volts)
    assert rig_.physics_hook is None
    plain = rig_.run(volts, emu, seed=3)
    emu2, _ = wt.emulated_rig(em, nominal, 25.0, aero["density"], volts)
    hooked = experiment.Rig(nominal, physics_hook=emulation.as_hook(emu2), force_lookup=rig_.force_lookup).run(volts, emu2, seed=3)
    assert plain.status == hooked.status == "ok"
    for ch in ("accel_in_s2", "force_n"):
        np.testing.assert_array_equal(plain[ch], hooked[ch])
    np.testing.assert_array_equal(np.array(emu.commands), np.array(emu2.commands))
    _, true_rig = wt.emulated_rig(em, nominal, 25.0, aero["density"], volts, state="true")
    assert true_rig.physics_hook is not None


def test_emulated_mode_and_bad_match_refused(tmp_path):
    from rig.aero import wind_tunnel as wt

    with pytest.raises(wt.WindTunnelInputError, match="--mode"):
        wt.run_wind_tunnel(0, [10.0], tmp_path, mode="dry")
    with pytest.raises(wt.WindTunnelInputError, match="--match"):
        wt.run_wind_tunnel(0, [10.0], tmp_path, mode="emulated", match="wings")


def test_extra_force_points_ideal_only(emulation_model, nominal):
    """A rig with more force points (the accelerometer sites at the tips): the first four columns
    are the stingers', the suspension's six modal forces are matched exactly by eight forces, and
    only the ideal-force variants accept them."""
    from rig.aero import emulation, emulation_error

    em4, aero = emulation_model
    extra = ("accel_1", "accel_2", "accel_3", "accel_4")
    em = emulation.build(em4.tm, nominal, extra)
    assert em.Batt.shape == (nominal.model.nv, 8) and em.Bh.shape == (em4.tm.basis.m, 8)
    np.testing.assert_array_equal(em.Batt[:, :4], em4.Batt)
    rows = emulation.match_rows(em.tm.basis.names, "suspension")
    Q = np.random.default_rng(1).standard_normal(em.tm.basis.m)
    np.testing.assert_allclose((em.Bh @ (em.reduction("suspension") @ Q))[rows], Q[rows], atol=1e-9 * np.abs(Q).max())
    assert emulation.Emulator(em, 20.0, aero["density"], apply="ideal").R.shape == (8, em.tm.basis.m)
    with pytest.raises(ValueError, match="8 force points"):
        emulation.Emulator(em, 20.0, aero["density"])
    with pytest.raises(ValueError, match="no such site"):
        emulation.build(em4.tm, nominal, ("wing_tip",))
    with pytest.raises(ValueError, match="only the ideal-force variants"):
        emulation_error.error_breakdown([0], variants=("truth", "emulated"), extra_sites=extra)
    with pytest.raises(ValueError, match="expected some of"):
        emulation_error.error_breakdown([0], variants=("truth", "ideal"))


@pytest.mark.slow
def test_emulated_flutter_speed_within_3_percent_of_the_truth_configuration_0():
    """Issue 17's emulation-accuracy target on configuration 0 (7.5 min here, the machine shared): the dry wind
    tunnel's flutter speed and frequency (``--mode emulated``) within 3 % of the virtual wind
    tunnel's, each found by the breakdown's growth-rate search."""
    from rig.aero import emulation_error

    rows = {r[2]: r for r in emulation_error.error_breakdown([0], variants=("truth", "emulated"))}
    truth, emulated = rows["truth"], rows["emulated"]
    assert truth[3] is not None and emulated[3] is not None
    assert abs(emulated[5]) < 3.0 and abs(emulated[6]) < 3.0, emulated


def test_a_sampled_load_takes_effect_after_the_loops_delay_with_the_mean_force_step():
    """SampledHook (the breakdown's sampled reduction) holds each sample's load from the loop's
    delay on: with the 0.25 ms delay at half a 0.5 ms step (delay_substeps 0, fraction 0.5) the
    first step of each sample gets the mean of the old and new loads, the rest the new one; at
    0.25 ms steps (8 substeps, delay one whole step) the first step keeps the old load."""
    from types import SimpleNamespace

    class Counter:
        def reset(self, model, data):
            self.k = 0

        def apply(self, model, data, i):
            self.k += 1
            data.qfrc_applied[:] = self.k

    def applied(**timing):
        from rig.aero import emulation

        h, data = emulation.SampledHook(Counter(), **timing), SimpleNamespace(qfrc_applied=np.zeros(1))
        h.reset(SimpleNamespace(nv=1), data)
        out = []
        for i in range(2 * timing["substeps"]):
            h.apply(None, data, i)
            out.append(float(data.qfrc_applied[0]))
        return out

    assert applied(substeps=4, delay_substeps=0, delay_fraction=0.5) == [0.5, 1, 1, 1, 1.5, 2, 2, 2]
    assert applied(substeps=8, delay_substeps=1) == [0, 1, 1, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2]
