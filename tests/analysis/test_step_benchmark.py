"""The physics-step candidates' fidelity figures (what the README's verdicts rest on), not their timings."""

import mujoco

from rig.analysis import step_benchmark as sb


def test_candidates_fidelity_supports_the_verdicts(prm):
    by_name = {c.name: c for c in sb.CANDIDATES}
    pick = [sb.CANDIDATES[0]] + [by_name[n] for n in (
        "warmstart on (before)", "sensors on each sample's last substep only (the per-sample loop's)",
        "modal dampers thinned at 3 % (was 1 %)", "unscaled, Euler 0.5 ms",
        "unscaled, Euler 0.25 ms (the default before mass scaling)")]
    rows = {r.name: r for r in sb.step_candidates(prm, 0, duration_s=0.1, repeat=1, candidates=pick)}
    first = rows[pick[0].name]
    assert first.ratio == 1.0 and first.frequency_change_pct == 0.0 and first.status == "ok"
    assert first.damping_error_pct < 0.2  # the table's damping, as stepped
    warm = rows["warmstart on (before)"]
    assert warm.response_difference < 1e-8 and warm.frequency_change_pct == 0.0
    assert rows["sensors on each sample's last substep only (the per-sample loop's)"].response_difference == 0.0
    thin = rows["modal dampers thinned at 3 % (was 1 %)"]
    assert thin.wraps < first.wraps and thin.other_damping_change_pct > 10  # leaks onto the other modes
    # Without the armature a 0.5 ms step is unstable; the committed (mass-scaled 0.5 ms) setting
    # and the unscaled 0.25 ms one agree to Euler's own discretisation error.
    assert rows["unscaled, Euler 0.5 ms"].status == "unstable" and rows["unscaled, Euler 0.5 ms"].spectral_radius > 1
    unscaled = rows["unscaled, Euler 0.25 ms (the default before mass scaling)"]
    assert unscaled.status == "ok" and unscaled.frequency_change_pct < 0.1 and unscaled.damping_error_pct < 0.2
    assert unscaled.other_damping_change_pct < 0.5 and unscaled.response_difference < 0.05


def test_the_committed_setting_starts_the_solver_cold(prm, configs):
    from rig.model.build import build_article

    m = build_article(prm, configs[0]).model
    assert m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_WARMSTART
    assert prm["simulation"]["solver_warmstart"] == 0


def test_the_bench_interleaves_its_rows_and_charges_a_stopped_run_per_step():
    calls = []

    def case(name, out):
        def fn():
            calls.append(name)
            return out
        return fn

    rows, rounds = sb.timed_rows([("a", case("a", "ok")), ("b", case("b", ("aborted: x", 50))), ("c", case("c", ("ok", 100)))], 3, 100)
    assert calls == ["a", "b", "c"] * 3  # every round runs each row once, in turn
    by = {name: (cpu, status) for name, cpu, status in rows}
    assert [r[0] for r in rows] == ["a", "b", "c"] and by["a"][1] == by["c"][1] == "ok"
    assert by["b"][1] == "aborted: x (CPU scaled from its 50 of 100 steps)"
    assert all(cpu >= 0 for cpu, _ in by.values()) and all(len(rounds[n]) == 3 for n in "abc")
    assert by["a"][0] == min(rounds["a"]) and by["b"][0] == min(rounds["b"])  # b's rounds already scaled per step
    assert sb.paired_ratios({"x": [2.0, 3.0], "y": [1.0, 2.0]}, "x", "y") == [2.0, 1.5]


def test_the_bench_rows_on_the_ground_run_the_same_steps(prm, configs):
    from rig.experiment import Rig, signals
    from rig.model.build import build_article

    rig = Rig(build_article(prm, configs[0]))
    cases = sb.loop_cases(rig, signals.excitation("chirp", 0.1, 1.0, input="both"), 0.1, 1)
    assert [n for n, _ in cases][:4] == ["bare mj_step (one call)", f"bare mj_step(nstep={rig.substeps}) per sample",
                                         "bare, driven by the chirp's coil forces", "bare, driven, sensors on last substep"]
    assert [n for n, _ in cases][4:] == ["open loop (rollout)", "open loop (per-sample loop)", "closed loop (10-state controller)"]
    assert all(fn() == "ok" for _, fn in cases)
