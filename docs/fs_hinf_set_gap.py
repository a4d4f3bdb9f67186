"""FS-Hinf-set's rig/model gap at configuration 3, 31.262 m/s (or another point) (README, "FS-Hinf on the bag set").

    OMP_NUM_THREADS=1 python docs/fs_hinf_set_gap.py [RIG_SEEDS] [MODEL_SEEDS] [CONFIG] [SPEED]   (defaults 8, 20, 3, 31.262)

(configuration 2's point: ``... 8 20 2 31.46``.)

The law designed at 31.262 m/s on configuration 0 (``hinf_worst_case`` on the FS-Hinf-set design set),
then, in the brief's order:
1. truncation: the largest growth rate (1/s) of the rig's sampled loop with that law on configuration
   3's model kept to every mode below 40 (the default), 75, 125 and 600 Hz (16, 24, 33, 58 modes,
   ``configuration_models(max_mode_hz=...)``: the same DLM / Roger pipeline on each), and on the
   truth's own linear structure (all 58 modes, the air on the 16 modes the tunnel's hook projects,
   its box forces loading every mode, as ``tunnel.WindTunnel`` applies them);
2. the loop's path: the rig (truth, the hardware path, noise-free accelerometers so the ratio is not
   the noise's) against the model (``sampled_plant``) for the same aileron force commands (N, a
   multisine through the law's deadzone-inverse lookup, open loop, one aileron at a time): the ratio
   rig / model of each accelerometer's (in/s^2) complex amplitude at the pendulum and the two wing modes;
3. the growth fit: the wind tunnel's point itself (``run_wind_tunnel(3, [31.262], ..., seed=s)``) for
   run seeds 1-``RIG_SEEDS`` (the campaign's is 1; a seed draws the sensor noise only: the same
   hardware, the same burst), each beside the model's own linear loop (``sampled_plant`` with all
   four stingers as inputs, so the burst's gust forces reach the accelerometers through their mass
   line as on the rig) closed with the law, driven by the record's burst and by that run's own
   accelerometer noise sequence (its ADXL203 bank, drawn as the rig draws it), under the tunnel's
   growth stop (``flutter_interlock``) and envelope fit (``law_on.envelope_growth``) with its
   watched root and noise floor; then the model with ``MODEL_SEEDS`` other draws of the thesis's noise.
"""

import dataclasses
import json
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np

t0 = time.time()
import rig  # noqa: E402
from rig import experiment  # noqa: E402
from rig.aero import emulation, law_on, robust_suppression as R, structure, suppression as S, tunnel, wind_tunnel  # noqa: E402
from rig.experiment.interlock import InterlockMonitor, InterlockTrip  # noqa: E402
from rig.experiment.loop import TARE_S  # noqa: E402
from rig.hardware import accelerometers  # noqa: E402
from rig.model import configurations as cf, params as pm  # noqa: E402

CONFIG = int(sys.argv[3]) if len(sys.argv) > 3 else 3
V = float(sys.argv[4]) if len(sys.argv) > 4 else 31.262
TARE = int(round(TARE_S / S.DT))  # the tare's samples before every run
RIG_SEEDS = int(sys.argv[1]) if len(sys.argv) > 1 else 8
MODEL_SEEDS = int(sys.argv[2]) if len(sys.argv) > 2 else 20
rho, model = S.configuration_models()
nominal, em = model(0), model(CONFIG)
law, d = R.hinf_worst_case(nominal, V, rho, R.design_set(pm.load(), cf.load_all(pm.load()), nominal, S.design_U(), "FS-Hinf-set"),
                           name="FS-Hinf-set")
print(f"FS-Hinf-set at {V} m/s: designed on {d.tried[-1]} (syntheses {len(d.tried)})  [{time.time() - t0:.0f} s]")


def loop(m):
    g, f = S.growth(S.closed_loop_poles(m, V, rho, law))
    return f"closed loop {g:+.4f} 1/s at {f:.3f} Hz, open loop {S.growth(S._continuous(np.linalg.eigvals(S.sampled_plant(m, V, rho).A)))[0]:+.4f} 1/s"


print(f"\n1. truncation: configuration {CONFIG}'s model at {V} m/s, the rig's sampled loop with the law")
for hz in (None, 75.0, 125.0, 600.0):
    m = em if hz is None else S.configuration_models(max_mode_hz=hz)[1](CONFIG)
    print(f"  modes below {40.0 if hz is None else hz:5.0f} Hz: {m.tm.basis.m:2d} modes, {loop(m)}")
