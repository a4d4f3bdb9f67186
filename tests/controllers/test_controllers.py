"""Modal models, the controller suite, robustness figures and controller files (issue 5)."""

import control
import mujoco
import numpy as np
import pytest
from scipy.signal import butter, filtfilt

from rig.controllers import DesignError, hinf, lqg, suite
from rig.analysis.statespace import freqresp, is_stable, parts
from rig.analysis import lft, modal_model as mm, robustness, sampled_robustness
from rig.model import modal
from rig.model.reference import MODE_NAMES, fe_frequencies_hz


@pytest.fixture(scope="module")
def models(nominal):
    modes = modal.normal_modes(nominal.model, nominal.qpos_eq)
    return {"full": mm.rig_model(nominal, modes), "analytic": mm.analytic_model(nominal, modes),
            "fe-thesis": mm.fe_thesis_model(nominal, modes)}


@pytest.fixture(scope="module")
def fe_designs(models):
    return {n: suite.design(n, models["fe-thesis"]) for n in suite.NAMES}


def test_rig_model_matches_mujoco_step(nominal, models):
    """The full linear model's accelerometer response to a 1 N coil step is MuJoCo's (below 40 Hz)."""
    m, d = nominal.model, nominal.make_data()
    aid = m.actuator("coil_aileron_left").id
    sid = [m.sensor_adr[m.sensor(a).id] + 2 for a in mm.ACCELEROMETERS]  # z: the sensing axis
    mujoco.mj_forward(m, d)
    y0 = d.sensordata[sid].copy()
    n = int(0.3 / m.opt.timestep)
    sim = np.empty((n, 4))
    for i in range(n):
        d.ctrl[aid] = 1.0
        mujoco.mj_step(m, d)
        sim[i] = (d.sensordata[sid] - y0) * mm.IN_PER_M
    # Euler's sampled response leads the continuous one by about half a physics step (its first-order
    # timing error: 1.7 % of this comparison at 0.25 ms, 3.7 % at the mass-scaled 0.5 ms step, 0.5 % and
    # 1.2 % with it taken out); the linear model is compared at t_i + h/2, where Euler's sample lies.
    t = np.arange(2 * n) * (0.5 * m.opt.timestep)
    lin = np.asarray(control.forced_response(models["full"].ss(("aileron_left",)), t, np.ones_like(t)).outputs).T[1::2]
    b, a = butter(4, 40 * 2 * m.opt.timestep)
    fs, fl = filtfilt(b, a, sim, axis=0), filtfilt(b, a, lin, axis=0)
    assert np.linalg.norm(fs - fl) / np.linalg.norm(fs) < 0.03


def test_modal_models_follow_their_sources(models):
    an, fe = models["analytic"], models["fe-thesis"]
    assert an.names == MODE_NAMES == fe.names
    np.testing.assert_allclose(fe.frequencies_hz, fe_frequencies_hz(0))
    np.testing.assert_allclose(fe.damping_ratios, [0.12, 0.12, 0.08, 0.08, 0.02, 0.02], rtol=1e-9)
    np.testing.assert_allclose(an.damping_ratios, [0.12, 0.12, 0.08, 0.08, 0.02, 0.02], rtol=0.02)
    np.testing.assert_array_equal(fe.v_in, an.v_in)  # same shapes, other frequencies
    # The full model's first bending frequency is the analytic model's.
    i = models["full"].names.index("bending_1_sym")
    assert models["full"].frequencies_hz[i] == pytest.approx(an.frequencies_hz[0])


def test_lft_closes_to_the_perturbed_family(models):
    m6 = models["analytic"]
    U = lft.measured_U()
    G = lft.modal_lft(m6, U, mm.CONTROL_INPUTS)
    w = 2 * np.pi * np.linspace(1, 40, 120)
    for delta in (-1.0, 0.5, 1.3):
        a = freqresp(lft.close_delta(G, 6, delta), w)
        b = freqresp(m6.perturbed(delta, U).ss(), w)
        assert np.max(np.abs(a - b)) < 1e-9 * np.max(np.abs(b))
    f = m6.perturbed(1.0, U).frequencies_hz
    np.testing.assert_allclose(f, m6.frequencies_hz * np.sqrt(1 + 2 * np.array(list(U.values()))))


