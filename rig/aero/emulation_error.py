"""The dry wind tunnel's emulation error, by source (issue 17 item 2).

The same flutter test (``wind_tunnel``: a 3-cycle sine burst on the gusts at the pre-test root's
frequency, a free decay, ERA on the encoders) on a ladder of rigs from the truth (the box forces
from the simulated state, held as ``[aero] load_hold`` says) to the full emulation (the four
stingers driven from the accelerometers' estimate), each variant's flutter speed found from its
growth rates (a secant search on the growth rate's zero, started from the truth's p-method speed):

- ``truth``: the virtual wind tunnel;
- ``reduction``: the four least-squares stinger forces at the attachment sites in place of the
  box forces, from the true state, at every physics step (the reduction alone);
- ``reduction+sampling``: the same computed once per DAQ sample from the state at its start,
  written after the loop's computational delay and held over the sample (adds delay and ZOH);
- ``emulated, true state``: the emulator with the simulated state in place of the estimate,
  its four forces through the rig's drive (adds the actuators: lookup, quantisation, deadzone,
  current loop, stiction, stroke); = the full emulation with the estimate switched off;
- ``emulated, ideal forces``: the full emulation with the actuators switched off (the four
  forces exactly, at the attachment sites, with the sample's timing);
- ``emulated, distributed``: the full emulation with the reduction switched off (the estimated
  state's box forces on every dof, with the sample's timing, no drive);
- ``emulated``: the full emulation (``--mode emulated``).

The delay and ZOH cannot be switched off while the estimate is on (the estimate exists only at
the samples); their share is the step from ``reduction`` to ``reduction+sampling``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rig.aero import emulation, ironbird, rfa as rfas, tunnel, wind_tunnel as wt

VARIANTS = ("truth", "reduction", "reduction+sampling", "emulated, true state", "emulated, ideal forces",
            "emulated, distributed", "emulated")
HEADER = ("config", "match", "variant", "flutter_speed_m_s", "flutter_frequency_hz", "speed_error_pct", "frequency_error_pct",
          "speeds_run")


@dataclass
class VariantResult:
    variant: str
    speed: float | None
    frequency_hz: float | None
    points: list  # (speed, growth, frequency)


class Bench:
    """One configuration's emulation test bench: the article, the tunnel and emulation models,
    the pre-test root, the burst."""

    def __init__(self, config: int, *, match: str = "suspension", density: float | None = None, decay_s: float = wt.DECAY_S,
                 seed: int = 1, parameters=None, configurations=None, extra_sites=()):
        import rig
        from rig.model import params as pm

        prm = pm.load(parameters) if parameters else pm.load()
        aero = ironbird.aero_parameters(prm.source)
        self.density = aero["density"] if density is None else density
        speeds = np.linspace(aero["speed_min"], aero["speed_max"], int(aero["speed_count"]))
        setup = ironbird.FlutterSetup(prm, aero, aero["mach"], self.density, speeds, configurations)
        self.article = rig.build_article(prm, setup.configuration(config))
        self.tm = tunnel.build(setup, config, self.article)
        self.em = emulation.build(self.tm, self.article, extra_sites)
        self.sweep = rfas.p_sweep(self.tm.basis, self.tm.rfa, self.density, speeds)
        self.watched = self.sweep.first
        self.config, self.match, self.decay_s, self.seed = config, match, decay_s, seed
        self.R = self.em.reduction(match)
        self.reduced = emulation.reduced_tunnel_model(self.tm, self.em.Batt, self.R)

    def growth(self, variant: str, U: float) -> tuple[float, float, str]:
        """(growth rate 1/s, frequency Hz, status) of the watched root at ``U`` on ``variant``."""
        from rig import experiment
        from rig.experiment import signals

        p_pre = wt.root_at(self.tm, self.density, U, self.sweep, self.watched.mode)
        f = abs(p_pre.imag) / (2 * np.pi)
        burst_s = wt.BURST_CYCLES / f
        n = int(round((burst_s + self.decay_s) * 500))
        volts = np.zeros((n, 2))
        b = signals.sine_dwell(burst_s, wt.BURST_V, frequency_hz=f)
        if wt.antisymmetric(self.watched.name):
            b[:, 1] *= -1
        volts[:len(b)] = b
        ctrl = None
        if variant == "truth":
            rig_ = experiment.Rig(self.article, physics_hook=tunnel.WindTunnel(self.tm, U, self.density))
        elif variant == "reduction":
            rig_ = experiment.Rig(self.article, physics_hook=tunnel.WindTunnel(self.reduced, U, self.density, hold="step"))
        elif variant == "reduction+sampling":
            # The state at the sample's start, as the emulator sees it (not extrapolated), delayed by SampledHook.
            inner = tunnel.WindTunnel(self.reduced, U, self.density, hold="sample")
            plain = experiment.Rig(self.article)  # the loop's step count and delay, as emulated_rig takes them
            rig_ = experiment.Rig(self.article, physics_hook=emulation.SampledHook(inner, plain.delay_substeps, plain.substeps,
                                                                                   plain.delay_fraction))
        else:
            state = "true" if variant == "emulated, true state" else "estimate"
            apply = {"emulated, ideal forces": "ideal", "emulated, distributed": "distributed"}.get(variant, "stingers")
            ctrl, rig_ = wt.emulated_rig(self.em, self.article, U, self.density, volts, match=self.match, state=state, apply=apply)
        run = rig_.run(volts, ctrl, n / 500, seed=self.seed)
        enc = run["encoder_m"] - run.tare["encoder_m"].data.mean(axis=0)
        ident = wt.identify_decay(enc, 500.0, int(round((burst_s + 1.0) * 500)), p_pre)
        if ident is None:
            return (math.inf if not run.ok else math.nan), math.nan, run.status
        return ident.growth_rate, ident.frequency_hz, run.status

    def flutter(self, variant: str, max_runs: int = 6, progress=None) -> VariantResult:
        """The variant's flutter speed: the growth rate's zero by secant steps from 0.95 and 1.05
        x the truth's p-method speed (the frequency interpolated alongside)."""
        v0 = self.watched.speed
        pts = []

        def at(U):
            g, f, st = self.growth(variant, U)
            pts.append((U, g, f))
            if progress:
                progress(variant, U, g, f, st)
            return g

        xs = [0.95 * v0, 1.05 * v0]
        gs = [at(x) for x in xs]
        for _ in range(max_runs - 2):
            if not all(np.isfinite(gs[-2:])) or gs[-1] == gs[-2]:
                break
            x_new = xs[-1] - gs[-1] * (xs[-1] - xs[-2]) / (gs[-1] - gs[-2])
            x_new = float(np.clip(x_new, 0.5 * v0, 2.5 * v0))
            if abs(x_new - xs[-1]) < 1e-3 * v0:
                break
            xs.append(x_new)
            gs.append(at(x_new))
            if abs(gs[-1]) < 2e-3:
                break
        good = sorted((p for p in pts if np.isfinite(p[1])), key=lambda p: p[0])
        for (u0, g0, f0), (u1, g1, f1) in zip(good, good[1:]):
            if g0 < 0 <= g1:
                w = -g0 / (g1 - g0)
                return VariantResult(variant, u0 + w * (u1 - u0), f0 + w * (f1 - f0), pts)
        near = min(good, key=lambda p: abs(p[1])) if good else None
        if near is not None and abs(near[1]) < 2e-3:
            return VariantResult(variant, near[0], near[2], pts)
        return VariantResult(variant, None, None, pts)


