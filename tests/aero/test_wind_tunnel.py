"""The virtual wind tunnel (rig/aero/tunnel.py, rig/aero/wind_tunnel.py) and the loop's physics hook."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from rig import experiment
from rig.report.live import record_run
from rig.aero import law_on, partner, pk, wind_tunnel as wt


class Recorder:
    """A physics hook that records its calls and pushes nothing."""

    def __init__(self, every_substep=True):
        self.every_substep = every_substep
        self.calls, self.resets = [], 0

    def reset(self, model, data):
        self.resets += 1

    def apply(self, model, data, i):
        self.calls.append(i)


def test_physics_hook_called_per_step_or_per_sample_and_changes_nothing_by_itself(nominal):
    article = nominal
    volts = np.zeros((50, 2))
    volts[:, 0] = 0.5
    base = experiment.Rig(article).run(volts, seed=2, rollout=False)
    substeps = experiment.Rig(article).substeps  # physics steps per 500 Hz sample (the parameter file's step)
    for every, stride in ((True, 1), (False, substeps)):
        hook = Recorder(every)
        r = experiment.Rig(article, physics_hook=hook, tare_s=0.02).run(volts, seed=2)
        assert r.metadata["path"] == "loop" and r.status == "ok" and hook.resets == 1
        n_steps = (10 + 50) * substeps
        assert hook.calls == list(range(0, n_steps, stride))
    # A hook that adds nothing gives the per-sample loop's data exactly.
    same = experiment.Rig(article, physics_hook=Recorder()).run(volts, seed=2)
    for name in ("accel_in_s2", "encoder_m", "force_n"):
        np.testing.assert_array_equal(same[name], base[name], err_msg=name)
    with pytest.raises(experiment.RigInputError):
        experiment.Rig(article, physics_hook=object())
    with pytest.raises(experiment.RigInputError):
        experiment.Rig(article, physics_hook=Recorder()).run(volts, rollout=True)


@pytest.fixture(scope="module")
def tunnel_model(prm, nominal):
    from rig.aero import ironbird, tunnel

    aero = ironbird.aero_parameters(prm.source)
    setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], [10.0, 20.0])
    return tunnel.build(setup, 0, nominal), aero


def test_box_forces_project_onto_the_modal_rfa_exactly(tunnel_model):
    tm, _ = tunnel_model
    assert tm.projection_error < 1e-10
    # Segment loads sum to the box loads' resultant: each segment's force per Roger term.
    assert tm.S.shape[1] == len(tm.segment_bodies) and tm.S.shape[0] == 3 + tm.rfa.n_lags


def test_tunnel_load_matches_the_rfa_time_domain_load(tunnel_model, nominal):
    """Projected on the modes, the hook's generalised force is RogerRFA.load's, lag states included."""
    import mujoco

    from rig.aero import tunnel

    tm, aero = tunnel_model
    article = nominal
    m = article.model
    data = mujoco.MjData(m)
    hook = tunnel.WindTunnel(tm, 25.0, aero["density"], hold="step")
    data.qpos[:] = article.qpos_eq
    mujoco.mj_forward(m, data)
    hook.reset(m, data)
    rng = np.random.default_rng(0)
    x = np.zeros((tm.rfa.n_lags, tm.basis.m))
    h = m.opt.timestep
    eta_prev = np.zeros(tm.basis.m)
    for i in range(5):
        eta = 1e-3 * rng.standard_normal(tm.basis.m)
        data.qpos[:] = article.qpos_eq + tm.basis.shapes @ eta
        data.qvel[:] = tm.basis.shapes @ (1e-2 * rng.standard_normal(tm.basis.m))
        data.qacc[:] = tm.basis.shapes @ (1e-1 * rng.standard_normal(tm.basis.m))
        hook.apply(m, data, i)
        if i:
            a = tm.rfa.lags * 25.0 / tm.b_ref
            e = np.exp(-a * h)
            x = e[:, None] * x + ((1 - e) / (a * h))[:, None] * (eta - eta_prev)
        eta_prev = eta
        ref, _ = tm.rfa.load(aero["density"], 25.0, eta, tm.projector @ data.qvel, tm.projector @ data.qacc, x)
        np.testing.assert_allclose(tm.basis.shapes.T @ data.qfrc_applied, ref, rtol=1e-8, atol=1e-10 * np.abs(ref).max())


def test_zimmerman_weissenburger_margin_and_predictions():
    # Zero when either root is neutrally damped, positive while both decay, negative beyond.
    assert wt.zimmerman_weissenburger(complex(0, 3), complex(-1, 5)) == pytest.approx(0, abs=1e-9)
    assert wt.zimmerman_weissenburger(complex(-0.1, 3), complex(-1, 5)) > 0 > wt.zimmerman_weissenburger(complex(0.1, 3), complex(-1, 5))
    # An exactly quadratic margin in q and linear growth in speed give their zeros back.
    rho, vf = 1.2, 30.0
    v = np.array([15.0, 20.0, 25.0, 27.0])
    q, qf = 0.5 * rho * v ** 2, 0.5 * rho * vf ** 2
    assert wt.predict_margin(v, (qf - q) * (q + 50), rho) == pytest.approx(vf, rel=1e-9)
    assert wt.predict_damping_trend(v, 0.01 * (v - vf)) == pytest.approx(vf, rel=1e-9)
    assert wt.tunnel_crossing([28.0, 32.0], [-0.02, 0.02], ["decaying", "growing"]) == pytest.approx(30.0)


def test_the_partner_root_is_identified_from_its_own_window_beside_a_lightly_damped_root():
    """``identify_partner`` on a synthetic partner window (four encoders, shapes differing by
    root): configuration 0's pair at 0.9 V_f (watched 0.692 Hz, damping 0.0124; partner 0.851 Hz,
    0.154), the watched root three times the partner's amplitude, a static offset and noise. The
    partner comes back within 0.5 % in frequency and 5 % in damping ratio; ERA's nearest pole on
    the same window is the comparison the fit replaced. ``partner_block``'s burst puts the watched
    root outside its main lobe."""
    rate = 500.0
    p_w = complex(-0.0124 * 2 * np.pi * 0.692, 2 * np.pi * 0.692)
    z, f = 0.154, 0.851
    p_p = complex(-z * 2 * np.pi * f, 2 * np.pi * f * np.sqrt(1 - z * z))
    block = partner.partner_block(p_p, p_w)
    cycles = block[0] * abs(p_p.imag) / (2 * np.pi)
    assert f / cycles < f - 0.692 and cycles == pytest.approx(round(cycles), abs=1e-9) and cycles >= partner.PARTNER_BURST_CYCLES
    assert block[2] - block[1] == pytest.approx(max(partner.PARTNER_WINDOW_TAU / -p_p.real, partner.PARTNER_MIN_S))
    t = np.arange(int(block[2] * rate) + 10) / rate - block[0]
    rng = np.random.default_rng(3)
    x = (3.0 * np.exp(p_w.real * t)[:, None] * np.sin(p_w.imag * t)[:, None] * np.array([1.0, 0.4, 1.0, 0.4])
         + np.exp(p_p.real * t)[:, None] * np.sin(p_p.imag * t + 0.7)[:, None] * np.array([0.5, 1.0, 0.5, 1.0]))
    y = 1e-3 * (0.2 + x) + 2e-6 * rng.standard_normal(x.shape)
    got = partner.identify_partner(y, rate, block, complex(1.1 * p_p.real, 0.97 * p_p.imag), p_w)
    assert abs(got.imag) == pytest.approx(p_p.imag, rel=0.005)
    assert pk.damping_ratio_of(got) == pytest.approx(z, rel=0.05)


def test_the_partner_fit_models_the_other_roots_in_its_window():
    """A third root in the partner's window (configuration 0's pitch at 0.9 V_f: 0.440 Hz,
    damping 0.119, beside the watched 0.692 Hz / 0.0124 and the partner 0.851 Hz / 0.154) biases
    the two-root fit (damping ratio 7 % low here); fitted free from its pre-test pole (``others``, started 5 % off) the partner
    comes back within 0.3 % in frequency and 3 % in damping ratio. ``window_roots`` picks those
    others from the pre-test roots."""
    rate = 500.0
    pole = lambda z, f: complex(-z * 2 * np.pi * f, 2 * np.pi * f * np.sqrt(1 - z * z))  # noqa: E731
    p_w, p_p, p_3 = pole(0.0124, 0.692), pole(0.154, 0.851), pole(0.119, 0.440)
    block = partner.partner_block(p_p, p_w)
    t = np.arange(int(block[2] * rate) + 10) / rate - block[0]
    rng = np.random.default_rng(4)
    mode = lambda p, a, ph, shape: a * np.exp(p.real * t)[:, None] * np.sin(p.imag * t + ph)[:, None] * np.array(shape)  # noqa: E731
    x = (mode(p_w, 0.4, 0.0, [1.0, 0.4, 1.0, 0.4]) + mode(p_p, 1.0, 0.7, [0.5, 1.0, 0.5, 1.0])
         + mode(p_3, 0.35, 1.9, [1.0, -0.6, 1.0, -0.6]))
    y = 1e-3 * (0.2 + x) + 2e-6 * rng.standard_normal(x.shape)
    two = partner.identify_partner(y, rate, block, p_p, p_w)
    got = partner.identify_partner(y, rate, block, p_p, p_w, [complex(1.05 * p_3.real, 0.95 * p_3.imag)])
    assert abs(pk.damping_ratio_of(two) / 0.154 - 1) > 0.05  # the two-root fit is off
    assert abs(got.imag) == pytest.approx(p_p.imag, rel=0.003)
    assert pk.damping_ratio_of(got) == pytest.approx(0.154, rel=0.03)
    # window_roots: of the pre-test roots, the structural ones in the fit's band besides the pair.
    lags = [complex(-3.0, 0.0), pole(0.6, 0.7)]  # an air lag's real root, one damped beyond WINDOW_MAX_ZETA
    roots = [p_w, p_p, p_3, pole(0.005, 0.2), pole(0.14, 5.2), *lags]  # 5.2 Hz: above the band
    assert partner.window_roots(roots + [r.conjugate() for r in roots], rate, p_p, p_w) == pytest.approx([p_3, pole(0.005, 0.2)])


def test_the_linearised_twin_without_bearing_friction_has_the_p_methods_roots(tunnel_model, nominal):
    """``twin_roots``: the truth's sampled map (the physics' substeps with the air's load held
    over the DAQ sample, the lag states, every degree of freedom) linearised about equilibrium
    has every p-method root below 2 Hz damped under 0.3 (the suspension's, the flutter margin's pair) within 1e-3
    in frequency and damping ratio, at 0.6 and 0.9 x configuration 0's flutter speed, in each
    hold. The stuck bearing (``stiction=True``, the limit of vanishing amplitude) does not."""
    from rig.aero import twin_roots

    tm, aero = tunnel_model
    rho = aero["density"]
    article = nominal
    for speed in (0.6 * VF0, 0.9 * VF0):
        lam = np.linalg.eigvals(tm.rfa.state_matrix(tm.basis, rho, speed))
        low = [p for p in lam if 0 < p.imag < 2 * np.pi * 2.0 and pk.damping_ratio_of(p) < 0.3]
        assert len(low) >= 6
        for hold in ("midpoint", "step"):
            roots = twin_roots.twin_roots(tm, article, speed, rho, hold=hold)
            for p in low:
                q = twin_roots.nearest(roots, p)
                assert q.imag == pytest.approx(p.imag, rel=1e-3) and pk.damping_ratio_of(q) == pytest.approx(pk.damping_ratio_of(p), abs=1e-3)
        stuck = twin_roots.twin_roots(tm, article, speed, rho, stiction=True)
        assert max(abs(twin_roots.nearest(stuck, p) / p - 1) for p in low) > 0.05


def test_flutter_interlock_stops_a_growing_free_decay_and_not_a_beating_stable_one():
    """The wind tunnel's growing-response stop (ERA on-line) on synthetic encoders: the watched
    root at 0.7 Hz, a faster stable root's transient, a static offset, noise. Growing at +0.022 1/s
    (the tunnel's rate at 1.03 V_f) it stops at the second estimate, five periods into the decay;
    decaying at -0.021 1/s (0.97 V_f) with a stable root at 0.55 Hz beating with it at 0.3 of its
    amplitude (which lifts the raw envelope by 1.9x from a trough), it never does."""
    rate, w = 500.0, 2 * np.pi * 0.7
    burst_s = wt.BURST_CYCLES / 0.7
    t = np.arange(int((burst_s + wt.DECAY_S) * rate)) / rate
    rng = np.random.default_rng(5)
    shape = np.array([1.0, 0.6, 1.0, 0.6])

    def record(sigma, beat):
        x = np.exp(sigma * t) * np.sin(w * t) + beat * np.exp(-0.005 * t) * np.sin(2 * np.pi * 0.55 * t)
        x = x + 0.5 * np.exp(-0.5 * t) * np.sin(2 * np.pi * 1.9 * t)
        return 1e-3 * (0.4 + x[:, None] * shape) + 2e-6 * rng.standard_normal((len(t), 4))

    limits = wt.flutter_interlock(burst_s, complex(0.0, w))
    sat = np.zeros((len(t), 4), dtype=bool)
    mon = limits.monitor(rate, 1.0)
    k, why = mon.first_trip(sat, record(0.022, 0.0))
    assert why.startswith("growing response")
    period = 2 * np.pi / w
    assert k / rate == pytest.approx(burst_s + 1 + (wt.ONLINE_FIRST_PERIODS + 1) * period, abs=0.01)
    assert all(0.015 < g < 0.03 for _, g in mon.growth.rates), mon.growth.rates
    mon = limits.monitor(rate, 1.0)
    assert mon.first_trip(sat, record(-0.021, 0.3)) is None
    assert len(mon.growth.rates) > 8 and all(g < 0 for _, g in mon.growth.rates), mon.growth.rates


FLOOR = np.full(4, 1e-4)  # m RMS per encoder: a law's noise floor, for the synthetic records below


def law_on_record(seconds: float, seed: int):
    """(t s, samples per 0.7 Hz period, enc): enc(x) puts the motion x (n,) m on the four
    encoders in a pendulum-like pattern with the floor's white noise on top."""
    rate = 500.0
    t = np.arange(int(seconds * rate)) / rate
    rng = np.random.default_rng(seed)

    def enc(x):
        return x[:, None] * np.array([1.0, 0.8, 1.0, 0.8]) + FLOOR * rng.standard_normal((len(t), 4))

    return t, int(round(rate / 0.7)), enc


def test_with_a_law_on_estimates_count_only_above_the_noise_floor_and_while_not_shrinking():
    """``estimate_counts`` on synthetic encoders (0.7 Hz, four channels): without a floor every
    estimate counts; with a floor, not at the floor, not while the response shrinks (two
    decaying roots 0.026 Hz apart, the closed loop's regulator and estimator poles), but a
    growing response above the floor counts."""
    t, n_p, enc = law_on_record(12, 2)
    at_floor = enc(np.zeros(len(t)))
    beating = enc(1e-3 * (np.exp(-0.05 * t) * np.sin(2 * np.pi * 0.696 * t) + np.exp(-0.1 * t) * np.sin(2 * np.pi * 0.670 * t)))
    growing = enc(5e-4 * np.exp(0.03 * t) * np.sin(2 * np.pi * 0.7 * t))
    assert law_on.estimate_counts(at_floor, n_p, None)
    assert not law_on.estimate_counts(at_floor, n_p, FLOOR)
    assert not law_on.estimate_counts(beating, n_p, FLOOR)
    assert law_on.estimate_counts(growing, n_p, FLOOR)


def test_envelope_growth_above_the_floor():
    """A law-on run's rate from its envelope: a decay to the floor is decaying (its floor entry
    bounds it), a growth above the floor is growing at about its rate, a decay that starts
    inside the floor holds none."""
    t, n_p, enc = law_on_record(20, 4)
    sine = np.sin(2 * np.pi * 0.7 * t)
    assert law_on.envelope_growth(enc(2e-3 * np.exp(0.03 * t) * sine), 0, n_p, FLOOR) == pytest.approx(0.03, abs=0.01)
    assert law_on.envelope_growth(enc(2e-3 * np.exp(-0.1 * t) * sine), 0, n_p, FLOOR) == pytest.approx(-0.1, abs=0.03)
    assert law_on.envelope_growth(enc(2e-3 * np.exp(-2.0 * t) * sine), 0, n_p, FLOOR) < -0.5
    assert law_on.envelope_growth(enc(1e-4 * sine), 0, n_p, FLOOR) is None


def test_a_response_that_falls_to_the_floor_within_a_period_is_decaying():
    """``fell_to_floor``: a burst's response well above the floor that the loop takes to the floor
    within one period (-3 1/s) fell; one that was at the floor already (no burst response to
    judge), or that is still above it a period on (a slow decay, the envelope's), did not."""
    t, n_p, enc = law_on_record(20, 6)
    end = 5 * n_p  # the burst's end
    sine = np.sin(2 * np.pi * 0.7 * t)
    after = np.clip(t - t[end], 0, None)
    fast = enc(6e-4 * np.exp(-3.0 * after) * sine)
    slow = enc(2e-3 * np.exp(-0.1 * after) * sine)
    assert law_on.envelope_growth(fast, end, n_p, FLOOR) is None  # the envelope holds no rate
    assert law_on.fell_to_floor(fast, end, n_p, FLOOR)
    assert not law_on.fell_to_floor(slow, end, n_p, FLOOR)
    assert not law_on.fell_to_floor(enc(1e-4 * sine), end, n_p, FLOOR)


def test_the_law_on_online_estimate_is_the_envelopes():
    """With a law on the interlock's estimate is the envelope's (``online_growth``): two decaying
    roots 0.06 Hz apart above the floor (the closed loop's beating poles, which the on-line ERA
    read as growth), on the beat's rise (so ``estimate_counts`` lets it count), give a negative
    rate; a growth above the floor a positive one near its rate; a record at the floor none."""
    t, n_p, enc = law_on_record(12, 5)
    beating = enc(2e-3 * (np.exp(-0.05 * t) * np.sin(2 * np.pi * 0.7 * t) + 0.8 * np.exp(-0.1 * t) * np.sin(2 * np.pi * 0.64 * t)))
    growing = enc(5e-4 * np.exp(0.05 * t) * np.sin(2 * np.pi * 0.7 * t))
    assert law_on.estimate_counts(beating, n_p, FLOOR)
    assert law_on.online_growth(beating, n_p, FLOOR) < 0
    assert law_on.online_growth(growing, n_p, FLOOR) == pytest.approx(0.05, abs=0.015)
    assert law_on.online_growth(enc(np.zeros(len(t))), n_p, FLOOR) is None


class _LinearCalibration:
    """A gust calibration of 1 N/V above a 0.25 V deadzone (force_to_volts only)."""

    def force_to_volts(self, f):
        f = np.asarray(f, dtype=float)
        return np.where(f > 0, 0.25 + f, 0.0)


def test_a_law_on_burst_is_sized_to_the_floor_within_the_stroke():
    """``burst_volts``: the force that puts the first period at BURST_FLOOR_RATIO x the floor on
    the best channel, capped where MODEL_MARGIN x the predicted peak plus three floor RMS reaches
    the end stop and at 5 V, never under the open loop's 1 V."""
    cal, floor, half = _LinearCalibration(), np.full(4, 1e-4), 6.35e-3
    rms, peak = np.array([1e-4, 2e-4, 1e-4, 1e-4]), np.full(4, 3e-4)  # m per N
    v, why = law_on.burst_volts(cal, (rms, peak), floor, half_stroke_m=half)
    assert why["burst_floor_force_n"] == pytest.approx(law_on.BURST_FLOOR_RATIO / 2.0)
    assert v == pytest.approx(max(0.25 + law_on.BURST_FLOOR_RATIO / 2.0, law_on.BURST_MIN_V))
    v, _ = law_on.burst_volts(cal, (rms / 10, 3 * peak), floor, half_stroke_m=half)  # the floor asks for 20 N
    assert v == pytest.approx(0.25 + (half - 3e-4) / (law_on.MODEL_MARGIN * 9e-4))
    v, _ = law_on.burst_volts(cal, (rms / 10, peak / 10), floor, half_stroke_m=half)
    assert v == law_on.BURST_MAX_V
    assert law_on.burst_volts(cal, (rms * 100, peak), floor, half_stroke_m=half)[0] == law_on.BURST_MIN_V
    assert law_on.burst_volts(cal, (rms / 10, peak * 100), floor, half_stroke_m=half)[0] == law_on.BURST_MIN_V


def test_era_recovers_a_damped_pair():
    fs, t = 50.0, np.arange(1000) / 50.0
    p = complex(-0.05, 2 * np.pi * 0.7)
    y = np.exp(p.real * t)[:, None] * np.cos(p.imag * t[:, None] + np.array([0.0, 1.0]))
    got = wt.era_poles(y, fs, 2)
    assert len(got) == 1 and abs(got[0] - p) < 1e-6


@pytest.mark.parametrize("speeds,density,mach,match", [
    ([-1.0, 2.0], 1.2, 0.0, "finite and positive"), ([10.0, math.inf], 1.2, 0.0, "finite and positive"),
    ([10.0, 10.0], 1.2, 0.0, "not increasing"), ([20.0, 10.0], 1.2, 0.0, "not increasing"),
    ([10.0], -1.0, 0.0, "density"), ([10.0], math.nan, 0.0, "density"), ([10.0], 1.2, 1.0, "Mach"),
    ([10.0, 400.0], 1.2, 0.0, "Mach"), ([], 1.2, 0.0, "at least one"),
])
def test_bad_inputs_refused(speeds, density, mach, match):
    with pytest.raises(wt.WindTunnelInputError, match=match):
        wt.check_inputs(speeds, density, mach)


def test_cli_refuses_bad_input_before_any_work(tmp_path, capsys):
    from rig.experiments import wind_tunnel as cli

    for argv in (["--speeds", "10,5"], ["--speeds", "10,nan"], ["--speeds", "10,20", "--density", "-1"],
                 ["--speeds", "10,20", "--mach", "1.2"], ["--speeds", "a,b"]):
        assert cli.main(["--config", "0", "--out", str(tmp_path / "o")] + argv) == 2
    assert not (tmp_path / "o").exists()
    assert "error:" in capsys.readouterr().err


VF0 = 31.1327  # the p-method's first crossing of configuration 0 (suspension_x, 0.697 Hz)


@pytest.fixture(scope="module")
def tunnel_config0(tmp_path_factory):
    path = tmp_path_factory.mktemp("tunnel0")
    return wt.run_wind_tunnel(0, [f * VF0 for f in (0.6, 0.7, 0.8, 0.9, 0.97, 1.03)], path, record=record_run), path


@pytest.mark.slow
def test_tunnel_flutter_speed_matches_the_p_method(tunnel_config0):
    """Configuration 0 (about 1.5 min): decaying at 0.97 V_f, growing or stopped at 1.03 V_f, the
    tunnel's crossing within 1 % of the p-method's, the Zimmerman-Weissenburger margin from
    <= 0.9 V_f on the pre-test roots within 3 %, the margin's partner identified at each
    subcritical speed (the damping trend's quadratic extrapolation is
    reported, not held: it moved from -2.0 % to +3.7 % between two runs that differ by rounding)."""
    vf = VF0
    test, tmp_path = tunnel_config0
    assert test.watched.speed == pytest.approx(vf, rel=1e-3)
    status = [r.status for r in test.results]
    assert status[-2] == "decaying" and (status[-1] == "growing" or status[-1].startswith("stopped by the interlock"))
    assert test.flutter["tunnel: growth-rate zero crossing"] == pytest.approx(vf, rel=0.01)
    assert test.flutter["flutter margin on the pre-test roots (same speeds)"] == pytest.approx(vf, rel=0.03)
    # The margin's partner is identified at every subcritical speed (0.6-0.9 V_f), with the bearings'
    # friction in its window at the size identified on the watched root's decay: a Coulomb force
    # (positive), of the units' size (0.005 N nominal, 10 % spread). The roots' accuracy:
    # ``test_flutter_margin_on_the_identified_roots_...`` and, where the twin's roots are known,
    # ``test_the_identification_recovers_...``.
    sub = [r for r in test.results if r.speed <= wt.SUBCRITICAL_FRACTION * vf * (1 + wt.SPEED_ROUNDING)]
    assert len(sub) == 4 and all(r.partner is not None for r in sub)
    assert all(0.5 * 0.005 < r.friction_n < 1.5 * 0.005 for r in sub)
    rows = list(csv.DictReader(open(tmp_path / "wind_tunnel.csv")))
    assert len(rows) == 6 and set(rows[0]) == set(wt.WIND_TUNNEL_HEADER)
    import h5py

    with h5py.File(next(tmp_path.glob("*.h5")), "r") as f:
        assert f.attrs["airspeed_unit"] == "m/s" and f.attrs["airspeed_m_s"] > 0 and f["aero/segment_force_n"].attrs["unit"] == "N"
        assert json.loads(f.attrs["metadata"])["aero_load_hold"] == test.model.hold  # the parameter file's [aero] load_hold
    assert len(list(tmp_path.glob("*.rrd"))) == 6


@pytest.mark.slow
def test_flutter_margin_on_the_identified_roots_predicts_within_3_percent(tunnel_config0):
    """Issue 16's target: the Zimmerman-Weissenburger margin on the identified roots from <= 0.9
    V_f predicts the p-method's flutter speed within 3 % (configuration 0), and the tunnel's own
    crossing within 3 %: met since both roots' fits model the armatures' bearing friction, its
    size identified on the watched decay and held in the partner's window (``wind_tunnel.
    friction_aware``). Not by cancellation: each root is held to the p-method's at 0.6-0.9 V_f,
    the watched within 0.2 % in frequency and 2e-3 in damping ratio, the partner within 0.5 % and
    0.01 (README, The article in air: all seven configurations)."""
    test, _ = tunnel_config0
    for r in test.results[:4]:
        assert r.frequency_hz * 2 * np.pi == pytest.approx(r.predicted.imag, rel=2e-3)
        assert r.damping_ratio == pytest.approx(pk.damping_ratio_of(r.predicted), abs=2e-3)
        assert abs(r.partner.imag) == pytest.approx(r.predicted_partner.imag, rel=5e-3)
        assert pk.damping_ratio_of(r.partner) == pytest.approx(pk.damping_ratio_of(r.predicted_partner), abs=0.01)
    zw = test.flutter["flutter margin (Zimmerman-Weissenburger, subcritical)"]
    assert zw is not None and zw == pytest.approx(VF0, rel=0.03)
    assert zw == pytest.approx(test.flutter["tunnel: growth-rate zero crossing"], rel=0.03)


@pytest.mark.slow
def test_the_identification_recovers_the_roots_of_the_twin_without_bearing_friction(tmp_path, monkeypatch):
    """The identification's own error, on the twin whose sampled map has the p-method's roots to
    1e-4 once the armatures' bearing friction is taken out (``twin_roots``; friction has no
    linearisation about rest): configuration 0 at 0.6-0.9 V_f, the friction's size identified on
    the watched decay under a fifth of the units' 0.005 N (zero at its bound where the fit would
    make it negative), the watched root's 20 s fit with the bearings' friction modelled within
    0.1 % in frequency and 1e-3 in damping ratio (ERA alone: 1e-4), the partner's window fit, that
    size held, within 0.5 % and 0.005, and the margin's prediction within 1 % of the p-method's
    flutter speed."""
    from rig.hardware import actuators

    monkeypatch.setitem(actuators.NOMINAL, "stiction_n", 0.0)
    test = wt.run_wind_tunnel(0, [f * VF0 for f in (0.6, 0.7, 0.8, 0.9)], tmp_path)
    for r in test.results:
        assert 0 <= r.friction_n < 0.2 * 0.005
        assert r.frequency_hz * 2 * np.pi == pytest.approx(r.predicted.imag, rel=1e-3)
        assert r.damping_ratio == pytest.approx(pk.damping_ratio_of(r.predicted), abs=1e-3)
        assert abs(r.partner.imag) == pytest.approx(r.predicted_partner.imag, rel=5e-3)
        assert pk.damping_ratio_of(r.partner) == pytest.approx(pk.damping_ratio_of(r.predicted_partner), abs=5e-3)
    assert test.flutter["flutter margin (Zimmerman-Weissenburger, subcritical)"] == pytest.approx(VF0, rel=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("mode,above", [("truth", 1.03), ("emulated", 1.06)])
def test_a_run_above_flutter_is_stopped_by_the_interlock_with_its_data_kept(tmp_path, mode, above):
    """Issue 17's safety target on configuration 0 (6.4 min for both modes here, the machine shared): below flutter
    (0.97 x the p-method's 31.13 m/s) the run completes decaying, every on-line growth-rate
    estimate negative; above it (1.03 x for the truth; 1.06 x for the emulation, whose
    own flutter lies about 3 % higher) the interlock stops the run on the growing response, the
    HDF5 keeps the data to the stop and says so, the CSV's status says so, and the growth rate
    identified from the data before the stop still places the tunnel's crossing between the two."""
    import h5py

    vf = 31.1327
    test = wt.run_wind_tunnel(0, [0.97 * vf, above * vf], tmp_path, mode=mode)
    below, over = test.results
    assert below.status == "decaying" and below.run_status == "ok"
    assert over.status == "stopped by the interlock (growing response)", over.run_status
    assert over.run_status.startswith("aborted: growing response") and over.growth_rate > 0
    rows = list(csv.DictReader(open(tmp_path / "wind_tunnel.csv")))
    assert [r["status"] for r in rows] == ["decaying", "stopped by the interlock (growing response)"]
    for r, done in ((below, True), (over, False)):
        with h5py.File(r.files[0], "r") as f:
            md = json.loads(f.attrs["metadata"])
            assert f.attrs["status"] == r.run_status and bool(f.attrs["complete"])
            n = f["channels/encoder_m"].shape[0]
            assert (n == md["requested_samples"]) == done and n == md["recorded_samples"] > 0
            rates = [g for _, g in md["interlock_growth_rates_1_s"]]
            assert md["interlock_growth_confirm"] == wt.ONLINE_CONFIRM and rates
            assert all(g is not None and (g < 0 if done else g > 0) for g in (rates if done else rates[-wt.ONLINE_CONFIRM:]))
    crossing = test.flutter["tunnel: growth-rate zero crossing"]
    assert crossing is not None and below.speed < crossing < over.speed


def _held_load_errors(article, tm, density, speed, w, holds, samples=3):
    """The relative error of each hold's load (``tunnel.WindTunnel``, generalised force (nv,)) over
    DAQ sample ``samples`` against the exact time-average over that sample of the continuous-time
    load, on a prescribed harmonic motion q = q_eq + Phi Re(A e^{i w t}) (w rad/s) with the lag
    states in their exact steady state, the hook fed the exact state at every call (qacc one physics
    step old, as the loop gives it). The motion is run in cosine and sine phase and the two combined
    into the complex response, so the errors do not depend on the phase at the sample. Per hold:
    (relative error, w H)."""
    import mujoco

    from rig.aero import tunnel

    m = article.model
    data = mujoco.MjData(m)
    rng = np.random.default_rng(3)
    A0 = (rng.standard_normal(tm.basis.m) + 1j * rng.standard_normal(tm.basis.m)) * 1e-3
    a = tm.rfa.lags * speed / tm.b_ref
    lag = (1j * w / (1j * w + a))[:, None]  # steady state of x' = eta' - a x
    out = {}
    for hold in holds:
        held_c = mean_c = 0
        for phase in (1.0, 1j):  # Re(-i A e^{iwt}) = Im(A e^{iwt}): held_c = held(A) + i held(-i A)
            A = A0 / phase
            PA = tm.projector @ (tm.basis.shapes @ A)  # the modal amplitudes as the hook projects them

            def state(t):
                e = np.exp(1j * w * t)
                return ((tm.basis.shapes @ (A * e)).real, (tm.basis.shapes @ (1j * w * A * e)).real,
                        (tm.basis.shapes @ (-w * w * A * e)).real, (lag * PA * e).real)

            hook = tunnel.WindTunnel(tm, speed, density, hold=hold)
            data.qpos[:] = article.qpos_eq
            mujoco.mj_forward(m, data)
            hook.reset(m, data)
            h, n = hook.h, hook.substeps
            H = n * h
            loads = []
            for i in range(0, (samples + 1) * n, 1 if hold == "step" else n):
                dq, v, _, x = state(i * h)
                data.qpos[:] = article.qpos_eq + dq
                data.qvel[:] = v
                data.qacc[:] = state(i * h - h)[2]
                if i == 0:
                    hook.X[:] = x
                hook.apply(m, data, i)
                if i >= samples * n:
                    loads.append(data.qfrc_applied.copy())
            t_m = (samples + 0.5) * H
            avg = np.sin(w * H / 2) / (w * H / 2) * np.exp(1j * w * t_m)
            zbar = np.concatenate([(PA * avg).real, (1j * w * PA * avg).real, (-w * w * PA * avg).real,
                                   (lag * PA * avg).real.reshape(-1)])
            held_c = held_c + phase * np.mean(loads, axis=0)  # "step": the per-step loads' mean over the sample
            mean_c = mean_c + phase * (hook.W @ zbar)  # the equilibrium's tare cancels: c = W_0 eta_eq
        scale = np.linalg.norm(mean_c)
        out[hold] = (np.linalg.norm(held_c - mean_c) / scale, w * H)
    return out


def test_midpoint_hold_equals_the_samples_mean_load_to_second_order(tunnel_model, nominal):
    """The holds' error orders (``rig.aero.tunnel``'s docstring) on harmonic motion at 2.5 and 5 Hz
    (omega H = 0.031, 0.063): the midpoint-held load equals the sample's time-averaged load to
    second order (doubling omega H quadruples its error, below (omega H)^2 / 4), the
    start-of-sample hold and the per-step loads' mean to first order only (doubling it doubles
    theirs); without the apparent-mass term (whose acceleration is a step older) those two are pure
    delays of H / 2 and h / 2. The midpoint hold's extrapolated apparent-mass loop is stable:
    the model's apparent-mass ratio lies below the bound."""
    import dataclasses

    from rig.aero import tunnel

    tm, aero = tunnel_model
    U, rho = 25.0, aero["density"]
    lo, hi = (_held_load_errors(nominal, tm, rho, U, 2 * np.pi * f, tunnel.HOLDS) for f in (2.5, 5.0))
    wH = lo["midpoint"][1]
    assert 3.6 < hi["midpoint"][0] / lo["midpoint"][0] < 4.4 and lo["midpoint"][0] < wH ** 2 / 4, (lo, hi)
    for hold in ("step", "sample"):
        assert 1.9 < hi[hold][0] / lo[hold][0] < 2.1 and lo[hold][0] > lo["midpoint"][0], (hold, lo, hi)
    no_mass = dataclasses.replace(tm, G=tm.G * (np.arange(len(tm.G)) != 2)[:, None, None])
    delay = _held_load_errors(nominal, no_mass, rho, U, 2 * np.pi * 2.5, ("step", "sample"))
    substeps = experiment.Rig(nominal).substeps  # H = substeps x h
    assert delay["sample"][0] == pytest.approx(wH / 2, rel=0.05) and delay["step"][0] == pytest.approx(wH / (2 * substeps), rel=0.05)
    assert 0 < tunnel.apparent_mass_ratio(tm, rho) < tunnel.midpoint_mass_bound(substeps)
    assert tunnel.midpoint_mass_bound(8) == pytest.approx(1 / 2.25) and tunnel.midpoint_mass_bound(4) == pytest.approx(1 / 2.5)


def test_the_load_hold_is_a_recorded_parameter_checked_before_any_work(tunnel_model, prm, tmp_path):
    """``[aero] load_hold`` (status and grounds in the parameter file) is the hook's default; a
    hold outside ``tunnel.HOLDS`` is refused, naming the value and where it came from, in the file,
    the hook and the wind-tunnel test (before any run)."""
    import tomllib

    from rig.aero import ironbird, tunnel

    tm, aero = tunnel_model
    text = Path(prm.source).read_text()
    entry = tomllib.loads(text)["aero"]["load_hold"]
    assert entry["status"] in ironbird.AERO_STATUSES and "rig.aero.tunnel" in entry["note"]
    assert aero["load_hold"] == entry["value"] == tm.hold and tm.hold in tunnel.HOLDS
    for hold in tunnel.HOLDS:
        hook = tunnel.WindTunnel(tm, 25.0, aero["density"], hold=hold)
        assert hook.hold == hold and hook.every_substep == (hold == "step")
    assert tunnel.WindTunnel(tm, 25.0, aero["density"]).hold == tm.hold
    with pytest.raises(ValueError, match="'zoh'"):
        tunnel.WindTunnel(tm, 25.0, aero["density"], hold="zoh")
    bad = tmp_path / "parameters.toml"
    bad.write_text(text.replace(f'load_hold = {{ value = "{entry["value"]}"', 'load_hold = { value = "zoh"'))
    with pytest.raises(ironbird.AeroParameterError, match=r"load_hold = 'zoh': expected one of step, sample, midpoint"):
        ironbird.aero_parameters(bad)
    with pytest.raises(wt.WindTunnelInputError, match="--hold 'zoh'"):
        wt.run_wind_tunnel(0, [10.0], tmp_path / "out", hold="zoh")
    assert not (tmp_path / "out").exists()
