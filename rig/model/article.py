"""The Iron Bird article as a MuJoCo model, built programmatically with ``mujoco.MjSpec``.

The article hangs inverted from four ceiling anchors on coil springs (spatial tendons with
stiffness) attached to its four legs. Its wing box carries six scalar suspension joints
(three slides, three hinges) instead of a free joint, so that fixed tendons (the modal
dampers) can span every degree of freedom. The wings and the forward/aft fuselage are chains
of rigid sheet-metal segments joined by elastic hinges (bending and torsion), stiffness from
E I / l and G J / l of the sections (see models/ironbird/README.md for the derivation).

Every body frame is aligned with the world: x forward (nose), y left, z up (the ceiling).
Four stingers stand on grounded housings under the wings: an armature on a vertical slide
joint (where the voice coil will push) and a stiff axial spring (the stinger) up to the wing.
The spring is a passive affine actuator on the stinger tendon, so MuJoCo's ``actuatorfrc``
sensor reads the stinger force as the PCB 208A03 force gauge does.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from rig.model import geometry
from rig.model.configurations import BAG_HEIGHT, Configuration, chord_at
from rig.model.params import Parameters

SIDES = {"left": 1.0, "right": -1.0}
STINGERS = ("gust_left", "aileron_left", "gust_right", "aileron_right")
ACCELEROMETERS = ("accel_1", "accel_2", "accel_3", "accel_4")  # LE left, TE left, LE right, TE right
ACCEL_SITES = {"accel_1": ("left", "le"), "accel_2": ("left", "te"), "accel_3": ("right", "le"), "accel_4": ("right", "te")}
SUSPENSION_JOINTS = ("susp_x", "susp_y", "susp_z", "susp_roll", "susp_pitch", "susp_yaw")
STEEL_RGBA = (0.62, 0.64, 0.68, 1.0)
SAND_RGBA = (0.80, 0.68, 0.42, 1.0)


@dataclass
class Layout:
    """Derived geometry shared by the builder and the analysis (all in m)."""

    params: Parameters
    wing_segments: int
    fuselage_segments: int

    @property
    def wing_root_y(self) -> float:
        return self.params["fuselage"]["centre_width"] / 2

    @property
    def wing_segment_length(self) -> float:
        return self.params["wing"]["semi_span"] / self.wing_segments

    def thickness_at(self, span: float) -> float:
        w = self.params["wing"]
        return w["root_thickness"] + (w["tip_thickness"] - w["root_thickness"]) * span / w["semi_span"]

    def chord_at(self, span: float) -> float:
        return chord_at(self.params, span)

    def wing_point(self, span: float, chord_fraction: float) -> tuple[int, np.ndarray]:
        """Segment index and position in its body frame of a point on the wing's mid-plane."""
        ell = self.wing_segment_length
        seg = min(int(span // ell), self.wing_segments - 1)
        x = self.chord_at(span) * (0.5 - chord_fraction)
        return seg, np.array([x, span - seg * ell, 0.0])


@dataclass
class ArticleModel:
    """A compiled article in one configuration, with its static equilibrium."""

    spec: mujoco.MjSpec
    model: mujoco.MjModel
    params: Parameters
    config: Configuration
    layout: Layout
    qpos_eq: np.ndarray
    assets: dict[str, bytes] = field(repr=False, default_factory=dict)

    def make_data(self) -> mujoco.MjData:
        data = mujoco.MjData(self.model)
        data.qpos[:] = self.qpos_eq
        mujoco.mj_forward(self.model, data)
        return data

    def joint_ids(self, prefix: str) -> list[int]:
        return [j for j in range(self.model.njnt) if self.model.joint(j).name.startswith(prefix)]


def wing_body(side: str, i: int) -> str:
    return f"wing_{side}_{i + 1}"


def _mesh_geom(spec: mujoco.MjSpec, body: mujoco.MjsBody, name: str, mesh, assets: dict[str, bytes], density: float) -> None:
    fname = f"{name}.stl"
    assets[fname] = geometry.stl_bytes(mesh)
    m = spec.add_mesh(name=name, file=fname)
    m.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_EXACT
    body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_MESH, meshname=name, density=density, rgba=STEEL_RGBA)


def sandbag_pieces(layout, k: int, bag) -> list[tuple[str, float, float, float]]:
    """[(geom name, span station m, half width along the span m, share of the mass)] of the
    configuration's ``k``-th sandbag: one rigid box on the wing segment under its centre."""
    return [(f"sandbag_{k}", bag.span, bag.footprint / 2, 1.0)]


def _box(body: mujoco.MjsBody, name: str, half: tuple[float, float, float], pos, mass: float, rgba=STEEL_RGBA) -> None:
    body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=list(half), pos=list(pos), mass=mass, rgba=rgba)


