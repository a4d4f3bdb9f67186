"""Assemble the article in a configuration: static equilibrium, stinger alignment, modal damping.

The steps follow the real rig's set-up: hang the article, let it settle under gravity, then
re-align each stinger so its armature rests mid-stroke under the new attachment point; finally
give the article its measured modal damping (Callahan 2019, Table A: 0.12, 0.12, 0.08, 0.08,
0.02, 0.02) with one fixed tendon per table mode.

The integrator is Euler: stiffness explicit (stable while the stiffest mode has w h < 2, checked
here), joint damping implicit, tendon damping explicit (checked here too).
"""

from __future__ import annotations

import mujoco
import numpy as np

from rig.model import linear, modal
from rig.model.article import STINGERS, ArticleModel, build_spec
from rig.model.configurations import Configuration, validate
from rig.model.params import Parameters
from rig.model.reference import MODE_NAMES, damping_ratios


def _settle(spec: mujoco.MjSpec, params: Parameters, qpos0: np.ndarray | None) -> tuple[mujoco.MjModel, np.ndarray]:
    model = spec.compile()
    return model, linear.equilibrium(model, np.zeros(model.nq) if qpos0 is None else qpos0)


def set_rest_lengths(spec: mujoco.MjSpec, params: Parameters) -> np.ndarray:
    """Set each coil spring's free length so the article hangs level at the design height.

    As on the real rig (turnbuckles on the springs), the four spring forces are the
    least-norm set that carries the weight with no net moment about the centre of mass.
    Returns the horizontal position (x, y, m) of the weight's centre the springs carry.
    """
    s, st = params["suspension"], params["stinger"]
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    centre = model.body("fuselage_centre").id
    weight = float(model.body_subtreemass[centre]) * 9.81
    loads = [(weight, data.subtree_com[centre][:2])]
    for name in STINGERS:  # each armature hangs on its stinger
        loads.append((st["armature_mass"] * 9.81, data.site(f"{name}_attach").xpos[:2]))
    total = sum(w for w, _ in loads)
    cg = sum(w * xy for w, xy in loads) / total
    feet = [t.name.removeprefix("spring_") for t in spec.tendons if t.name.startswith("spring_")]
    xy = np.array([data.site(f"leg_{f}_foot").xpos[:2] for f in feet])
    A = np.vstack([np.ones(len(feet)), xy[:, 0], xy[:, 1]])
    forces = np.linalg.lstsq(A, total * np.array([1.0, cg[0], cg[1]]), rcond=None)[0]
    if np.any(forces <= 0):
        raise ValueError(f"the centre of mass {cg} lies outside the legs' footprint: a spring would push")
    for f, force in zip(feet, forces):
        free = s["spring_length"] - force / s["spring_stiffness"]
        spec.tendon(f"spring_{f}").springlength = [free, free]
    # The armature hangs from the wing on its stinger: tension m g at mid-stroke.
    L0 = st["length"] - st["armature_mass"] * 9.81 / st["axial_stiffness"]
    for a in spec.actuators:
        if a.name.startswith("stinger_"):
            a.biasprm[0] = st["axial_stiffness"] * L0
    return cg


class StepStabilityError(ValueError):
    """The physics step is too long for the model's stiffest mode or its dampers (explicit)."""


# A fixed tendon costs MuJoCo time for every joint it touches: the full 54-joint dampers took
# half of each step. Coefficients under this fraction of a damper's largest are dropped (the
# default; the parameter file's [simulation] modal_damper_floor is what the builder uses). A higher
# floor is cheaper but leaks the dampers onto the out-of-table modes: at 3 % their damping rises by
# up to 68 % (configuration 0, 39.5 Hz) and 10 % (configuration 3, 30.4 Hz), measured by
# ``ironbird bench --step-candidates``.
DAMPER_COEF_FLOOR = 0.01
# Euler applies tendon damping explicitly: stable while h * lambda_max(M^-1 D) < 2.
STABLE_HD = 0.5


