"""Monte Carlo over sandbag configurations: N configurations drawn within the real ones' ranges
(``rig.model.configurations.random_configurations``), the open loop and each controller on each
with one test signal (the campaign's runs: the same store, keys and resumption), each draw's
modal delta fitted to its table-mode frequencies, and the robustness analysis's prediction of
its stability checked against the rig."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rig.analysis.disturbance_gain import BANDS_HZ
from rig.campaign import designs, runs
from rig.campaign.driver import (Execution, Loops, Submitter, load_inputs, make_tasks, manifest, on_workers, open_executor,
                                 prepare_loops, run_all, save_loops)
from rig.campaign.executor import submit_here
from rig.tables import write_csv

HEADER = ("draw", "controller", "band", "norm_db", "improves_on_ol", "fitted_delta", "inside_predicted_margin", "status",
          "predicted_correctly")
SUMMARY_HEADER = ("controller", "band", "completed", "mean_db", "std_db", "p5_db", "p50_db", "p95_db", "fraction_improves_on_ol",
                  "predicted_delta_min", "predicted_delta_max", "fraction_inside_predicted", "fraction_not_aborted",
                  "fraction_predicted_correctly")


@dataclass(kw_only=True)
class MonteCarloSpec(Execution):
    """``samples`` drawn configurations (seeded by ``draw_seed``) x the loops, one ``signal``."""

    out: Path
    samples: int
    signal: str = "white-noise"
    draw_seed: int = 0


@dataclass
class MonteCarloResult:
    spec: MonteCarloSpec
    rows: list[tuple]  # HEADER
    summary: list[list]  # SUMMARY_HEADER
    summaries: list[dict]
    counts: dict
    loops: Loops
    settings: runs.Settings

    def fraction_predicted_correctly(self) -> tuple[float, int] | None:
        """(fraction, pairs) of draw x controller pairs whose stability the analysis predicted."""
        judged = [r[8] for r in self.rows if r[8] != "" and r[2] == next(iter(BANDS_HZ))]
        return (float(np.mean(judged)), len(judged)) if judged else None


def fitted_delta(freqs: dict, nominal: dict, names: list[str]) -> float:
    """The modal delta of a draw: least squares of its table-mode frequencies (Hz) against the
    nominal configuration's, with the measured U of ``names``."""
    from rig.analysis import lft, robustness

    U = lft.measured_U(names)
    keys = [n for n in names if n in U]
    return robustness.fitted_delta(np.array([freqs[n] for n in keys]), np.array([nominal[n] for n in keys]), np.array([U[n] for n in keys]))


def summarise(rows, names, margins) -> list[list]:
    out = []
    for name in names:
        for band in BANDS_HZ:
            mine = [r for r in rows if r[1] == name and r[2] == band]
            v = np.array([r[3] for r in mine if r[3] != ""], dtype=float)
            better = [r[4] for r in mine if r[4] != ""]
            inside = [r[6] for r in mine if r[6] != ""]
            lo, hi = margins[name][:2] if name in margins else ("", "")
            stats = [float(np.mean(v)), float(np.std(v)), *(float(np.percentile(v, q)) for q in (5, 50, 95))] if v.size else [""] * 5
            right = [r[8] for r in mine if r[8] != ""]
            out.append([name, band, int(v.size), *stats, float(np.mean(better)) if better else "",
                        lo, hi, float(np.mean(inside)) if inside else "",
                        float(np.mean([r[7] == "ok" for r in mine])) if mine else "",
                        float(np.mean(right)) if right else ""])
    return out