def _elastic_joints(body: mujoco.MjsBody, name: str, axes: dict[str, tuple[float, float, float]], stiffness: dict[str, float],
                    damping_ratio: float, jtype=mujoco.mjtJoint.mjJNT_HINGE) -> None:
    # Structural damping proportional to stiffness (ratio damping_ratio at 30 Hz).
    w_ref = 2 * np.pi * 30.0
    for kind, axis in axes.items():
        k = stiffness[kind]
        body.add_joint(name=f"{name}_{kind}", type=jtype, axis=list(axis), stiffness=k, damping=2 * damping_ratio * k / w_ref)


def wing_section_stiffness(E_plate: float, E: float, G: float, chord: float, t: float, flange: float) -> tuple[float, float]:
    """Bending E I (about the chord line's centroid) and St-Venant G J of the wing section (N m^2).

    A flat sheet of chord c and thickness t with both edges bent down into flanges of depth
    h (an open channel): I = c t^3/12 + c t zc^2 + 2 [t h^3/12 + t h (h/2 - zc)^2] about the
    centroid zc = h^2/(c + 2h) below the sheet; J = (c + 2h) t^3 / 3 (thin open section).
    The bare sheet bends as a plate (E / (1 - nu^2), anticlastic curvature restrained); the
    flanges as beams (E).
    """
    zc = flange ** 2 / (chord + 2 * flange)
    EI = E_plate * (chord * t ** 3 / 12 + chord * t * zc ** 2) + E * 2 * (t * flange ** 3 / 12 + t * flange * (flange / 2 - zc) ** 2)
    GJ = G * (chord + 2 * flange) * t ** 3 / 3
    return EI, GJ


