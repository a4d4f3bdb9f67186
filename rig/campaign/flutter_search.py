"""The flutter campaign's search for one series' flutter speed (``rig.campaign.flutter_campaign``):
which speeds to run next from the points run so far, and the result they give.

A point is a run's summary: ``point.speed_m_s`` (m/s), ``status`` (``wind_tunnel``'s: decaying,
growing, stopped by the interlock..., not identified), ``growth_rate_1_s`` (1/s, nan when none was
fitted), ``frequency_hz``, ``run_status`` (the rig's), ``point.seed`` (the run's noise seed; absent:
the series' seed). Pure functions of the points: a campaign rerun with the same stored points walks
the same speeds and asks for the same seeds.

**The law-on vote.** With a suppression law on, the law damps the response into the accelerometer
noise floor within a couple of periods, and a growth verdict read there rests on one realisation
of the noise (the on-line growth rule can read a swell of the noise as growth). So in a law-on
series (controller != ``OPEN_LOOP``) a speed whose run at the series' seed s reads growth from a
fit (status ``growing``, or stopped by the interlock's growing-response rule) is run again at
seeds s+1 .. s+``VOTE_SEEDS``-1, each run stopped by its own interlock as any, and the speed's side
is the vote of its records: decaying only when more records decay than grow (a stop of any kind
counts as growing, a record not identified casts no vote, a tie is growing, the conservative
side). An amplitude stop (saturation, a stroke limit) is evidence in the response's amplitude, not
a fit in the floor, and is not re-run. Nor is a decaying verdict: the vote confirms an onset, as a
test engineer does before calling flutter; the failure it answers is the floor's noise read as
growth (a false decay, noise hiding a growth, stays as possible as before). The open loop is not
voted: near its flutter its record rides well above the noise floor for the whole decay, where a
law's sinks into the floor within a couple of periods. The speed's growth rate
(for the secant and the crossing) is the upper median of its majority side's fitted rates (the
median of three; of two, the larger: on either side of the crossing the one that moves it down; a
stop or a fall to the floor has no rate to interpolate on and stands for the speed only when no
record of the majority has one). ``max_runs`` counts speeds, not records: a vote does not shorten
the search.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rig.aero import wind_tunnel as wt

OPEN_LOOP = "none"
DESIGN_LIMIT = "design limit"  # a point's status when the law has no design at its speed
CROSSING = "tunnel: growth-rate zero crossing"
FIRST_PAIR = (0.97, 1.03)  # x the prediction
JUST_ABOVE = 1.05  # x V_f: a suppression law's first run, above the open loop's flutter
STABLE_START = 1.2  # x V_f: the first speed when the model's loop is stable up to the maximum
MIN_STEP, MAX_STEP = 1.03, 1.15  # an extension's ratio to the last speed
OVERSHOOT = 1.02  # an extension aims this far past the secant's zero, to bracket it
TIGHT = 1.07  # a bracket this narrow (ratio) is final; wider ones are narrowed
MAX_RUNS = 4
MAX_FACTOR = 2.0  # the search's maximum, x V_f
MIN_FACTOR = 0.5  # and its minimum
SPEED_DECIMALS = 3  # speeds run to the mm/s: the keys do not depend on the last bits of a prediction
VOTE_SEEDS = 3  # records at a law-on speed whose first run read growth from a fit: the vote's size


def _side(p: dict) -> int:
    """-1 below flutter (decaying, also to a law's noise floor within a period), +1 above (growing or stopped by the interlock), 0 unknown."""
    s = p["status"]
    return -1 if s.startswith("decaying") else 1 if (s == "growing" or s.startswith("stopped by the interlock")) else 0


def growth_verdict(p: dict) -> bool:
    """The run read growth from a fit of its decay: ``growing``, or stopped by the interlock's growing-response
    rule (not by an amplitude limit: saturation, stroke)."""
    s = p["status"]
    return s == "growing" or (s.startswith("stopped by the interlock") and "growing response" in (s + p.get("run_status", "")))


def seed_of(p: dict, default: int) -> int:
    return int(p["point"].get("seed", default))


def _vote_rank(p: dict) -> float:
    g = p["growth_rate_1_s"]
    return g if math.isfinite(g) else math.inf if _side(p) > 0 else -math.inf  # a stop: fastest; a fall to the floor: slowest


def voted(records: list[dict]) -> tuple[int, dict]:
    """(side, the record standing for the speed) from one speed's records: decaying (-1) when more
    decay than grow (a record not identified casts no vote; a tie is growing); the upper median by
    growth rate of the majority's records with a fitted rate (the secant's), of all the majority's
    when none has one."""
    down = [p for p in records if _side(p) < 0]
    up = [p for p in records if _side(p) > 0]
    side, majority = (-1, down) if len(down) > len(up) else (1, up)
    ranked = sorted([p for p in majority if math.isfinite(p["growth_rate_1_s"])] or majority, key=_vote_rank)
    return side, ranked[len(ranked) // 2]


def _secant_zero(a: dict, b: dict) -> float | None:
    ga, gb = a["growth_rate_1_s"], b["growth_rate_1_s"]
    if not (math.isfinite(ga) and math.isfinite(gb)) or gb <= ga:
        return None
    va, vb = a["point"]["speed_m_s"], b["point"]["speed_m_s"]
    return va + (vb - va) * (-ga) / (gb - ga)


def stop_reason(p: dict) -> str:
    """Why the interlock stopped a point's run, in short, and its growth rate if fitted before the stop."""
    why = p.get("run_status", "").removeprefix("aborted: ").split(" (t = ")[0] or "no reason recorded"
    g = p["growth_rate_1_s"]
    return why + (f", growth {g:+.3g} 1/s fitted before the stop" if math.isfinite(g) else ", no growth fitted")


def speed_of(p: dict) -> float:
    return p["point"]["speed_m_s"]


def _bracket(known: list[dict]) -> tuple[dict, dict] | None:
    for a, b in zip(known, known[1:]):
        if _side(a) < 0 < _side(b):
            return a, b
    return None


@dataclass
class Series:
    """One (config, mode, controller)'s search: its prediction and the points run so far."""

    config: int
    mode: str
    controller: str
    v_f: float  # the open loop's p-method flutter speed (m/s)
    prediction: float | None  # m/s; None: see ``predicted_stable``
    predicted_stable: bool  # the model's loop is stable up to the maximum
    max_runs: int = MAX_RUNS
    max_factor: float = MAX_FACTOR
    points: list[dict] = field(default_factory=list)  # point summaries, every seed's
    failed: str | None = None
    design_limit: float | None = None  # m/s: the law has no design there, the search ends below it
    seed: int = 1  # the campaign's: every speed's first run; a vote's runs take the next ones

    @property
    def v_max(self) -> float:
        return self.max_factor * self.v_f

    @property
    def v_min(self) -> float:
        return MIN_FACTOR * self.v_f

    def primaries(self) -> list[dict]:
        """Each speed's run at the series' seed, by speed."""
        return sorted((p for p in self.points if seed_of(p, self.seed) == self.seed), key=speed_of)

    def _votes(self, p: dict) -> list[dict] | None:
        """A primary's vote, its records by seed (the missing ones absent); None when it is not voted."""
        if self.controller == OPEN_LOOP or not growth_verdict(p):
            return None
        seeds = range(self.seed, self.seed + VOTE_SEEDS)
        at = {seed_of(q, self.seed): q for q in self.points if speed_of(q) == speed_of(p) and seed_of(q, self.seed) in seeds}
        return [at[k] for k in seeds if k in at]

    def pending(self) -> list[tuple[float, int]]:
        """(speed m/s, seed) of the votes' runs still to run."""
        out = []
        for p in self.primaries():
            votes = self._votes(p)
            if votes is not None:
                have = {seed_of(q, self.seed) for q in votes}
                out += [(speed_of(p), k) for k in range(self.seed, self.seed + VOTE_SEEDS) if k not in have]
        return out

    def decided(self) -> list[tuple[int, dict, list[dict] | None]]:
        """Per speed run, by speed: (side, the record standing for it, the vote's records or None)."""
        out = []
        for p in self.primaries():
            votes = self._votes(p)
            out.append((_side(p), p, None) if votes is None else (*voted(votes), votes))
        return out

    def known(self) -> list[dict]:
        """The speeds whose side is told, one record each (a vote's: ``voted``, over the records run so far), by speed."""
        return [p for side, p, _ in self.decided() if side != 0]

    def next_runs(self) -> list[tuple[float, int]]:
        """(speed m/s, seed) of the runs to run next: a pending vote's, else the search's next speeds at
        the series' seed; [] when the search is over."""
        if self.failed is not None:
            return []
        return self.pending() or [(v, self.seed) for v in self.next_speeds()]  # a design limit ends the speeds, not a vote

    def next_speeds(self) -> list[float]:
        """The new speeds (m/s) to run next at the series' seed; [] when the search is over or a vote is
        pending (the campaign runs ``next_runs``)."""
        if self.failed is not None or self.design_limit is not None or self.pending():
            return []
        if not self.points:
            if self.prediction is not None:
                first = [f * self.prediction for f in FIRST_PAIR]
            elif self.predicted_stable:
                first = [STABLE_START * self.v_f, self.v_max]
            else:
                first = [f * self.v_f for f in FIRST_PAIR]
            if self.controller != OPEN_LOOP:
                # A law's flutter speed is its loop's first instability going up in speed, and a
                # law can lose the loop just above the open loop's flutter while a higher speed
                # decays (measured: FS-LQG at 1.05 V_f, README): look there first.
                first = [JUST_ABOVE * self.v_f] + [v for v in first if v > JUST_ABOVE * self.v_f * (1 + 1e-9)][:1]
            return [round(v, SPEED_DECIMALS) for v in first]
        if len(self.primaries()) >= self.max_runs:
            return []
        v = self._next()
        done = {speed_of(p) for p in self.points}
        return [] if v is None or round(v, SPEED_DECIMALS) in done else [round(v, SPEED_DECIMALS)]

    def _next(self) -> float | None:
        known = self.known()
        if not known:
            return None
        br = _bracket(known)
        if br is not None:
            a, b = br
            va, vb = speed_of(a), speed_of(b)
            if vb / va <= TIGHT:
                return None
            x = _secant_zero(a, b) or (va + vb) / 2
            return float(np.clip(x, va + 0.15 * (vb - va), vb - 0.15 * (vb - va)))
        if all(_side(p) < 0 for p in known):
            top = known[-1]
            vt = speed_of(top)
            if vt >= self.v_max * (1 - 1e-9):
                return None
            x = _secant_zero(known[-2], top) if len(known) >= 2 else None
            x = MAX_STEP * vt if x is None else float(np.clip(OVERSHOOT * x, MIN_STEP * vt, MAX_STEP * vt))
            return self._short_of_unknown(vt, min(x, self.v_max))
        if _side(known[0]) > 0:  # the lowest speed run is unstable: bracket from below
            low = known[0]
            vl = speed_of(low)
            if vl <= self.v_min * (1 + 1e-9):
                return None
            x = _secant_zero(low, known[1]) if len(known) >= 2 and _side(known[1]) > 0 else None
            x = vl / MAX_STEP if x is None else float(np.clip(x / OVERSHOOT, vl / MAX_STEP, vl / MIN_STEP))
            return self._short_of_unknown(vl, max(x, self.v_min))
        return None  # stable above an unstable speed and no decaying -> unstable step: nothing to narrow

    def unknown(self) -> list[dict]:
        """The points run whose side could not be told (not identified), by speed."""
        return [p for p in self.primaries() if _side(p) == 0]

    def _short_of_unknown(self, anchor: float, x: float) -> float | None:
        """An extension from ``anchor`` to ``x`` (m/s), stopped short of a speed already run and not
        identified on the way: running it again gives the same record (the runs are seeded), so the
        step goes to the geometric middle between the anchor and the nearest such speed, while
        that gap is wider than a final bracket; None when it is not."""
        lo, hi = (round(v, SPEED_DECIMALS) for v in sorted((anchor, x)))  # speeds are run rounded
        between = [speed_of(p) for p in self.unknown() if lo < speed_of(p) <= hi]
        if not between:
            return x
        vu = min(between, key=lambda v: abs(math.log(v / anchor)))
        if max(vu, anchor) / min(vu, anchor) <= TIGHT:
            return None
        return math.sqrt(anchor * vu)

    def bracket(self) -> tuple[float, float] | None:
        """(the highest decaying speed, the next speed above it, m/s) when the search bracketed one."""
        br = _bracket(self.known())
        return None if br is None else (speed_of(br[0]), speed_of(br[1]))

    def votes(self) -> str:
        """The votes held, e.g. "31.46 m/s growing in 1 of 3 seeds" ("" when none)."""
        out = []
        for side, _, votes in self.decided():
            if votes is None:
                continue
            up, none = sum(_side(q) > 0 for q in votes), sum(_side(q) == 0 for q in votes)
            out.append(f"{speed_of(votes[0]):.4g} m/s growing in {up} of {len(votes)} seeds"
                       + (f" ({none} not identified)" if none else "") + (": decaying" if side < 0 else ": growing"))
        return ", ".join(out)

    def result(self) -> tuple:
        """A ``HEADER`` row: (config, mode, controller, flutter speed m/s, frequency Hz, method); the method
        ends with the votes held ("; votes: ...", ``votes``) when there were any."""
        row, v = self._result(), self.votes()
        return row if not v or self.failed is not None else (*row[:5], f"{row[5]}; votes: {v}")

    def _result(self) -> tuple:
        head = (self.config, self.mode, self.controller)
        if self.failed is not None:
            return (*head, "", "", f"failed: {self.failed}")
        known = self.known()
        br = _bracket(known)
        if br is not None:
            a, b = br
            va, vb = speed_of(a), speed_of(b)
            v = wt.tunnel_crossing([va, vb], [a["growth_rate_1_s"], b["growth_rate_1_s"]], [a["status"], b["status"]])
            fa, fb = a["frequency_hz"], b["frequency_hz"]
            if v is None or (v == vb and not (math.isfinite(b["growth_rate_1_s"]) and b["growth_rate_1_s"] > 0)):
                return (*head, vb, "", f"bracket top ({vb:.4g} m/s stopped by the interlock: {stop_reason(b)}; "
                                       f"{va:.4g} m/s {a['status']})")
            if not math.isfinite(a["growth_rate_1_s"]):  # decaying with no rate (to a law's floor): nothing to interpolate
                return (*head, vb, "", f"bracket top ({vb:.4g} m/s {b['status']}; {va:.4g} m/s {a['status']})")
            w = (v - va) / (vb - va)
            return (*head, v, fa + w * (fb - fa) if math.isfinite(fb) else fa, CROSSING)
        if known and all(_side(p) < 0 for p in known):
            vt = speed_of(known[-1])
            why = "the search's maximum" if vt >= self.v_max * (1 - 1e-9) else f"{len(self.primaries())} {'speeds' if self.votes() else 'runs'}"
            if self.design_limit is not None:
                why = f"no {self.controller} design at {self.design_limit:.4g} m/s"
            above = [p for p in self.unknown() if speed_of(p) > vt]
            if above:
                why += f"; {speed_of(above[0]):.4g} m/s {above[0]['status']}"
            return (*head, vt, "", f"lower bound (stable up to {vt:.4g} m/s, {why})")
        if known and all(_side(p) > 0 for p in known):
            vl = speed_of(known[0])
            return (*head, vl, "", f"upper bound (unstable at {vl:.4g} m/s, the lowest speed run)")
        if not known:
            return (*head, "", "", "not identified (no run's decay could be fitted)")
        return (*head, "", "", "no bracket (a stable speed above an unstable one)")