def test_ranks_and_balanced_truncation(models):
    sys6 = models["analytic"].ss()
    r = mm.controllability_observability(sys6)
    assert r["states"] == 12 and r["observability_rank"] == 12
    # In the calibrated geometry the aileron stingers (80 % span) sit on a node line of the second
    # antisymmetric bending mode: its input row is 0.5 % of the first bending's, below the PBH
    # tolerance, so the ailerons cannot move that mode (no design controls it). The four modes the
    # 4-mode designs control are controllable, and so is the sixth from the gust stingers.
    assert r["controllability_rank"] == 10
    B = models["analytic"].matrices(inputs=("aileron_left", "aileron_right"))[1]
    assert np.max(np.abs(B[-1])) < 0.01 * np.max(np.abs(B))
    four = models["analytic"].select(names=models["analytic"].names[:4]).ss()
    assert mm.controllability_observability(four)["controllability_rank"] == 8
    assert mm.controllability_observability(models["analytic"].ss(inputs=("gust_left", "gust_right")))["controllability_rank"] == 12
    hsv = mm.hankel_singular_values(sys6)
    assert np.all(np.diff(hsv) <= 1e-12 * hsv[0])
    red = mm.balanced_truncation(sys6, 8)
    assert red.nstates == 8
    with pytest.raises(mm.ModelError, match="order 13"):
        mm.balanced_truncation(sys6, 13)


def test_every_design_stabilises_its_design_model(fe_designs):
    for name, d in fe_designs.items():
        assert d.modes == suite.MODES[name]
        assert is_stable(d.closed_loop_A()), name
        assert d.K.ninputs == 4 and d.K.noutputs == 2


def test_lqg_raises_the_first_bending_damping(fe_designs, models):
    # The thesis: the regulator "theoretically" raises the least-damped pole's damping about 4x;
    # with its estimator weights (W = 1e-8, V as printed) the estimator stays slow, so the LQG
    # loop's least damping rises less.
    from rig.analysis.statespace import min_damping

    w = suite.lqg_2mode_weights()
    Pd, Kc = lqg.regulator(models["fe-thesis"].select(mm.MODE_SETS[2]), w["Q"], w["R"])
    A, B, _, _ = parts(Pd)
    assert min_damping(A - B @ Kc, 2.0) > 3 * 0.12
    assert min_damping(fe_designs["LQG"].closed_loop_A(), 2.0) > 0.125


def test_hinf_gammas(fe_designs):
    assert fe_designs["MS"].gamma < 1.0  # the floor (the thesis: 0.65)
    assert fe_designs["HinfLFT"].gamma <= 1.0  # certifies the modal LFT at |delta| <= 1


def test_discrete_controller_is_the_zoh_equivalent(fe_designs):
    from scipy.signal import cont2discrete

    f = np.linspace(0.5, 25, 100)
    w = 2 * np.pi * f
    for name, d in fe_designs.items():
        dc = d.discrete()
        # Exact: scipy's zero-order-hold map of the same realisation.
        Ad, Bd, Cd, Dd, _ = cont2discrete(tuple(np.asarray(x) for x in parts(d.K)), dc.dt, method="zoh")
        for ours, ref in zip((dc.A, dc.B, dc.C, dc.D), (Ad, Bd, Cd, Dd)):
            np.testing.assert_allclose(ours, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max(), err_msg=name)
        # And what it means: below 25 Hz (w T < 0.32) the held controller is the continuous one
        # behind half a sample of delay, to 1 % (the error grows as (w T)^2).
        z = np.exp(1j * w * dc.dt)
        Hd = np.array([dc.C @ np.linalg.solve(zz * np.eye(dc.n_states) - dc.A, dc.B) + dc.D for zz in z])
        Hc = freqresp(d.K, w)
        err = np.abs(Hd * np.exp(1j * w * dc.dt / 2)[:, None, None] - Hc).max() / np.abs(Hc).max()
        assert err < 0.01, (name, err)


def test_mu_reproduces_the_delta_sweep(fe_designs):
    for name in ("LQG", "MS"):
        d = fe_designs[name]
        U = lft.measured_U(d.model.names)
        sweep = sampled_robustness.continuous_sweep(d.model, d.K, U)
        assert robustness.mu_margin_pct(d.model, d.K, U) == pytest.approx(100 * sweep.rs.delta, rel=0.01), name


def test_robustness_figures_are_reproducible(models):
    d1 = suite.design("LQG", models["fe-thesis"])
    d2 = suite.design("LQG", models["fe-thesis"])
    a = robustness.multiplicative(d1.model.ss(), d1.K) + (sampled_robustness.continuous_sweep(d1.model, d1.K, lft.measured_U(d1.model.names)).rs,)
    b = robustness.multiplicative(d2.model.ss(), d2.K) + (sampled_robustness.continuous_sweep(d2.model, d2.K, lft.measured_U(d2.model.names)).rs,)
    assert a == b
    assert 0 < a[0] and 0 <= a[1] <= a[0]


