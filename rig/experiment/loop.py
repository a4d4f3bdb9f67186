"""The rig's 500 Hz DAQ loop: drive volts out, accelerometer, force-gauge and encoder volts in.

One sample k covers physics time [t_k, t_k+1), t_k = k / 500 s, split into the article's physics
substeps (0.5 ms -> 4 substeps with the parameter file's mass-scaled step; 0.25 ms -> 8 unscaled). At the start of each sample the loop

1. reads the sensors (ADXL203 accelerometers through the DAQ's 16-bit converter, converted to
   in/s^2 by the accelerometer calibration after the tare; force gauges; encoders),
2. computes the four outputs: disturbance volts on the gust pair (a precomputed signal, or a
   function of what was just measured), control volts on the aileron pair from an optional
   discrete-time controller,
3. writes the outputs ``delay_s`` after the inputs they were computed from (default
   ``rig.hardware.daq.COMPUTE_DELAY_S``, 0.25 ms: half of the parameter file's 0.5 ms step; a delay
   between two steps gives that step the mean force: the real-time target writes its result in the
   same tick, after its execution time), each held until the next is written (zero-order hold),
4. converts volts to voice-coil force with the drive chain and steps the physics.

A delay of whole samples plus a fraction: the output computed at sample k is written at substep
``delay_s / h`` after t_k; the physics substeps before it still see the previous output.

AO order is ``rig.model.article.STINGERS``: gust_left, aileron_left, gust_right, aileron_right;
disturbance input 1 is gust_left, 2 is gust_right; control output 1 is aileron_left, 2 is
aileron_right. Accelerometers 1-4: LE left, TE left, LE right, TE right.

Sensor timing: MuJoCo evaluates sensors inside mj_step before integrating, so the values read at
t_k belong to the state of the last substep's start, t_k - h (one physics step, 0.25 ms) (with the force of sample
k-1): a one-step sensor lag, the same in the open- and closed-loop paths. Reading the state at t_k
exactly would cost an extra mj_forward per sample.

Each experiment starts with a tare: the article is held still (zero drive) for ``tare_s`` and the
accelerometer calibration's zero is taken from those samples, as on the real rig. The tare
samples are kept in ``Run.tare``; channels and time start at the end of the tare (t = 0).

Open-loop runs (no controller, precomputed disturbance) precompute the drive chain's force and
roll the physics out with ``mujoco.rollout``; closed-loop runs step ``mj_step(nstep=substeps)``
per sample. Both give the same data for the same inputs.

Physics hook (``Rig(..., physics_hook=hook)``): an object that adds loads of its own to the
physics, e.g. the aerodynamics of a wind tunnel (``rig.aero.tunnel``), without a fork of this
loop. The loop calls ``hook.reset(model, data)`` once, after the article is placed at its
equilibrium and before the tare, and ``hook.apply(model, data, i)`` before every physics step
``i`` (0, 1, ... from the tare's start; the hook writes e.g. ``data.qfrc_applied`` or
``data.xfrc_applied``, which then act over that step). A hook whose ``every_substep`` attribute is
False is called once per DAQ sample instead, before the sample's first step (``i`` = sample
index x substeps), its loads held over the sample. A hook forces the per-sample loop (the batched
rollout cannot call Python between steps); without one nothing changes. The loop evaluates the
sensors only on each sample's last physics substep (the values the next sample reads); a hook
that does not read ``data.sensordata`` says so with ``reads_sensors = False`` and gets the same
saving, otherwise the sensors are evaluated before every step it sees.
"""

from __future__ import annotations

import copy
import math

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from rig.experiment import mujoco_warnings
from rig.experiment.controller import check_controller, drives_all_stingers
from rig.experiment.errors import RigInputError
from rig.experiment.interlock import Interlock, InterlockTrip, growth_metadata
from rig.experiment.record import POSE_RATE_HZ, Disturbance, Measurement, Run, RunRecorder
from rig.hardware import accelerometers, actuators, daq
from rig.hardware.daq import CONTROL_AO, DISTURBANCE_AO
from rig.model.article import ACCELEROMETERS, STINGERS, ArticleModel