def build_spec(params: Parameters, config: Configuration, wing_segments: int | None = None,
               housings: dict[str, np.ndarray] | None = None) -> tuple[mujoco.MjSpec, Layout, dict[str, bytes]]:
    """The article's MjSpec (no modal dampers yet) and its mesh assets.

    ``housings`` maps stinger names to the world position of the armature at mid-stroke; when
    omitted, each stands one stinger length under its attachment point in the design shape.
    """
    mat, w, f, tail, s, st = (params[k] for k in ("material", "wing", "fuselage", "tail", "suspension", "stinger"))
    E_plate = mat["youngs_modulus"] / (1 - 0.3 ** 2)  # sheet bending: plate modulus (anticlastic restraint)
    G, rho = mat["shear_modulus"], mat["density"]
    layout = Layout(params, int(wing_segments or w["segments"]), int(f["segments"]))
    assets: dict[str, bytes] = {}

    spec = mujoco.MjSpec()
    spec.modelname = f"ironbird_{config.name}"
    spec.option.timestep = params["simulation"]["timestep"]
    # Euler: stiffness explicit like implicitfast (no numerical damping of the modes), joint
    # damping implicit, and no dense M - h D to factor each step: the modal dampers are
    # rank-one tendons that implicitfast would fold into that matrix (1.8x the cost per step).
    # Their explicit damping is stable by a wide margin (checked in rig.model.build.add_modal_dampers).
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    spec.option.gravity = [0, 0, -9.81]
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    if not params["simulation"]["solver_warmstart"]:  # see the parameter file's note
        spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_WARMSTART
    spec.compiler.autolimits = True
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 960
    spec.stat.center = [0, 0, s["article_height"]]
    spec.stat.extent = 1.6

    # Wing box with the six suspension joints.
    H = s["article_height"]
    centre = spec.worldbody.add_body(name="fuselage_centre", pos=[0, 0, H])
    for name, axis in zip(SUSPENSION_JOINTS, np.eye(3).tolist() * 2):
        jtype = mujoco.mjtJoint.mjJNT_SLIDE if name in SUSPENSION_JOINTS[:3] else mujoco.mjtJoint.mjJNT_HINGE
        centre.add_joint(name=name, type=jtype, axis=axis)
    bw, bh, tw = f["width"], f["height"], f["wall_thickness"]
    _mesh_geom(spec, centre, "fuselage_centre", geometry.centred_tube(f["centre_length"], f["centre_width"], bh, tw), assets, rho)
    if f["centre_ballast"] > 0:
        for side, sy in SIDES.items():
            _box(centre, f"centre_ballast_{side}", (0.08, 0.025, bh / 2 - tw), (f["centre_ballast_x"], sy * f["centre_ballast_offset"], 0), f["centre_ballast"] / 2)

    # Legs (to the ceiling) and the coil springs.
    leg_top = bh / 2 + s["leg_length"]
    for ix, sx in (("fwd", 1), ("aft", -1)):
        for iy, sy in (("left", 1), ("right", -1)):
            leg = f"leg_{ix}_{iy}"
            base = (sx * s["leg_x"], sy * s["leg_y"], bh / 2)
            _mesh_geom(spec, centre, leg, geometry.round_tube(s["leg_length"], s["leg_diameter"], s["leg_wall"], base), assets, rho)
            centre.add_site(name=f"{leg}_foot", pos=[base[0], base[1], leg_top], size=[0.01] * 3)
            spec.worldbody.add_site(name=f"anchor_{ix}_{iy}", pos=[base[0], base[1], H + leg_top + s["spring_length"]], size=[0.015] * 3)
            spring = spec.add_tendon(name=f"spring_{ix}_{iy}", width=0.006, rgba=[0.3, 0.3, 0.35, 1])
            spring.wrap_site(f"anchor_{ix}_{iy}")
            spring.wrap_site(f"{leg}_foot")
            spring.stiffness = [s["spring_stiffness"], 0, 0]
            spring.damping = [s["spring_damping"], 0, 0]
            # Free length set so each spring carries a quarter of the weight at the design height;
            # the exact equilibrium is solved after compilation.
            spring.springlength = [s["spring_length"], s["spring_length"]]  # adjusted in _set_spring_lengths

    # Flexible fuselage: forward and aft chains of box sections.
    Ib = (bw * bh ** 3 - (bw - 2 * tw) * (bh - 2 * tw) ** 3) / 12
    Am, pm = (bw - tw) * (bh - tw), 2 * ((bw - tw) + (bh - tw))
    GJ_f = G * 4 * Am ** 2 * tw / pm * f["torsion_stiffness_factor"]
    for part, sx, length, end in (("fwd", 1.0, f["forward_length"], "nose"), ("aft", -1.0, f["aft_length"], "tail")):
        EI_f = mat["youngs_modulus"] * Ib * f[f"{'forward' if part == 'fwd' else 'aft'}_bending_stiffness_factor"]
        ell = length / layout.fuselage_segments
        parent, pos = centre, [sx * f["centre_length"] / 2, 0, 0]
        for i in range(layout.fuselage_segments):
            name = f"fuselage_{part}_{i + 1}"
            body = parent.add_body(name=name, pos=pos)
            # The half-fuselage's torsion compliance is lumped in its first joint: its roll
            # inertia sits in the end ballast, and distributed torsion hinges between light box
            # segments would ring at kHz, beyond what the explicit 0.5 ms step can integrate.
            axes = {"bending": (0, 1, 0), "torsion": (1, 0, 0)} if i == 0 else {"bending": (0, 1, 0)}
            root = 2.0 if i == 0 else 1.0  # Hencky chain: the clamped end's spring is 2 EI / l
            _elastic_joints(body, name, axes, {"bending": root * EI_f / ell, "torsion": GJ_f / length}, w["joint_damping_ratio"])
            _mesh_geom(spec, body, name, geometry.box_tube(ell, bw, bh, tw, sx), assets, rho)
            parent, pos = body, [sx * ell, 0, 0]
        if end == "nose" and f["nose_ballast"] > 0:
            for side, sy in SIDES.items():
                _box(parent, f"nose_ballast_{side}", (0.03, 0.02, 0.02), (ell - 0.03, sy * f["nose_ballast_offset"], -bh / 2 - 0.02), f["nose_ballast"] / 2)
        if end == "tail":
            t = tail["sheet_thickness"]
            stab = geometry.plate((tail["stabiliser_chord"], tail["stabiliser_span"], t), (-ell + tail["stabiliser_chord"] / 2, 0, -bh / 2 - t / 2))
            fin = geometry.plate((tail["fin_chord"], t, tail["fin_height"]), (-ell + tail["fin_chord"] / 2, 0, -bh / 2 - tail["fin_height"] / 2))
            _mesh_geom(spec, parent, "stabiliser", stab, assets, rho)
            _mesh_geom(spec, parent, "fin", fin, assets, rho)
            if tail["ballast"] > 0:
                for side, sy in SIDES.items():
                    _box(parent, f"tail_ballast_{side}", (0.03, 0.02, 0.015), (-ell + tail["stabiliser_chord"] / 2, sy * tail["ballast_offset"], -bh / 2 - t - 0.015), tail["ballast"] / 2)

    # The wing sheet's carry-through, from root to root inside the chassis, on the bolted
    # joint's compliance (heave and pitch springs at the chassis centre). Without it the
    # roots are clamped alike for symmetric and antisymmetric wing torsion: the fuselage's
    # pitch stiffness is about 1000x the wings' torsion stiffness, so the torsion pair could
    # not split as measured (Table A: 11.78 / 12.73 Hz).
    carry = centre.add_body(name="wing_carry_through", pos=[0, 0, 0])
    mount = {"heave": f["wing_mount_heave_stiffness"], "pitch": f["wing_mount_pitch_stiffness"]}
    _elastic_joints(carry, "fuselage_wing_mount", {"heave": (0, 0, 1)}, mount, w["joint_damping_ratio"], mujoco.mjtJoint.mjJNT_SLIDE)
    _elastic_joints(carry, "fuselage_wing_mount", {"pitch": (0, 1, 0)}, mount, w["joint_damping_ratio"])
    _mesh_geom(spec, carry, "wing_carry_through", geometry.plate((w["root_chord"], 2 * layout.wing_root_y, w["root_thickness"]), (0, 0, 0)), assets, rho)

    # Wings: chains of tapered sheet segments, joints at each segment's inboard edge on the
    # mid-chord line (the elastic axis of a flat sheet).
    ell = layout.wing_segment_length
    for side, sy in SIDES.items():
        parent, pos = carry, [0, sy * layout.wing_root_y, 0]
        for i in range(layout.wing_segments):
            s0, s1 = i * ell, (i + 1) * ell
            c0, c1 = layout.chord_at(s0), layout.chord_at(s1)
            t0, t1 = layout.thickness_at(s0), layout.thickness_at(s1)
            EI, GJ = wing_section_stiffness(E_plate, mat["youngs_modulus"], G, c0, t0, w["edge_flange"])
            name = wing_body(side, i)
            body = parent.add_body(name=name, pos=pos)
            # Hencky bar chain: hinges at the segment ends carry E I / l and G J / l; the first
            # bar's rotation is the slope at its middle, so the root hinge carries twice that
            # (2 E I / l), which makes the chain converge as 1/N^2 instead of 1/N.
            root = 2.0 if i == 0 else 1.0
            _elastic_joints(body, name, {"bending": (1, 0, 0), "torsion": (0, 1, 0)},
                            {"bending": root * EI / ell, "torsion": root * GJ / ell}, w["joint_damping_ratio"])
            _mesh_geom(spec, body, name, geometry.tapered_plate(ell, c0, c1, t0, t1, sy), assets, rho)
            if w["edge_flange"] > 0:
                for edge, ex in (("le", 1.0), ("te", -1.0)):
                    flange = geometry.edge_flange(ell, c0, c1, t0, t1, w["edge_flange"], sy, ex)
                    _mesh_geom(spec, body, f"{name}_{edge}_flange", flange, assets, rho)
            parent, pos = body, [0, sy * ell, 0]
        # Tip bar and the two accelerometer sites on the last segment.
        tip_body, ct, tt = parent, layout.chord_at(w["semi_span"]), layout.thickness_at(w["semi_span"])
        inset = params["accelerometer"]["edge_inset"]
        if w["tip_pod_mass"] > 0:
            # A compact block on the elastic axis: adds mass, not pitch inertia.
            _box(tip_body, f"tip_pod_{side}", (0.02, 0.015, 0.01), (0, sy * (ell - 0.015), tt / 2 + 0.01), w["tip_pod_mass"])
        for accel, (aside, edge) in ACCEL_SITES.items():
            if aside == side:
                x = (ct / 2 - inset) * (1 if edge == "le" else -1)
                tip_body.add_site(name=accel, pos=[x, sy * (ell - inset), tt / 2 + 0.012], size=[0.008] * 3, rgba=[0.1, 0.4, 0.9, 1])

    # Sandbags.
    for k, bag in enumerate(config.sandbags, start=1):
        sy = SIDES[bag.wing]
        a = bag.footprint / 2
        for name, span, half_span, share in sandbag_pieces(layout, k, bag):
            seg, p = layout.wing_point(span, bag.chord_fraction)
            t = layout.thickness_at(span)
            _box(spec.body(wing_body(bag.wing, seg)), name, (a, half_span, BAG_HEIGHT / 2), (p[0], sy * p[1], t / 2 + BAG_HEIGHT / 2),
                 share * bag.mass, SAND_RGBA)

    # Stingers: attachment sites on the wing's underside, grounded housings, armatures.
    for name in STINGERS:
        kind, side = name.split("_")
        sy = SIDES[side]
        seg, p = layout.wing_point(st[f"{kind}_span_fraction"] * w["semi_span"], st[f"{kind}_chord_fraction"])
        span = st[f"{kind}_span_fraction"] * w["semi_span"]
        spec.body(wing_body(side, seg)).add_site(name=f"{name}_attach", pos=[p[0], sy * p[1], -layout.thickness_at(span) / 2], size=[0.006] * 3)
        if housings is not None:
            mid = housings[name]
        else:
            mid = np.array([p[0], sy * (layout.wing_root_y + span), H - st["length"]])
        housing = spec.worldbody.add_body(name=f"{name}_housing", pos=[mid[0], mid[1], mid[2] - 0.06])
        housing.add_geom(name=f"{name}_housing", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.025, 0.05], pos=[0, 0, -0.05], rgba=[0.15, 0.15, 0.18, 1], mass=1.0)
        arm = spec.worldbody.add_body(name=f"{name}_armature", pos=list(mid))
        half_stroke = st["stroke"] / 2
        arm.add_joint(name=f"{name}_armature", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1],
                      damping=st["armature_damping"], range=[-half_stroke, half_stroke], limited=mujoco.mjtLimited.mjLIMITED_FALSE)
        arm.add_geom(name=f"{name}_armature", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.012, 0.03], pos=[0, 0, -0.03], mass=st["armature_mass"], rgba=[0.75, 0.45, 0.1, 1])
        arm.add_site(name=f"{name}_rod", pos=[0, 0, 0], size=[0.005] * 3)
        rod = spec.add_tendon(name=f"stinger_{name}", width=0.003, rgba=[0.85, 0.85, 0.2, 1])
        rod.wrap_site(f"{name}_rod")
        rod.wrap_site(f"{name}_attach")
        # The stinger's axial spring as an affine passive force on the tendon, readable by a
        # force sensor: F = k (L0 - L) - c dL/dt (compression positive). L0 set after equilibrium.
        spring = spec.add_actuator(name=f"stinger_{name}", target=f"stinger_{name}", trntype=mujoco.mjtTrn.mjTRN_TENDON)
        spring.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        spring.gainprm[0] = 0.0
        spring.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        spring.biasprm[:3] = [st["axial_stiffness"] * st["length"], -st["axial_stiffness"], -st["axial_damping"]]
        spring.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE  # gain 0: ctrl has no effect
        # The voice-coil force on the armature (N, positive up): the rig's drive chain sets ctrl.
        coil = spec.add_actuator(name=f"coil_{name}", target=f"{name}_armature", trntype=mujoco.mjtTrn.mjTRN_JOINT)
        coil.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        coil.gainprm[0] = 1.0
        coil.biastype = mujoco.mjtBias.mjBIAS_NONE
        coil.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
        spec.add_sensor(name=f"force_{name}", type=mujoco.mjtSensor.mjSENS_ACTUATORFRC, objtype=mujoco.mjtObj.mjOBJ_ACTUATOR, objname=f"stinger_{name}")
        spec.add_sensor(name=f"encoder_{name}", type=mujoco.mjtSensor.mjSENS_JOINTPOS, objtype=mujoco.mjtObj.mjOBJ_JOINT, objname=f"{name}_armature")

    for accel in ACCELEROMETERS:
        spec.add_sensor(name=accel, type=mujoco.mjtSensor.mjSENS_ACCELEROMETER, objtype=mujoco.mjtObj.mjOBJ_SITE, objname=accel)

    spec.assets = dict(assets)
    return spec, layout, assets