def modal_damper_terms(M: np.ndarray, C: np.ndarray, shapes: np.ndarray, frequencies_hz: np.ndarray, table: dict[str, int],
                       targets: np.ndarray, floor: float = DAMPER_COEF_FLOOR) -> list[tuple[str, np.ndarray, float]]:
    """(name, c_k, d_k) of one damper per table mode: c_k = M phi_k with the entries under ``floor``
    of the largest dropped, d_k (N s/m per unit c) topping mode k up from its own damping phi_k^T C phi_k
    to 2 zeta_k w_k, scaled by 1 / (phi_k^T c_k)^2 for the dropped entries. M, C (nv, nv); shapes
    (nv, nv) mass-normalised columns; ``table`` table-mode name -> column; ``targets`` zeta per MODE_NAMES."""
    out = []
    for name, zeta in zip(MODE_NAMES, targets):
        i = table[name]
        phi = shapes[:, i]
        w = 2 * np.pi * frequencies_hz[i]
        own = float(phi @ C @ phi)
        if 2 * zeta * w <= own:
            raise ValueError(f"mode {name}: the article's own damping already exceeds the target {zeta}")
        coef = M @ phi
        coef[np.abs(coef) < floor * np.max(np.abs(coef))] = 0.0
        out.append((name, coef, (2 * zeta * w - own) / float(phi @ coef) ** 2))
    return out


def add_modal_dampers(spec: mujoco.MjSpec, model: mujoco.MjModel, modes: modal.Modes, targets: np.ndarray,
                      timestep: float | None = None, floor: float = DAMPER_COEF_FLOOR) -> np.ndarray:
    """One fixed tendon per table mode: length ~ modal coordinate, damping tops up to target.

    The tendon's joint coefficients c_k and damping d_k are ``modal_damper_terms``'s, so its
    length is (nearly) the modal coordinate eta_k = phi_k^T M q and it adds d_k c_k c_k^T to the
    damping matrix (the survey's damping moves by under 1e-4).
    The integrator applies this damping explicitly; ``timestep`` (default the model's) is
    checked against the bound h sum_k d_k c_k^T M^-1 c_k < STABLE_HD. Returns the d_k.
    """
    h = model.opt.timestep if timestep is None else timestep
    dampers = modal_damper_terms(modes.M, modes.C, modes.shapes, modes.frequencies_hz, modes.table, targets, floor)
    explicit_rate = sum(d * float(c @ np.linalg.solve(modes.M, c)) for _, c, d in dampers)
    if explicit_rate * h > STABLE_HD:
        raise StepStabilityError(f"physics step {h:g} s is too long for the modal dampers' explicit damping "
                                 f"(h lambda = {explicit_rate * h:.2f} > {STABLE_HD})")
    out = []
    for name, coef, d in dampers:
        t = spec.add_tendon(name=f"modal_damper_{name}")
        for j in range(model.njnt):
            c = coef[model.jnt_dofadr[j]]
            if c != 0.0:
                t.wrap_joint(model.joint(j).name, float(c))
        t.damping = [d, 0, 0]
        out.append(d)
    return np.array(out)


def add_foot_dampers(spec: mujoco.MjSpec, model: mujoco.MjModel, qpos: np.ndarray, params: Parameters) -> None:
    """A fixed tendon per foot and horizontal direction, damping the foot's velocity there.

    The coil springs are spatial tendons, which damp only along their own axis; a foot swinging
    sideways (the yaw and sway pendulums) would see no damping at all. Each tendon's joint
    coefficients are the foot site's translational Jacobian row at ``qpos`` (the static
    equilibrium), so its length rate is the foot's horizontal velocity, and its damping is
    ``[suspension] foot_lateral_damping`` (N s/m).
    """
    c = params["suspension"]["foot_lateral_damping"]
    if c == 0:
        return
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    jacp = np.zeros((3, model.nv))
    for site in [model.site(i).name for i in range(model.nsite)]:
        if not (site.startswith("leg_") and site.endswith("_foot")):
            continue
        mujoco.mj_jacSite(model, data, jacp, None, model.site(site).id)
        for axis, row in zip("xy", jacp[:2]):
            t = spec.add_tendon(name=f"{site}_damper_{axis}")
            for j in range(model.njnt):
                coef = float(row[model.jnt_dofadr[j]])
                if abs(coef) > 1e-12:
                    t.wrap_joint(model.joint(j).name, coef)
            t.damping = [c, 0, 0]