# The truth's linear structure: every mode, the air's Roger terms on the 16 modes its hook sees (zero
# columns for the others), its box forces (tm.G, every dof) projected on all modes.
tm, article = em.tm, rig.build_article(pm.load(), cf.get(cf.load_all(pm.load()), CONFIG))
modes = rig.normal_modes(article.model, article.qpos_eq)
full = structure.project(modes.shapes, modes.M, modes.K, modes.C, [f"mode {i}" for i in range(modes.shapes.shape[1])])
A = np.zeros((tm.rfa.A.shape[0], full.m, full.m))
A[:, :, :tm.basis.m] = np.einsum("vi,tvm->tim", modes.shapes, tm.G)  # the basis is the lowest modes, in order
truth = dataclasses.replace(em, tm=dataclasses.replace(tm, basis=full, rfa=dataclasses.replace(tm.rfa, A=A)), Bh=modes.shapes.T @ em.Batt)
print(f"  truth's structure ({full.m} modes, air on {tm.basis.m}): {loop(truth)}  [{time.time() - t0:.0f} s]")


class Feed:
    """Prescribed aileron force commands (N), through the law's path (lookup, delay, hold)."""
    n_inputs, n_outputs, output_unit, dt, name = 4, 2, "N", S.DT, "feed"

    def __init__(self, u):
        self.u, self.k = u, 0

    def reset(self):
        self.k = 0

    def step(self, y):
        self.k += 1
        return self.u[min(self.k - 1, len(self.u) - 1)].copy()


def amplitude(x, f_hz, t):
    X = np.column_stack([np.cos(2 * np.pi * f_hz * t), np.sin(2 * np.pi * f_hz * t)])
    c = np.linalg.lstsq(X, x, rcond=None)[0]
    return c[0] - 1j * c[1]


FREQ, AMP_N, DUR = (0.6968, 4.546, 6.800), 0.3, 20.0
print(f"\n2. the loop's path: rig / model, aileron force (multisine {AMP_N} N per line, {DUR:g} s, open loop) -> accelerometers")
p = S.sampled_plant(em, V, rho)
n = int(DUR / S.DT)
t = np.arange(n) * S.DT
for side in (0, 1):
    u = np.zeros((n, 2))
    u[:, side] = AMP_N * sum(np.sin(2 * np.pi * f * t) for f in FREQ)
    rig_ = experiment.Rig(article, physics_hook=tunnel.WindTunnel(tm, V, rho), force_lookup="deadzone-inverse", noise_cov_v2=1e-12 * np.eye(4))
    run = rig_.run(np.zeros((n, 2)), Feed(u), DUR, seed=1, rollout=False)
    y, z, s = run["accel_in_s2"], np.zeros(p.A.shape[0]), np.zeros((n, 4))
    for k in range(n):
        s[k] = p.C @ z
        z = p.A @ z + p.B @ run["control_output"][k]
    keep = t >= 2.0
    for f in FREQ:
        r = [amplitude(y[keep, c], f, t[keep]) / amplitude(s[keep, c], f, t[keep]) for c in range(4)]
        ratios = "  ".join(f"a{c + 1} {abs(x):.3f} {np.degrees(np.angle(x)):+5.1f} deg" for c, x in enumerate(r))
        print(f"  {('left', 'right')[side]:5s} aileron {f:5.3f} Hz: {ratios}"
              + f"   (model |P| {' '.join(f'{abs(amplitude(s[keep, c], f, t[keep])) / AMP_N:.1f}' for c in range(4))} in/s^2 per N)")
print(f"  [{time.time() - t0:.0f} s]")

print(f"\n3. the growth fit at the point: the wind tunnel (truth) for run seeds 1-{RIG_SEEDS}, beside the model's linear loop")
out = Path(tempfile.mkdtemp(prefix="fs_hinf_set_gap_"))
p4 = S.sampled_plant(em, V, rho, inputs=range(4))


def rig_noise(seed, n):
    """The accelerometer noise (in/s^2, (n, 4): bias walk, drift, the thesis's noise, after the tare)
    of a rig run with ``seed``: its ADXL203 bank drawn as ``rig.experiment.loop.Rig.run`` draws it."""
    bank = accelerometers.ADXL203Bank(int(np.random.SeedSequence(seed).spawn(1)[0].generate_state(1)[0]))
    cal = accelerometers.static_calibration(bank)
    bank.reset()
    v = bank.measure_block(np.zeros((TARE + n, 4)))  # the bank is affine in its input: this is its input-free part
    return (v[TARE:] - v[:TARE].mean(axis=0)) / cal.gain_v_per_g * (accelerometers.G * accelerometers.IN_PER_M)


