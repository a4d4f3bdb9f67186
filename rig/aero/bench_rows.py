"""``ironbird bench``'s rows in air: the virtual wind tunnel (the load per physics step, held
per sample from its start, and held per sample at its midpoint: ``tunnel.HOLDS``) and the dry
wind tunnel (``--mode emulated`` as the hardware runs it), on the bench's chirp, as cases for
the bench's interleaved timing (``rig.analysis.step_benchmark.timed_rows``)."""

from __future__ import annotations


def air_rows(prm, article, base_rig, speed: float, volts, duration_s: float, seed: int) -> list[tuple[str, object]]:
    """(name, case) per row at ``speed`` (m/s), for the bench to time in its rounds: ``case()``
    runs once and returns (status, physics steps it ran). ``base_rig``: the bench's plain rig
    (its tare and substeps give the steps a run takes). A run the interlock stops early ran
    fewer steps than the others; the bench scales its CPU time to the full length."""
    from rig import experiment
    from rig.aero import emulation, ironbird, tunnel, wind_tunnel

    aero = ironbird.aero_parameters(prm.source)
    setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], [speed, 2 * speed])
    tm = tunnel.build(setup, article.config.id, article)

    def case(rig, controller=None):
        def run() -> tuple[str, int]:
            r = rig.run(volts, controller, duration_s, seed=seed)
            return r.status, (base_rig.n_tare + r.metadata["recorded_samples"]) * base_rig.substeps
        return run

    rows = []
    for label, hold in (("per physics step", "step"), ("per sample, held", "sample"), ("per sample, midpoint", "midpoint")):
        tunnel_rig = experiment.Rig(article, physics_hook=tunnel.WindTunnel(tm, speed, aero["density"], hold=hold))
        rows.append((f"wind tunnel {speed:g} m/s, aero {label}", case(tunnel_rig)))
    em = emulation.build(tm, article)
    # The emulator as the hardware runs it (one state-space update), then its per-step
    # formulation (the reference it equals), side by side.
    for per_step, label in ((False, ""), (True, ", per-step emulator")):
        emu, emu_rig = wind_tunnel.emulated_rig(em, article, speed, aero["density"], volts, per_step=per_step)
        rows.append((f"emulated wind tunnel {speed:g} m/s (dry, 4 stingers{label})", case(emu_rig, emu)))
    return rows
