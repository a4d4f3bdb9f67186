"""``ironbird bench``'s rows in air: the virtual wind tunnel (the load per physics step, held
per sample from its start, and held per sample at its midpoint: ``tunnel.HOLDS``) and the dry
wind tunnel (``--mode emulated`` as the hardware runs it), on the bench's chirp, timed by the
bench's own ``best``."""

from __future__ import annotations


def air_rows(prm, article, base_rig, speed: float, volts, duration_s: float, seed: int, best) -> list[tuple[str, float, str]]:
    """(name, CPU s, status) per row at ``speed`` (m/s). ``base_rig``: the bench's plain rig (its
    tare and substeps give the steps a run takes); ``best(fn)``: (CPU s, status) of ``fn()``.
    A run the interlock stops early is charged per step it ran (its CPU time scaled to the full
    length), its status saying so."""
    from rig import experiment
    from rig.aero import emulation, ironbird, tunnel, wind_tunnel

    aero = ironbird.aero_parameters(prm.source)
    setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], [speed, 2 * speed])
    tm = tunnel.build(setup, article.config.id, article)
    steps = (base_rig.n_tare + len(volts)) * base_rig.substeps
    rows = []
    for label, hold in (("per physics step", "step"), ("per sample, held", "sample"), ("per sample, midpoint", "midpoint")):
        tunnel_rig = experiment.Rig(article, physics_hook=tunnel.WindTunnel(tm, speed, aero["density"], hold=hold))
        rows.append((f"wind tunnel {speed:g} m/s, aero {label}", *best(lambda: tunnel_rig.run(volts, None, duration_s, seed=seed).status)))
    em = emulation.build(tm, article)
    # The emulator as the hardware runs it (one state-space update), then its per-step
    # formulation (the reference it equals), side by side.
    for per_step, label in ((False, ""), (True, ", per-step emulator")):
        emu, emu_rig = wind_tunnel.emulated_rig(em, article, speed, aero["density"], volts, per_step=per_step)
        ran = []

        def emulated() -> str:
            run = emu_rig.run(volts, emu, duration_s, seed=seed)
            ran.append((base_rig.n_tare + run.metadata["recorded_samples"]) * base_rig.substeps)
            return run.status

        wall, status = best(emulated)
        if ran[-1] < steps:
            wall, status = wall * steps / ran[-1], f"{status} (CPU scaled from its {ran[-1]} of {steps} steps)"
        rows.append((f"emulated wind tunnel {speed:g} m/s (dry, 4 stingers{label})", wall, status))
    return rows