def model_run(noise, gust, meta):
    """The model's loop (p4 and the law) with ``noise`` (n, 4) in/s^2 on the accelerometers and the
    record's ``gust`` forces (n, 2) N, under the tunnel's growth stop: (stopped at s or None, envelope fit 1/s or None)."""
    n, floor, p_watch = len(noise), np.array(meta["encoder_noise_floor_m"]), complex(*meta["watched_root_1_s"])
    monitor = InterlockMonitor(wind_tunnel.flutter_interlock(meta["burst_s"], p_watch, floor_m=floor), 500.0, S.HALF_STROKE_M, n)
    z, x, enc, stopped = np.zeros(p4.A.shape[0]), np.zeros(law.A.shape[0]), np.zeros((n, 4)), None
    for k in range(n):
        y = p4.C @ z + noise[k]
        c = law.C @ x + law.D @ y
        x = law.A @ x + law.B @ y
        enc[k] = p4.Cz @ z
        z = p4.A @ z + p4.B @ np.array([gust[k, 0], c[0], gust[k, 1], c[1]])
        try:
            monitor.check(k, None, enc[k])
        except InterlockTrip:
            stopped = k
            break
    g = law_on.envelope_growth(enc[:n if stopped is None else stopped + 1], int(round(meta["burst_s"] / S.DT)),
                               int(round(2 * np.pi / abs(p_watch.imag) / S.DT)), floor)
    return (None if stopped is None else stopped * S.DT), g


def verdict(stopped, g):
    how = "ran to the end" if stopped is None else f"stopped (growing response) at {stopped:.2f} s"
    return f"{how}, " + ("no envelope fit" if g is None else f"envelope growth {g:+.4f} 1/s")


for seed in range(1, RIG_SEEDS + 1):
    r = wind_tunnel.run_wind_tunnel(CONFIG, [V], out / f"s{seed}", controller="FS-Hinf-set", seed=seed).results[0]
    with h5py.File(r.files[0]) as h:
        meta = json.loads(h.attrs["metadata"])
        coil, y = h["channels/coil_force_n"][:], h["channels/accel_in_s2"][:]
        enc = h["channels/encoder_m"][:] - h["tare/encoder_m"][:].mean(axis=0)
    if seed == 1:  # the campaign's run: its envelope per period from the burst's end, against the law's floor
        P, b = int(round(2 * np.pi / abs(complex(*meta["watched_root_1_s"]).imag) / S.DT)), int(round(meta["burst_s"] / S.DT))
        rms = [np.sqrt(np.sum(enc[k:k + P].std(axis=0) ** 2)) * 1e3 for k in range(b, len(enc) - P + 1, P)]
        print(f"  seed 1's encoders, RMS per period from the burst's end (mm, the four's powers summed): {' '.join(f'{v:.3f}' for v in rms)}; "
              f"the law's predicted floor {np.sqrt(np.sum(np.square(meta['encoder_noise_floor_m']))) * 1e3:.3f} mm")
    n, burst_end = int(round(meta["duration_s"] / S.DT)), int(round(meta["burst_s"] / S.DT))
    gust = np.zeros((n, 2))
    gust[:burst_end] = coil[:burst_end, [0, 2]]  # the gust pair's coil force (N): the burst as the rig applied it
    noise = rig_noise(seed, n)
    z, replay = np.zeros(p4.A.shape[0]), np.zeros_like(y)
    for k in range(len(y)):  # the record's four coil forces through the model: y - replay is the record's noise
        replay[k] = p4.C @ z
        z = p4.A @ z + p4.B @ coil[k]
    rel = np.std(y - replay - noise[:len(y)]) / np.std(noise[:len(y)])
    print(f"  seed {seed}: rig {r.status}, growth {r.growth_rate:+.4f} 1/s at {r.frequency_hz:.3f} Hz | "
          f"model with this run's sensor noise: {verdict(*model_run(noise, gust, meta))} (record - replay - noise: {rel:.3f} of the noise)")
poles = S.closed_loop_poles(em, V, rho, law)
near = sorted((q for q in poles[np.isfinite(poles)] if q.imag > 0 and 0.6 < q.imag / (2 * np.pi) < 0.75), key=lambda q: q.imag)
print(f"  the model's watched root {complex(*meta['watched_root_1_s']).real:+.4f} 1/s; its closed-loop poles at 0.6-0.75 Hz: "
      + ", ".join(f"{q.imag / (2 * np.pi):.3f} Hz {q.real:+.4f} 1/s" for q in near) + f"  [{time.time() - t0:.0f} s]")
L = np.linalg.cholesky(emulation.accelerometer_noise_in_s2())
fits, stops = [], 0
for seed in range(MODEL_SEEDS):  # the thesis's noise alone (no walk or drift), other draws
    stopped, g = model_run(np.random.default_rng(seed).standard_normal((n, 4)) @ L.T, gust, meta)
    stops += stopped is not None
    fits.append(np.nan if g is None else g)
f = np.array(fits)
print(f"  the model with {MODEL_SEEDS} other noise draws (seeds 0-{MODEL_SEEDS - 1}): {stops} stopped by the growth rule; envelope fits "
      f"{np.nanmin(f):+.3f} .. {np.nanmax(f):+.3f} 1/s, {np.sum(f > 0)} positive  [{time.time() - t0:.0f} s]")