def test_multiplicative_margin_of_a_known_loop():
    """A SISO loop with T = 1 / (s + 2) (peak 0.5): 20 % uncertainty is admitted 10 times over."""
    P = control.ss(control.tf([1], [1, 1]))
    K = control.ss([], [], [], [[-1.0]])  # u = -y
    rs, _ = robustness.multiplicative(P, K, omega=np.logspace(-3, 3, 400))
    assert rs == pytest.approx(100 / (0.2 * 0.5), rel=1e-3)


def test_controller_file_round_trip_runs_on_the_rig(fe_designs, nominal, tmp_path):
    from rig.experiment import signals
    from rig.experiment import DiscreteController, run_experiment

    dc = fe_designs["LQGF"].discrete()
    path = dc.save(tmp_path / "LQGF.npz")
    back = DiscreteController.load(path)
    for attr in ("A", "B", "C", "D"):
        np.testing.assert_array_equal(getattr(back, attr), getattr(dc, attr))
    assert back.name == "LQGF" and back.dt == dc.dt and back.output_unit == "N"
    run = run_experiment(nominal, signals.excitation("sym-sine-burst", 1.0, 0.5), back, seed=3)
    assert run.ok
    assert np.all(np.isfinite(run["control_output"])) and np.max(np.abs(run["control_output"])) > 0


def test_bad_designs_are_refused_with_the_cause(models):
    m2 = models["fe-thesis"].select(MODE_NAMES[:2])
    with pytest.raises(DesignError, match=r"LQG: Q is \(2, 2\)"):
        lqg.lqg(m2, np.eye(2), np.eye(2), name="LQG")
    with pytest.raises(DesignError, match="MS: no H-infinity controller reaches gamma = 0.1"):
        hinf.mixed_sensitivity(m2, gamma=0.1)
    with pytest.raises(DesignError, match="MS: weight W2 is improper"):
        hinf.mixed_sensitivity(m2, W2=control.tf([1, 0, 0], [1, 1]))
    with pytest.raises(DesignError, match="unknown controller 'LQR'"):
        suite.design("LQR", models["fe-thesis"])
    # A design that destabilises its own model: strong positive feedback of every accelerometer.
    bad = suite.Design("Bad", 2, control.ss([], [], [], 50.0 * np.ones((2, 4))), m2)
    with pytest.raises(DesignError, match="Bad: the design does not stabilise its own 2-mode model"):
        suite._check_stable(bad)


def test_model_sizes_are_checked():
    with pytest.raises(mm.ModelError, match="v_in has shape"):
        mm.ModalModel(("a",), np.array([5.0]), np.eye(1), np.zeros((3, 1)), np.zeros((4, 1)))


def test_rig_loop_of_a_zero_controller_is_the_open_loop(models):
    from rig.experiment import DiscreteController

    zero = DiscreteController(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros((2, 0)), np.zeros((2, 4)), 0.002)
    rho, _ = robustness.rig_loop_worst(models["full"], zero)
    assert rho < 1.0
    destabilising = DiscreteController(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros((2, 0)), 5.0 * np.ones((2, 4)), 0.002)
    assert not robustness.rig_loop_stable(models["full"], destabilising)[0]