STABLE_WH = 1.8  # Euler treats stiffness explicitly: stable while w_max h < 2


def check_step_stability(modes: modal.Modes, timestep: float) -> None:
    w_max = 2 * np.pi * float(modes.frequencies_hz[-1])
    if w_max * timestep > STABLE_WH:
        raise StepStabilityError(
            f"physics step {timestep:g} s is too long for the model's stiffest mode at "
            f"{w_max / (2 * np.pi):.0f} Hz (w h = {w_max * timestep:.2f} > {STABLE_WH}): "
            f"shorten [simulation] timestep or coarsen the discretisation")


def add_selective_armature(spec: mujoco.MjSpec, model: mujoco.MjModel, qpos: np.ndarray) -> mujoco.MjModel:
    """Armature on the stiffest elastic joints (``rig.model.mass_scaling``) until the stiffest mode
    meets the step's bound w h <= STABLE_WH; the recompiled model. Armature carries no weight,
    so the equilibrium ``qpos`` stands."""
    from rig.model import linear, mass_scaling

    M = linear.mass_matrix(model, qpos)
    K, _ = linear.stiffness_damping(model, qpos)
    cap_hz = STABLE_WH / (2 * np.pi * model.opt.timestep)
    armature = mass_scaling.selective_armature(M, K, modal.elastic_dofs(model), cap_hz)
    for j in range(model.njnt):
        a = float(armature[model.jnt_dofadr[j]])
        if a > 0:
            spec.joint(model.joint(j).name).armature += a
    return spec.compile()


def article_from_files(config_id: int, parameters=None, configurations=None) -> ArticleModel:
    """The article in configuration ``config_id``, from a parameter and a configuration file
    (default: the models' own, ``rig.paths``), validated, settled, aligned and damped."""
    from rig.model import configurations as cf, params as pm
    from rig.paths import DEFAULT_CONFIGURATIONS, DEFAULT_PARAMETERS

    prm = pm.load(parameters or DEFAULT_PARAMETERS)
    path = configurations or DEFAULT_CONFIGURATIONS
    return build_article(prm, cf.get(cf.load_all(prm, path), config_id), source=str(path))


def build_article(params: Parameters, config: Configuration, wing_segments: int | None = None,
                  damping: bool = True, source: str = "<memory>") -> ArticleModel:
    """The article in ``config``, settled, aligned and damped, ready to simulate."""
    validate(config, params, source)
    spec, layout, assets = build_spec(params, config, wing_segments)
    set_rest_lengths(spec, params)
    model, q = _settle(spec, params, None)

    # Re-align the stingers (armatures mid-stroke, one stinger length under the attachment)
    # until the armatures rest within a micrometre of mid-stroke.
    arm = [model.joint(f"{n}_armature").qposadr[0] for n in STINGERS]
    for _ in range(5):
        data = mujoco.MjData(model)
        data.qpos[:] = q
        mujoco.mj_forward(model, data)
        housings = {n: data.site(f"{n}_attach").xpos - np.array([0, 0, params["stinger"]["length"]]) for n in STINGERS}
        spec, layout, assets = build_spec(params, config, wing_segments, housings)
        set_rest_lengths(spec, params)
        model, q = _settle(spec, params, q)
        if np.max(np.abs(q[arm])) < 1e-7:
            break

    add_foot_dampers(spec, model, q, params)
    model = spec.compile()
    if params["simulation"]["mass_scaling"]:
        model = add_selective_armature(spec, model, q)
    modes = modal.normal_modes(model, q)
    check_step_stability(modes, model.opt.timestep)
    if damping:
        add_modal_dampers(spec, model, modes, damping_ratios(), floor=params["simulation"]["modal_damper_floor"])
        model = spec.compile()
    key = spec.add_key(name="equilibrium", qpos=list(q))
    key.qvel = [0.0] * model.nv
    model = spec.compile()
    return ArticleModel(spec, model, params, config, layout, q, assets)