TARE_S = 0.5
# How the loop turns a controller's force commands (N) into drive volts: "amplitude" inverts the
# calibration's sine-amplitude curves (the thesis's lookup), "deadzone-inverse" lifts each
# sample's command over the fitted deadzone (rig.hardware.actuators.DeadzoneInverse).
FORCE_LOOKUPS = ("amplitude", "deadzone-inverse")
ROLLOUT_CHUNK_S = 1.0  # open-loop physics rolled out this much at a time (memory, early abort)


def was_reset(time_s, expected_s, h: float):
    """True where MuJoCo's clock (s) lies behind the expected time (s): mj_resetData sets it back
    to 0 on an unstable step. The tolerance is half a physics step ``h``: MuJoCo adds h to its
    clock every step while the loop counts whole samples, and the two sums part by rounding (1e-9 s
    after about 119 s at 0.25 ms), which a fixed 1e-9 s tolerance read as a reset."""
    return np.asarray(time_s) < np.asarray(expected_s) - 0.5 * h


class _Abort(Exception):
    pass


def _as_slice(idx: np.ndarray):
    """``idx`` as a slice when its entries are evenly spaced and increasing (a view, no copy), else itself."""
    idx = np.asarray(idx)
    if len(idx) > 1 and idx[1] > idx[0] and np.all(np.diff(idx) == idx[1] - idx[0]):
        return slice(int(idx[0]), int(idx[-1]) + 1, int(idx[1] - idx[0]))
    return idx


def _when(t: float) -> str:
    return f"at t = {t:.4f} s" + (" (during the tare)" if t < 0 else "")