@pytest.mark.parametrize("delay_steps, amplifier", [(1, True), (0, True), (8, False), (11, True)])
def test_rig_loop_model_is_the_loop_stepped_by_hand(models, fe_designs, delay_steps, amplifier):
    # The sampled-loop matrix against the loop written out as the rig runs it: the plant
    # integrated over eight substeps per sample, each output written delay_steps substeps after
    # its inputs were sampled, the amplifier's interval-mean force (1 - g) c[k] + g c[k-1], the
    # ADXL203 filter on the sampled acceleration.
    import scipy.linalg
    from rig.hardware.accelerometers import BANDWIDTH_HZ

    plant = models["full"].select(list(models["full"].names[:14]))
    dc = fe_designs["LQG"].discrete()
    dt, S = dc.dt, 8
    h = dt / S
    A, B, C, D = (np.asarray(x) for x in parts(plant.ss(mm.CONTROL_INPUTS)))
    E = scipy.linalg.expm(np.block([[A, B], [np.zeros((2, A.shape[0] + 2))]]) * h)
    Ph, Gh = E[:A.shape[0], :A.shape[0]], E[:A.shape[0], A.shape[0]:]
    a = np.exp(-2 * np.pi * BANDWIDTH_HZ * dt)
    g = robustness.amplifier_blend(robustness.AMPLIFIER_BANDWIDTH_HZ, dt) if amplifier else 0.0
    rng = np.random.default_rng(1)
    x, s, xk = rng.standard_normal(A.shape[0]), np.zeros(4), np.zeros(dc.A.shape[0])
    cmds = [np.zeros(2)] * 4
    force = lambda j: (1 - g) * cmds[j] + g * cmds[j - 1]  # noqa: E731  (j: index into cmds)
    held = np.zeros(2)
    steps = []
    for k in range(60):
        s = a * s + (1 - a) * (C @ x + D @ held)
        c = dc.C @ xk + dc.D @ s
        xk = dc.A @ xk + dc.B @ s
        cmds.append(c)
        for i in range(S):
            j = k * S + i - delay_steps  # the substep's output was written at substep j
            held = force(len(cmds) - 1 - (k - j // S)) if j >= 0 else np.zeros(2)
            x = Ph @ x + Gh @ held
        steps.append(x.copy())
    M = robustness.rig_loop_A(plant, dc, delay_s=delay_steps * h, amplifier_bandwidth_hz=robustness.AMPLIFIER_BANDWIDTH_HZ if amplifier else None)
    z = np.zeros(M.shape[0])
    z[:A.shape[0]] = np.random.default_rng(1).standard_normal(A.shape[0])  # the same start
    for k in range(60):
        z = M @ z
        np.testing.assert_allclose(z[:A.shape[0]], steps[k], rtol=1e-7, atol=1e-9 * np.abs(steps[0]).max(), err_msg=f"sample {k}")


def test_design_cli(tmp_path, capsys):
    from rig.experiments import design

    assert design.main(["--model-source", "identified", "--out", str(tmp_path)]) == 2
    assert "needs --identified" in capsys.readouterr().err
    assert design.main(["--model-source", "fe-thesis", "--out", str(tmp_path), "--controllers", "LQG,MS", "--plots", "off"]) == 0
    lines = (tmp_path / "design_report.csv").read_text().splitlines()
    assert lines[0].startswith("controller,modes,states,gamma,min_damping_open,min_damping_closed,stable_on_design_model,stable_on_rig_linear_model")
    assert [ln.split(",")[0] for ln in lines[1:]] == ["LQG", "MS"]
    assert (tmp_path / "LQG.npz").exists() and (tmp_path / "MS.npz").exists()
    with pytest.raises(SystemExit):
        design.main(["--out", str(tmp_path), "--controllers", "LQG,Nope"])


def test_disk_gain_margin_is_the_balanced_disk_in_db():
    # L = 4/(s+1)^3 (negative feedback) as P K with u = K y: the balanced disk of size a gives
    # the gain margin 20 log10((2 + a)/(2 - a)) dB, once.
    P = control.ss(control.tf([4.0], [1.0, 3.0, 3.0, 1.0]))
    K = control.ss([], [], [], [[-1.0]])
    out = robustness.disk_margins(P, K, omega=np.logspace(-2, 2, 2000))
    for where in ("input", "output"):
        a = out[f"dm_{where}"]
        assert 0 < a < 2
        assert out[f"dgm_{where}_db"] == pytest.approx(20 * np.log10((2 + a) / (2 - a)), rel=1e-9)


def test_multiplicative_margin_reads_a_lightly_damped_peak_exactly():
    # A 2 % mode whose peak falls between the points of the 700-point grid: ||T|| must be the true
    # peak (a fine local scan), not the grid's reading of it.
    grid = robustness.OMEGA
    i = np.searchsorted(grid, 2 * np.pi * 9.0)
    w_cl = np.sqrt(grid[i] * grid[i + 1])  # the closed-loop mode halfway between two grid points
    w0, z = w_cl / np.sqrt(1.5), 0.02  # with the gain below, the loop's mode sits at sqrt(1.5) w0
    P = control.ss(control.tf([w0 ** 2], [1.0, 2 * z * w0, w0 ** 2]))
    K = control.ss([], [], [], [[-0.5]])  # u = K y: negative feedback of gain 0.5
    rs, _ = robustness.multiplicative(P, K)
    T = lambda w: np.abs(0.5 * freqresp(P, w)[:, 0, 0] / (1 + 0.5 * freqresp(P, w)[:, 0, 0]))  # noqa: E731
    peak = T(np.linspace(0.9 * w_cl, 1.1 * w_cl, 400001)).max()
    assert T(grid).max() < 0.99 * peak  # the grid alone would read it low
    assert rs == pytest.approx(100.0 / (robustness.MULTIPLICATIVE_LEVEL * peak), rel=1e-5)


def test_python_control_bound_admits_disk_margins():
    import tomllib
    from pathlib import Path

    deps = tomllib.loads((Path(__file__).parents[2] / "pyproject.toml").read_text())["project"]["dependencies"]
    bound = next(d for d in deps if d.startswith("control"))
    assert bound.split(",")[0].replace(" ", "").startswith("control>=0.10.2"), bound
    assert hasattr(control, "disk_margins")


def test_sampled_sweep_names_its_limits_and_finds_crossings(models, fe_designs):
    from rig.analysis import sampled_robustness as sr
    from rig.experiment import DiscreteController

    full, U = models["full"], lft.measured_U(MODE_NAMES)
    zero = DiscreteController(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros((2, 0)), np.zeros((2, 4)), 0.002)
    m = sr.sampled_sweep(full, zero, U, performance=False)
    # The open loop never goes unstable: both ends are the family's, not margins.
    assert m.rs_minus.limit == m.rs_plus.limit == sr.SWEEP_LIMIT
    assert m.rs_plus.delta == pytest.approx(1 / (2 * max(abs(u) for u in U.values())), rel=1e-5)
    assert m.rs_minus.delta == pytest.approx(robustness.DELTA_CAP)
    # LQ spills over into the second torsion pair on the nominal rig: no margin at all, and where.
    lq = sr.sampled_sweep(full, fe_designs["LQ"].discrete(), U, performance=False)
    assert lq.rs.limit == sr.INSTABILITY and lq.rs.delta == 0.0
    assert 30 < lq.rs.frequency_hz < 36 and lq.rs.mode.startswith("out-of-table")
    # A found margin is a crossing: MS on its design model (continuous) is stable just inside it.
    from rig.analysis.statespace import closed_loop_A, is_stable

    d = fe_designs["MS"]
    ms = sr.continuous_sweep(d.model, d.K, U)
    f = ms.rs_plus
    assert f.limit == sr.INSTABILITY and 0.5 < f.delta < 3
    member = lambda delta: closed_loop_A(d.model.perturbed(delta, U).ss(mm.CONTROL_INPUTS), d.K)  # noqa: E731
    assert is_stable(member(f.delta - 2 * sr.TOL)) and not is_stable(member(f.delta + 2 * sr.TOL))


def test_robustness_cli_predicts_the_rig(tmp_path):
    import csv

    from rig.experiments import robustness as cli_robustness

    read_csv_rows = lambda path: list(csv.DictReader(open(path, newline="")))  # noqa: E731

    out = tmp_path / "rob"
    assert cli_robustness.main(["--model-source", "fe-thesis", "--out", str(out), "--controllers", "LQG,LQ", "--plots", "off"]) == 0
    rows = read_csv_rows(out / "robustness.csv")
    rig = {r["controller"]: r for r in rows if r["evaluated_on"] == "rig"}
    assert rig["LQ"]["rs_modal_limit"] == "instability" and float(rig["LQ"]["rs_modal_pct"]) == 0.0
    assert rig["LQG"]["rs_modal_limit"] == "sweep limit"  # a bound, said so, not a found margin
    assert {r["family"] for r in rows if r["evaluated_on"] != "rig-bags"} == {"modal delta"}
    bags = [r for r in rows if r["evaluated_on"] == "rig-bags"]
    assert sorted(r["family"] for r in bags if r["controller"] == "LQ") == [f"cfg{c} bags" for c in range(1, 7)]
    for r in bags:  # LQ is unstable on the nominal article already; LQG stays stable to each family's end
        if r["controller"] == "LQ":
            assert r["rs_modal_limit"] == "instability" and float(r["rs_modal_pct"]) == 0.0, r
        else:
            assert r["rs_modal_limit"] == "sweep limit" and float(r["delta_plus"]) == pytest.approx(float(r["family_delta_max"])), r
    check = read_csv_rows(out / "rig_check.csv")
    assert len(check) == 14 and {"rig_stable", "predicted_least_damped_hz"} <= set(check[0])
    for r in check:
        assert r["predicted_stable"] == r["rig_stable"] == ("True" if r["controller"] == "LQG" else "False"), r
    md = (out / "robustness.md").read_text()
    assert "| predicted \\ rig | rig stable | rig unstable |" in md and "agree in 14 of 14 cells" in md
    # The rig family's U: the measured U on the table modes, the twin's on the out-of-table modes below 50 Hz.
    u = {r["mode"]: r for r in read_csv_rows(out / "modal_uncertainty.csv")}
    assert {n for n in u if n in MODE_NAMES} == set(MODE_NAMES)
    oot = [r for n, r in u.items() if n not in MODE_NAMES]
    assert oot and all(r["U_source"].startswith("twin") and 2 < float(r["nominal_hz"]) < 50 for r in oot)
    assert "## The rig family's modal uncertainty" in md
