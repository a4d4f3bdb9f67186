"""The flutter campaign's report (``ironbird campaign --wind-tunnel``), in the style of the
thesis's tables: configurations as rows, the open loop and each controller as columns, one table
per tunnel mode (truth, emulated), each controller's gain in % of the open loop's flutter speed;
then the emulation's error against the truth per loop, the runs of every series, the settings and
the timing.

Input: ``rig.campaign.flutter_campaign``'s result rows (``HEADER``: config, mode, controller,
flutter_speed_m_s, flutter_frequency_hz, method) and point rows (``POINT_HEADER``). A lower bound
(no instability found up to the search's maximum) is shown as "> V" and its gain as "> +G %".
"""

from __future__ import annotations

import math
from pathlib import Path

from rig.aero import wind_tunnel as wt
from rig.campaign import flutter_campaign as fc
from rig.io import atomic_write_text
from rig.tables import markdown


def _num(v) -> float:
    return v if isinstance(v, float) and math.isfinite(v) else math.nan


def _kind(method: str) -> str:
    return ">" if method.startswith("lower bound") else "<" if method.startswith("upper bound") else "=" if _found(method) else ""


def _found(method: str) -> bool:
    return method.startswith((fc.CROSSING, "bracket top"))  # a crossing's method may end with its votes


def _cell(row, bracket=None) -> str:
    if row is None:
        return "-"
    v, f, method = _num(row[3]), _num(row[4]), row[5]
    k = _kind(method)
    if not k or not math.isfinite(v):
        return method.split(" (")[0]
    if k != "=":
        return f"{k} {v:.2f}"
    if method.startswith("bracket top") and bracket is not None:
        return f"{bracket[0]:.2f}-{bracket[1]:.2f} m/s ({'floor' if 'noise floor' in method else 'stop'})"
    return f"{v:.2f} m/s, {f:.3f} Hz" if math.isfinite(f) else f"{v:.2f} m/s"


def gain_pct(row, open_loop, bracket=None) -> str:
    """The controller's flutter speed over the open loop's, in % ("> +G %" for a lower bound, a
    range for a bracket whose top the interlock stopped)."""
    if row is None or open_loop is None or _kind(open_loop[5]) != "=":
        return "-"
    k, v, v0 = _kind(row[5]), _num(row[3]), _num(open_loop[3])
    if not k or not (math.isfinite(v) and math.isfinite(v0)):
        return "-"
    if row[5].startswith("bracket top") and bracket is not None:
        return f"{100 * (bracket[0] / v0 - 1):+.1f}..{100 * (bracket[1] / v0 - 1):+.1f} %"
    g = f"{100 * (v / v0 - 1):+.1f} %"
    return g if k == "=" else f"{k} {g}"


def tables(rows, configs, modes, controllers, brackets=None) -> str:
    """Per mode: rows configurations; columns the open loop, then each controller and its gain.
    ``brackets``: {(config, mode, controller): (low, high) m/s} of the searches, for the rows whose
    bracket top the interlock stopped (shown as the range)."""
    idx = {(r[0], r[1], r[2]): r for r in rows}
    brackets = brackets or {}
    loops = [c for c in controllers if c != fc.OPEN_LOOP]
    out = []
    for mode in modes:
        header = ["config", "open loop"] + [h for c in loops for h in (c, f"{c} gain")]
        body = []
        for cid in configs:
            ol = idx.get((cid, mode, fc.OPEN_LOOP))
            body.append([str(cid), _cell(ol, brackets.get((cid, mode, fc.OPEN_LOOP)))]
                        + [x for c in loops for x in (_cell(idx.get((cid, mode, c)), brackets.get((cid, mode, c))),
                                                      gain_pct(idx.get((cid, mode, c)), ol, brackets.get((cid, mode, c))))])
        out.append(f"### {mode}: flutter speed (m/s) and frequency (Hz); gain = the loop's flutter speed over the open loop's\n\n"
                   + markdown(header, body))
    return "\n".join(out)


def emulation_error(rows, configs, controllers) -> str:
    """Per configuration and loop: the emulated flutter speed and frequency against the truth's (%),
    where both are growth-rate zero crossings."""
    idx = {(r[0], r[1], r[2]): r for r in rows}
    header = ["config"] + [h for c in controllers for h in (f"{c} speed", f"{c} frequency")]
    body = []
    for cid in configs:
        line = [str(cid)]
        for c in controllers:
            t, e = idx.get((cid, "truth", c)), idx.get((cid, "emulated", c))
            if t is None or e is None or not t[5].startswith(fc.CROSSING) or not e[5].startswith(fc.CROSSING):  # both found, not a bound or a stop
                line += ["-", "-"]
                continue
            ft, fe = _num(t[4]), _num(e[4])
            line += [f"{100 * (e[3] / t[3] - 1):+.2f} %", f"{100 * (fe / ft - 1):+.2f} %" if math.isfinite(ft * fe) else "-"]
        body.append(line)
    return ("### Emulated against truth: flutter speed and frequency error (%)\n\n" + markdown(header, body))