class Rig:
    """The virtual rig around one article: its own model copy with stiction, the drive units.

    ``hardware_seed`` picks the individual actuator units (their spread from unit to unit);
    a run's ``seed`` drives everything random within the run (sensor noise, drift, white noise).
    ``force_lookup``: how a controller's commands in N become volts (``FORCE_LOOKUPS``).
    """

    def __init__(self, article: ArticleModel, *, hardware_seed: int = 0, delay_s: float = daq.COMPUTE_DELAY_S,
                 actuator_calibration=None, interlock: Interlock | None = None, tare_s: float = TARE_S,
                 noise_cov_v2: np.ndarray | None = None, pose_rate_hz: float = POSE_RATE_HZ, physics_hook=None,
                 force_lookup: str = "amplitude"):
        if force_lookup not in FORCE_LOOKUPS:
            raise RigInputError(f"force lookup {force_lookup!r}: expected one of {', '.join(FORCE_LOOKUPS)}")
        self.force_lookup = force_lookup
        if physics_hook is not None and not (callable(getattr(physics_hook, "reset", None))
                                             and callable(getattr(physics_hook, "apply", None))):
            raise RigInputError(f"physics hook {physics_hook!r}: needs reset(model, data) and apply(model, data, i) methods")
        self.physics_hook = physics_hook
        if not (math.isfinite(tare_s) and tare_s >= 0):
            raise RigInputError(f"tare of {tare_s!r} s: must be a non-negative number of seconds")
        self.article = article
        self.rate_hz = daq.SAMPLE_RATE_HZ
        self.dt = 1.0 / self.rate_hz
        self.model = copy.copy(article.model)  # stiction goes on our copy, not the caller's model
        h = self.model.opt.timestep
        self.substeps = int(round(self.dt / h))
        if self.substeps < 1 or not math.isclose(self.substeps * h, self.dt, rel_tol=1e-9):
            raise RigInputError(f"physics step {h} s does not divide the DAQ sample period {self.dt} s")
        hook_substeps = getattr(physics_hook, "substeps", None)  # a hook that counts the sample's physics steps
        if hook_substeps is not None and int(hook_substeps) != self.substeps:
            name = getattr(physics_hook, "name", type(physics_hook).__name__)
            raise RigInputError(f"physics hook {name!r} counts {hook_substeps} physics steps per sample; this rig takes "
                                f"{self.substeps} ({h * 1e3:g} ms steps at {self.rate_hz:g} Hz): "
                                f"build it with substeps={self.substeps} (Rig.substeps)")
        steps = delay_s / h if isinstance(delay_s, (int, float)) and math.isfinite(delay_s) else -1.0
        if steps < 0:
            raise RigInputError(f"computational delay of {delay_s!r} s: must be a non-negative number of seconds")
        whole = math.floor(steps + 1e-6)
        # Whole samples of delay, the substep of the sample at which the output is written, and the
        # fraction of that substep still under the previous output: a delay between two steps
        # gives that substep the impulse-matched mean force (exact momentum over the step, the
        # switch's timing to second order), so a longer step keeps the hardware's delay.
        self.delay, self.delay_substeps = divmod(whole, self.substeps)
        self.delay_fraction = 0.0 if steps - whole < 1e-6 else float(steps - whole)
        self.delay_s = float((whole + self.delay_fraction) * h)
        self.hardware_seed = hardware_seed
        self.units = actuators.make_units(seed=hardware_seed)
        actuators.apply_stiction(self.model, self.units)
        self.actuator_calibration = actuator_calibration or actuators.ActuatorCalibration.nominal(self.units)
        self.interlock = interlock or Interlock()
        self.n_tare = int(round(tare_s * self.rate_hz))
        self.noise_cov_v2 = noise_cov_v2
        self.pose_every = max(1, int(round(self.rate_hz / pose_rate_hz)))
        m = self.model
        self.coil_ids = np.array([m.actuator(f"coil_{s}").id for s in STINGERS])
        sens = lambda name: int(m.sensor_adr[m.sensor(name).id])  # noqa: E731
        # The ADXL203 senses the wing normal: the site frame's z (sites share their body's axes).
        self.accel_idx = np.array([sens(a) + 2 for a in ACCELEROMETERS])
        self.force_idx = np.array([sens(f"force_{s}") for s in STINGERS])
        self.encoder_idx = np.array([sens(f"encoder_{s}") for s in STINGERS])
        self.half_stroke = article.params["stinger"]["stroke"] / 2
        self.state_spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
        self.nstate = mujoco.mj_stateSize(m, self.state_spec)
        self.qpos_slice = slice(1, 1 + m.nq)  # FULLPHYSICS: time, qpos, qvel, ...

    # -- checks before running
    def check_inputs(self, disturbance: Disturbance, controller, duration_s: float | None,
                     control_volts=None) -> tuple[np.ndarray | None, int]:
        """Validate and return (disturbance array or None, experiment samples); ``control_volts``
        (optional open-loop aileron volts) is checked against the controller and the length."""
        if callable(disturbance):
            if duration_s is None:
                raise RigInputError("a disturbance function needs a duration")
            volts = None
        else:
            volts = np.asarray(disturbance, dtype=float)
            if volts.ndim != 2 or volts.shape[1] != 2:
                raise RigInputError(f"disturbance volts of shape {volts.shape}: expected (n, 2) for the gust pair")
            daq.check_drive(volts, "disturbance signal")
        if duration_s is not None and not (math.isfinite(duration_s) and duration_s >= 0):
            raise RigInputError(f"duration {duration_s!r} s: must be a finite, non-negative number of seconds")
        n = int(round(duration_s * self.rate_hz)) if duration_s is not None else len(volts)
        if volts is not None and len(volts) < n:
            raise RigInputError(f"disturbance signal has {len(volts)} samples, the duration needs {n}")
        if controller is not None:
            check_controller(controller, self.rate_hz)
        if control_volts is not None:
            if controller is not None:
                raise RigInputError("control volts and a controller both drive the aileron pair: give one of them")
            cv = np.asarray(control_volts, dtype=float)
            if cv.ndim != 2 or cv.shape[1] != 2:
                raise RigInputError(f"control volts of shape {cv.shape}: expected (n, 2) for the aileron pair")
            daq.check_drive(cv, "control signal")
            if len(cv) < n:
                raise RigInputError(f"control signal has {len(cv)} samples, the duration needs {n}")
        return (None if volts is None else volts[:n]), n

    # -- the run
    def run(self, disturbance: Disturbance, controller=None, duration_s: float | None = None, *, seed: int = 0,
            metadata: dict | None = None, rollout: bool | None = None, progress=None,
            control_volts: np.ndarray | None = None, observer=None) -> Run:
        """Run one experiment: tare, then ``duration_s`` (default: the signal's length).

        ``disturbance``: volts (n, 2) for the gust pair, or f(k, Measurement) -> volts (2,)
        evaluated every sample. ``controller``: None (open loop) or a Controller (4 in, 2 out;
        or 4 out, one per stinger in AO order, with ``outputs = "all"``: each output through its
        own stinger's calibration lookup when in N, the gust pair's volts added to the
        disturbance's, the aileron pair's recorded as ``control_output``).
        ``rollout``: None picks the batched open-loop path when possible; False forces the
        per-sample loop. ``control_volts`` (n, 2): an optional precomputed open-loop signal for
        the aileron pair (aileron_left, aileron_right) in volts, in place of a controller (the
        two exclude each other), delayed and held like the disturbance. Returns the Run; an
        interlock trip ends it early with status ``aborted: <reason>`` and everything recorded
        until then. ``observer``: an object with ``every`` (samples) and ``update(recorder, k)``,
        called while the run goes on each time ``k`` more experiment samples lie in the
        ``RunRecorder`` (a live view: ``rig.report.live.LiveRecording``); it forces the per-sample
        loop, whose data are the rollout's.
        """
        volts, n = self.check_inputs(disturbance, controller, duration_s, control_volts)
        hook = self.physics_hook
        fast = volts is not None and controller is None and hook is None and observer is None if rollout is None else bool(rollout)
        if fast and (volts is None or controller is not None or hook is not None or observer is not None):
            raise RigInputError("the rollout path needs a precomputed disturbance, no controller, no physics hook and no observer")
        ss = np.random.SeedSequence(seed)
        sensor_seed = int(ss.spawn(1)[0].generate_state(1)[0])
        bank = accelerometers.ADXL203Bank(sensor_seed, noise_cov_v2=self.noise_cov_v2, dt=self.dt)
        static_cal = accelerometers.static_calibration(bank)
        bank.reset()
        chain = actuators.DriveChain(self.units, self.dt)
        chain.reset()
        if controller is not None:
            controller.reset()
        rec = RunRecorder(n, self.n_tare, self.rate_hz, self.model.nq)
        monitor = self.interlock.monitor(self.rate_hz, self.half_stroke, n)
        clip = daq.OutputStage()
        data = self.article_data()
        if hook is not None:
            hook.reset(self.model, data)
        path = self._run_rollout if fast else self._run_loop
        status = "ok"
        with mujoco_warnings.collect() as warnings:
            try:
                cvolts = None if control_volts is None else np.asarray(control_volts, dtype=float)[:n]
                if fast:
                    path(data, rec, monitor, bank, static_cal, chain, volts, disturbance, controller, n, progress, cvolts, clip)
                else:
                    path(data, rec, monitor, bank, static_cal, chain, volts, disturbance, controller, n, progress, cvolts, clip,
                         observer)
            except _Abort as exc:
                status = f"aborted: {exc}" + (f" (MuJoCo: {warnings[0]})" if warnings else "")
        md = {
            "configuration": self.article.config.id, "configuration_name": self.article.config.name,
            "controller": getattr(controller, "name", "none") if controller is not None else "none",
            "controller_output_unit": getattr(controller, "output_unit", "") if controller is not None else "",
            "force_lookup": self.force_lookup,
            "seed": seed, "hardware_seed": self.hardware_seed, "compute_delay_s": self.delay_s,
            "tare_s": self.n_tare / self.rate_hz, "requested_samples": n, "recorded_samples": rec.k,
            "physics_timestep_s": float(self.model.opt.timestep), "substeps": self.substeps,
            "path": "rollout" if fast else "loop", "ao_clipped_samples": clip.clipped,
            "interlock_saturation_s": self.interlock.saturation_s, "interlock_saturation_window_s": self.interlock.saturation_window_s,
            "interlock_stroke_hits": self.interlock.stroke_hits,
            "stroke_hits": monitor.hits.tolist(),
            **growth_metadata(self.interlock, monitor),
            "control_signal": "open-loop volts" if control_volts is not None else "none",
        }
        if hook is not None:
            md["physics_hook"] = getattr(hook, "name", type(hook).__name__)
        md.update(metadata or {})
        md["status"] = status
        return rec.finish(status, md)

    def article_data(self) -> mujoco.MjData:
        data = mujoco.MjData(self.model)
        data.qpos[:] = self.article.qpos_eq
        mujoco.mj_forward(self.model, data)
        return data

    # ---- the per-sample loop (closed loop, callable disturbances)
    def _run_loop(self, data, rec, monitor, bank, static_cal, chain, volts, disturbance, controller, n, progress,
                  cvolts=None, clip=None, observer=None) -> None:
        m, sd, ctrl = self.model, data.sensordata, data.ctrl
        nstep, n_tare, dly, total = self.substeps, self.n_tare, self.delay, self.n_tare + n
        split = self.delay_substeps  # substeps of each sample still under the previous output
        frac = self.delay_fraction  # of the next substep, under the previous output (mean force)
        f_prev = [0.0] * 4
        fi, ei = self.force_idx, self.encoder_idx
        # Channels as views where their indices are evenly spaced (MuJoCo's sensor order gives that):
        # no copy per read; whatever keeps a reading (the recorder, a Measurement) copies it.
        ai, fv, ev, coil = (_as_slice(x) for x in (self.accel_idx, fi, ei, self.coil_ids))
        # The hardware models' per-sample forms (the same arithmetic on Python floats, without
        # numpy's per-call cost at 4-element sizes; tests hold them equal to the block forms).
        sensors, drive = bank.sampler(total), chain.stepper()
        pair = (self.actuator_calibration.pair_lookup if self.force_lookup == "amplitude"
                else self.actuator_calibration.deadzone_inverse)
        lookup = pair(CONTROL_AO) if controller is not None and getattr(controller, "output_unit", "N") == "N" else None
        # A controller with ``outputs = "all"`` commands all four stingers: its gust commands in N
        # ride on the disturbance's volts, the pair's total force inverted once on the units'
        # deadzone law (DeadzoneInverse.superposed) whatever the lookup; in V they add.
        all_ao = controller is not None and drives_all_stingers(controller)
        gust_lookup = self.actuator_calibration.deadzone_inverse(DISTURBANCE_AO) if all_ao and lookup is not None else None
        zero = [0.0] * 4
        ring = [zero] * (dly + 1)  # outputs waiting for their tick
        dist = None if volts is None else volts.tolist()
        cv = None if cvolts is None else cvolts.tolist()
        cal = static_cal if n_tare == 0 else None
        gain = offset = None
        t_end, h = data.time, m.opt.timestep
        func = None if volts is not None else disturbance
        step = getattr(controller, "step", None)
        hook = self.physics_hook
        every = bool(getattr(hook, "every_substep", True)) if hook is not None else True
        k = -1
        opt = m.opt
        flags = int(opt.disableflags)
        quiet = flags | int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
        hook_quiet = hook is not None and not getattr(hook, "reads_sensors", True)
        try:
            for j in range(total):
                try:
                    av, saturated = sensors.step(sd[ai], j)
                except FloatingPointError:
                    raise _Abort(f"physics non-finite {_when((j - n_tare) * self.dt)}") from None
                if j < n_tare:
                    rec.tare_sample(j, av, sd[fv], sd[ev])
                    out = zero
                else:
                    if gain is None:
                        if cal is None:
                            cal = accelerometers.tare(static_cal, rec.tare_av)
                        gain, offset = (x.tolist() for x in cal.in_s2_scale())
                    k = j - n_tare
                    y = [(v - o) * g for v, o, g in zip(av, offset, gain)]  # in/s^2
                    if func is None:
                        o0, o2 = dist[k]
                    else:
                        o0, o2 = np.asarray(func(k, Measurement(k, k * self.dt, np.array(y), np.array(av), sd[fi], sd[ei])),
                                            dtype=float).tolist()
                    if all_ao:
                        u = step(np.array(y))
                        rec.control[k] = u[1], u[3]
                        if gust_lookup is not None:
                            o0, o2 = gust_lookup.superposed((o0, o2), u[0::2])
                        else:
                            o0, o2 = o0 + u[0], o2 + u[2]
                        o1, o3 = lookup(u[1::2]) if lookup is not None else u[1::2]
                    elif step is not None:
                        u = step(np.array(y))
                        rec.control[k] = u
                        o1, o3 = lookup(u) if lookup is not None else u
                    elif cv is not None:
                        o1, o3 = cv[k]
                    else:
                        o1 = o3 = 0.0
                    out = [o0, o1, o2, o3]
                ring[j % (dly + 1)] = out
                try:
                    ao = clip(ring[(j - dly) % (dly + 1)] if j >= dly else zero)
                except daq.DriveLimitError as exc:
                    raise _Abort(str(exc)) from None
                f = drive.step(ao)
                if k >= 0:
                    rec.sample(k, ao, av, y, sd[fv], sd[ev], f, saturated)
                    try:
                        monitor.check(k, saturated, sd[ev])
                    except InterlockTrip as trip:
                        raise _Abort(str(trip)) from None
                    if k % self.pose_every == 0:
                        rec.pose(k, data.qpos)
                if frac and hook is None:  # the previous force, the mean over one step, then the new one
                    opt.disableflags = quiet
                    if split:
                        ctrl[coil] = f_prev
                        mujoco.mj_step(m, data, split)
                    ctrl[coil] = [frac * a + (1.0 - frac) * b for a, b in zip(f_prev, f)]
                    rest = nstep - split - 1
                    if rest:
                        mujoco.mj_step(m, data)
                        ctrl[coil] = f
                        if rest > 1:
                            mujoco.mj_step(m, data, rest - 1)
                    opt.disableflags = flags
                    mujoco.mj_step(m, data)
                    f_prev = f
                elif frac:
                    self._fractional_sample(hook, data, j * nstep, f_prev, f, split, frac, every, quiet, flags, hook_quiet)
                    f_prev = f
                elif hook is not None:
                    i0 = j * nstep
                    if hook_quiet:
                        opt.disableflags = quiet
                    if split:
                        ctrl[coil] = f_prev
                        self._hooked_steps(hook, data, i0, split, every)
                    ctrl[coil] = f
                    self._hooked_steps(hook, data, i0 + split, nstep - split, every, flags if hook_quiet else None)
                    f_prev = f
                else:
                    # Sensors only on the sample's last substep: the next sample reads those values and
                    # nothing feeds the sensors back into the dynamics, so the data are the same.
                    opt.disableflags = quiet
                    if split:
                        ctrl[coil] = f_prev
                        mujoco.mj_step(m, data, split)
                        f_prev = f
                    ctrl[coil] = f
                    if nstep - split > 1:
                        mujoco.mj_step(m, data, nstep - split - 1)
                    opt.disableflags = flags
                    mujoco.mj_step(m, data)
                t_end += nstep * h
                if data.time < t_end - 0.5 * h:  # was_reset on floats
                    raise _Abort(f"MuJoCo reset the unstable simulation {_when((j - n_tare) * self.dt)}")
                if progress is not None and j % 500 == 0:
                    progress(j, total)
                if observer is not None and k >= 0 and (k + 1) % observer.every == 0:
                    observer.update(rec, k + 1)
        finally:
            opt.disableflags = flags  # the model is the rig's: leave its sensors on

    def _fractional_sample(self, hook, data, i0: int, f_prev, f, split: int, frac: float, every: bool, quiet: int,
                           flags: int, hook_quiet: bool) -> None:
        """One sample's physics steps with a hook when the output is written ``frac`` into substep
        ``split``: the previous force for ``split`` steps, the impulse-matched mean for one, then the
        new one; with a hook that reads no sensors, sensors only on the last step."""
        m, coil, nstep = self.model, _as_slice(self.coil_ids), self.substeps
        mix = [frac * a + (1.0 - frac) * b for a, b in zip(f_prev, f)]
        segments = [(force, count) for force, count in ((f_prev, split), (mix, 1), (f, nstep - split - 1)) if count]
        i = i0
        if hook_quiet:
            m.opt.disableflags = quiet
        for s, (force, count) in enumerate(segments):
            data.ctrl[coil] = force
            last = s == len(segments) - 1
            self._hooked_steps(hook, data, i, count, every, flags if (hook_quiet and last) else None)
            i += count
        m.opt.disableflags = flags

    def _hooked_steps(self, hook, data, i0: int, count: int, every: bool, last_flags: int | None = None) -> None:
        """``count`` physics steps from step ``i0`` with the hook applied before each (``every``),
        or once before the first when ``i0`` starts a sample (a per-sample hook). ``last_flags``:
        the disable flags to restore for the last of them (the sensors back on for the sample's
        last substep, the one the next sample reads)."""
        m = self.model
        if every:
            for i in range(i0, i0 + count):
                if last_flags is not None and i == i0 + count - 1:
                    m.opt.disableflags = last_flags
                hook.apply(m, data, i)
                mujoco.mj_step(m, data)
        else:
            if i0 % self.substeps == 0:
                hook.apply(m, data, i0)
            if last_flags is None:
                mujoco.mj_step(m, data, count)
            else:
                if count > 1:
                    mujoco.mj_step(m, data, count - 1)
                m.opt.disableflags = last_flags
                mujoco.mj_step(m, data)

    # ---- open loop with the physics rolled out in C
    def _run_rollout(self, data, rec, monitor, bank, static_cal, chain, volts, disturbance, controller, n, progress,
                     cvolts=None, clip=None) -> None:
        m, nstep, n_tare, dly = self.model, self.substeps, self.n_tare, self.delay
        total = n_tare + n
        # Drive: zeros during the tare, then the disturbance delayed by the computational delay.
        wanted = np.zeros((total + dly, 4))
        wanted[n_tare + dly:n_tare + dly + n, list(DISTURBANCE_AO)] = volts
        if cvolts is not None:
            wanted[n_tare + dly:n_tare + dly + n, list(CONTROL_AO)] = cvolts
        ao = daq.quantize(wanted[:total])
        force = chain.run(ao) if total else np.zeros((0, 4))  # the same as per-sample chain.step
        ctrl = np.zeros((total * nstep, m.nu))
        # Each sample's force reaches the coils ``delay_substeps`` into the sample (with a fraction,
        # that substep takes the impulse-matched mean of the previous force and the new one).
        split, frac = self.delay_substeps, self.delay_fraction
        shift = split + (1 if frac else 0)
        ctrl[shift:, self.coil_ids] = np.repeat(force, nstep, axis=0)[:total * nstep - shift]
        if frac and total:
            prev = np.vstack([np.zeros((1, force.shape[1])), force[:-1]])
            ctrl[np.arange(total) * nstep + split, self.coil_ids[:, None]] = (frac * prev + (1 - frac) * force).T

        state = np.empty(self.nstate)
        mujoco.mj_getState(m, data, state, self.state_spec)
        sens = np.empty((total + 1, m.nsensordata))  # sens[j]: the values read at sample j's start
        sens[0] = data.sensordata
        qpos = np.empty((total + 1, m.nq))
        qpos[0] = data.qpos
        chunk = max(1, int(ROLLOUT_CHUNK_S * self.rate_hz))
        warm = data.qacc_warmstart.copy()
        t0, h, failed, usable = data.time, m.opt.timestep, None, total
        for j0 in range(0, total, chunk):
            j1 = min(total, j0 + chunk)
            st, sd = mj_rollout.rollout(m, data, state, ctrl[None, j0 * nstep:j1 * nstep], initial_warmstart=warm[None])
            st, sd = st[0], sd[0]
            # Sensors of each sample's last substep are what the next sample reads.
            sens[j0 + 1:j1 + 1] = sd[nstep - 1::nstep]
            qpos[j0 + 1:j1 + 1] = st[nstep - 1::nstep, self.qpos_slice]
            expect = t0 + h * np.arange(j0 * nstep + 1, j1 * nstep + 1)
            reset = was_reset(st[:, 0], expect, h)
            bad = np.flatnonzero(reset | ~np.isfinite(st).all(axis=1) | ~np.isfinite(sd).all(axis=1))
            if bad.size:
                usable = j0 + int(bad[0]) // nstep + 1  # the sample whose physics failed is kept
                why = "MuJoCo reset the unstable simulation" if reset[bad[0]] else "physics non-finite"
                failed = f"{why} {_when((usable - 1 - n_tare) * self.dt)}"
                break
            state = st[-1].copy()
            warm = data.qacc_warmstart.copy()
            if progress is not None:
                progress(j1, total)
        # Sensors, vectorised (the bank draws what per-sample calls would), then the interlock.
        acc = sens[:usable, self.accel_idx]
        av = daq.quantize(bank.measure_block(acc)) if usable else np.zeros((0, 4))
        saturated = np.abs(acc) > getattr(accelerometers, "RANGE_G", 1.7) * accelerometers.G
        k_end = usable - n_tare
        rec.tare_av[:min(usable, n_tare)] = av[:n_tare]
        rec.tare_force[:min(usable, n_tare)] = sens[:min(usable, n_tare), self.force_idx]
        rec.tare_enc[:min(usable, n_tare)] = sens[:min(usable, n_tare), self.encoder_idx]
        if k_end > 0:
            cal = accelerometers.tare(static_cal, rec.tare_av) if n_tare else static_cal
            e = slice(n_tare, usable)
            trip = monitor.first_trip(saturated[e], sens[e, self.encoder_idx])
            if trip is not None:
                k_end, failed = trip[0] + 1, trip[1]
            e = slice(n_tare, n_tare + k_end)
            rec.block(k_end, ao[e], av[e], cal.volts_to_in_s2(av[e]), sens[e, self.force_idx], sens[e, self.encoder_idx],
                      force[e], saturated[e])
            for k in range(0, k_end, self.pose_every):
                rec.pose(k, qpos[n_tare + k])
        if failed is not None:
            raise _Abort(failed)


def run_experiment(article: ArticleModel, disturbance: Disturbance, controller=None, duration_s: float | None = None, *,
                   seed: int = 0, metadata: dict | None = None, **rig_options) -> Run:
    """One experiment on a fresh Rig around ``article`` (see Rig and Rig.run)."""
    return Rig(article, **rig_options).run(disturbance, controller, duration_s, seed=seed, metadata=metadata)