def error_breakdown(configs, out: Path | None = None, *, match: str = "suspension", variants=VARIANTS, progress=None, **bench):
    """The breakdown table over ``configs``: rows (config, match, variant, speed, frequency,
    errors against the truth run's, speeds run); written to ``out/emulation_error.csv`` and
    ``.md`` when ``out`` is given. ``bench``: ``Bench``'s options; with ``extra_sites`` (more
    force points, ideal forces only) the variants that drive the four stingers are refused and
    the match column reads e.g. ``suspension, 8 points``."""
    rows = []
    extra = bench.get("extra_sites", ())
    label = f"{match}, {4 + len(extra)} points" if extra else match
    driven = [v for v in variants if v in ("emulated, true state", "emulated")]
    if extra and driven:
        raise ValueError(f"variants {driven}: with extra force points {tuple(extra)} only the ideal-force variants run "
                         "(the rig drives four stingers)")
    unknown = [v for v in variants if v not in VARIANTS]
    if unknown:
        raise ValueError(f"variants {unknown}: expected some of {VARIANTS}")
    for c in configs:
        b = Bench(c, match=match, **bench)
        truth = None
        for v in variants:
            r = b.flutter(v, progress=progress)
            if v == "truth":
                truth = r
            es = 100 * (r.speed / truth.speed - 1) if r.speed and truth and truth.speed else None
            ef = 100 * (r.frequency_hz / truth.frequency_hz - 1) if r.speed and truth and truth.speed else None
            rows.append((c, label, v, r.speed, r.frequency_hz, es, ef, len(r.points)))
    if out is not None:
        write_tables(rows, Path(out))
    return rows


def _f(x, spec=".2f"):
    return "" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


def write_tables(rows, out: Path) -> list[Path]:
    import csv

    from rig.io import atomic_path, atomic_write_text

    out.mkdir(parents=True, exist_ok=True)
    with atomic_path(out / "emulation_error.csv") as tmp, open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(HEADER)
        w.writerows([(c, m, v, _f(s, ".4f"), _f(f, ".4f"), _f(es, ".3f"), _f(ef, ".3f"), n) for c, m, v, s, f, es, ef, n in rows])
    lines = ["| config | match | variant | flutter speed (m/s) | frequency (Hz) | speed error | frequency error |", "|---|---|---|---|---|---|---|"]
    pct = lambda x: f"{_f(x, '+.2f')} %" if _f(x) else "none"  # noqa: E731
    lines += [f"| {c} | {m} | {v} | {_f(s)} | {_f(f, '.3f')} | {pct(es)} | {pct(ef)} |" for c, m, v, s, f, es, ef, _ in rows]
    atomic_write_text(out / "emulation_error.md", "\n".join(lines) + "\n")
    return [out / "emulation_error.csv", out / "emulation_error.md"]