def report_markdown(result: fc.FlutterCampaignResult) -> str:
    spec, counts = result.spec, result.counts
    controllers = list(dict.fromkeys(r[2] for r in result.rows))
    configs, modes = list(spec.configs), list(spec.modes)
    text = [
        "# Flutter campaign (the virtual wind tunnel, issue 17 item 5)\n",
        f"Configurations {', '.join(map(str, configs))}; modes {', '.join(modes)}; loops {', '.join(controllers)}. "
        f"Each run: a {wt.BURST_CYCLES}-cycle sine burst on the gusts at the pre-test root's frequency ({wt.BURST_V:g} V; with a "
        "law on, sized to the law's predicted noise floor within the stroke, `rig.aero.law_on.burst_volts`, its volts in each "
        f"run's amplitude_v), {spec.decay_s:g} s of free decay, "
        "ERA on the encoders, with a law on the envelope above the floor (`rig.aero.wind_tunnel`); "
        f"seed {spec.seed}; at most {spec.max_runs} speeds per series, the search "
        f"up to {spec.max_factor:g} x the open loop's p-method flutter speed. With a law on, a speed whose seed-{spec.seed} "
        f"run reads growth from a fit (growing, or stopped on the growing-response rule) is run again at seeds {spec.seed + 1} "
        f"and {spec.seed + 2}, and its side is the {fc.VOTE_SEEDS} records' vote (`rig.campaign.flutter_search`; the methods "
        "table lists the votes).\n",
        f"{counts['ran']} runs ran, {counts['reused']} reused from the folder, {counts['failed']} failed; "
        f"{counts['wall_s']:.1f} s wall on {result.executor}; the runs of these series cost {counts['cpu_s']:.0f} CPU s "
        "(their workers' process time, reused runs included).\n",
        tables(result.rows, configs, modes, controllers, brackets(result)),
        "A range \"a-b m/s (stop)\": decaying at a, the run at b stopped by the interlock with no growing fit (its cause in "
        "the methods table: a limit of the rig, such as an armature's stroke or an accelerometer's range, or flutter); "
        "the flutter speed, or the rig's limit, lies between. \"a-b m/s (floor)\": the run at a decayed to the law's "
        "noise floor within a period (no rate to interpolate), the run at b grew or was stopped.\n",
    ]
    growing_ok = [q for q in result.points if q[7] == "growing" and q[8] == "ok"]
    stopped = [q for q in result.points if q[7].startswith("stopped")]
    text.append(f"Safety: {len(stopped)} runs stopped by the interlock (data kept, `run status` below); {len(growing_ok)} runs "
                "above flutter (growing) ended without an interlock stop" + (": " + ", ".join(
                    f"cfg {q[0]} {q[1]} {q[2]} {q[3]:.2f} m/s" for q in growing_ok) if growing_ok else "") + ".\n")
    if set(modes) >= {"truth", "emulated"}:
        text.append(emulation_error(result.rows, configs, controllers))
    text.append("### Predictions (the model, before any run)\n\n" + markdown(
        ["config", "p-method V_f (m/s)", "f_f (Hz)", "watched root"] + [f"{c} (m/s)" for c in controllers],
        [[str(c), f"{p['v_f']:.3f}", f"{p['f_f']:.4f}", p["watched"]]
         + [("-" if p["loops"][n][0] is None else f"{p['loops'][n][0]:.2f}") + ("" if p["loops"][n][0] is not None else f" ({p['loops'][n][2]})")
            for n in controllers]
         for c, p in sorted(result.predictions.items()) if c in configs]))
    text.append("### Methods\n\n" + markdown(["config", "mode", "controller", "method"], [r[:3] + (r[5],) for r in result.rows]))
    text.append("### Runs (wind_tunnel.csv)\n\n" + markdown(
        ["config", "mode", "controller", "speed (m/s)", "seed", "frequency (Hz)", "growth rate (1/s)", "status", "run status"],
        [(p[0], p[1], p[2], f"{p[3]:.3f}", p[10], _fmt(p[4], 4), _fmt(p[6], 4), p[7], p[8]) for p in result.points]))
    return "\n".join(text)


def brackets(result: fc.FlutterCampaignResult) -> dict:
    return {(s.config, s.mode, s.controller): s.bracket() for s in result.series if s.bracket() is not None}


def _fmt(v, digits: int) -> str:
    return f"{v:.{digits}f}" if isinstance(v, float) and math.isfinite(v) else "-"


def run_and_report(spec: fc.FlutterCampaignSpec, progress=None) -> tuple[fc.FlutterCampaignResult, str]:
    """Run the campaign (``flutter_campaign.run_flutter_campaign``) and write ``flutter_campaign.md``;
    returns (the result, the mode tables as markdown)."""
    result = fc.run_flutter_campaign(spec, progress)
    path = Path(spec.out) / "flutter_campaign.md"
    atomic_write_text(path, report_markdown(result))
    result.files.append(path)
    controllers = list(dict.fromkeys(r[2] for r in result.rows))
    return result, tables(result.rows, list(spec.configs), list(spec.modes), controllers, brackets(result))