def run_montecarlo(spec: MonteCarloSpec) -> MonteCarloResult:
    """Draw, claim ``spec.out``, run every task not stored yet; write montecarlo.csv, draws.csv and
    montecarlo_summary.csv. Raises Refused (or runs.SpecMismatch) before any run."""
    from rig.analysis import mode_uncertainty
    from rig.model.configurations import random_configurations

    executor = None
    try:
        settings = runs.Settings(duration_s=spec.duration_s, seed=spec.seed, hardware_seed=spec.hardware_seed)
        prm, configs = load_inputs(spec.loops)
        mode_uncertainty.max_hz(spec.loops.parameters)  # a bad [uncertainty] entry fails here, not after the runs
        draws = random_configurations(configs, prm, spec.samples, spec.draw_seed)
        executor = open_executor(spec.workers, spec.scheduler)
        # The margin sweeps' survey and each sweep are tasks ahead of the runs on a cluster
        # (designs.PRIORITY, below the designs; driver.on_workers), here otherwise: one worker
        # surveys and sweeps before the runs, as one core would.
        submit = executor.submit if on_workers(executor, spec.loops) else submit_here
        targets, store = [configs[0]] + draws, runs.Store(spec.out)  # the nominal article for the reference frequencies and norms
        submitter = Submitter(executor, store, targets, [spec.signal], settings, prm, modal_frequencies=True)
        surveyed = submit(designs.uncertainty, spec.loops.parameters, spec.loops.configurations, priority=designs.PRIORITY - 1)
        loops = prepare_loops(spec.loops, ready=submitter, executor=executor)
        swept = {n: submit(designs.margins, n, d, surveyed, priority=designs.PRIORITY - 2) for n, d in loops.designs.items()}
        if submit is submit_here:
            surveyed.result()  # done here: a failed survey raises before any run
        todo = make_tasks(targets, [spec.signal], loops, settings, prm, modal_frequencies=True)
        runs.claim_folder(spec.out, manifest("montecarlo", loops, settings, prm, spec.loops.model_source, samples=spec.samples,
                                             draw_seed=spec.draw_seed, signal=spec.signal), "montecarlo")
        save_loops(loops, spec.out)
        summaries, counts = run_all(todo, store, executor, "montecarlo", submitted=submitter)
        counts["start_s"] = executor.start_s
        margins = {n: f.result() for n, f in swept.items()}
    finally:
        if executor is not None:
            executor.close()
    counts["workers_cpu_s"] = executor.workers_cpu_s

    names = loops.names
    by = {(s["spec"]["configuration"]["id"], s["spec"]["loop"]): s for s in summaries}
    nominal_f = by[(0, runs.OPEN_LOOP)].get("table_frequencies_hz", {})
    rows, draw_rows = [], []
    for i, cfg in enumerate(draws):
        ol = by[(cfg.id, runs.OPEN_LOOP)]
        freqs = ol.get("table_frequencies_hz", {})
        bags = {b.wing: b for b in cfg.sandbags}
        draw_rows.append([i] + [x for w in ("left", "right") for x in ((bags[w].mass, bags[w].span, bags[w].chord_fraction) if w in bags else (0.0, "", ""))]
                         + [freqs.get(n, "") for n in sorted(nominal_f)])
        for name in names:
            s = by[(cfg.id, name)]
            delta, inside = "", ""
            if name in margins and freqs:
                lo, hi, modes = margins[name]
                delta = fitted_delta(freqs, nominal_f, modes)
                inside = bool(lo < delta < hi)
            for band in BANDS_HZ:
                v = s["norms_db"][band]
                better = "" if name == runs.OPEN_LOOP or not (s["status"] == "ok" and ol["status"] == "ok") else bool(v < ol["norms_db"][band])
                right = "" if inside == "" else bool(inside == (s["status"] == "ok"))
                rows.append((i, name, band, "" if not np.isfinite(v) else round(float(v), 3), better, delta, inside, s["status"], right))
    out = Path(spec.out)
    write_csv(out / "montecarlo.csv", HEADER, rows)
    write_csv(out / "draws.csv", ["draw", "left_mass_kg", "left_span_m", "left_chord_fraction", "right_mass_kg", "right_span_m",
                                  "right_chord_fraction"] + [f"{n}_hz" for n in sorted(nominal_f)], draw_rows)
    summary = summarise(rows, names, margins)
    write_csv(out / "montecarlo_summary.csv", SUMMARY_HEADER, summary)
    return MonteCarloResult(spec, rows, summary, summaries, counts, loops, settings)
