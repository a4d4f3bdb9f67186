"""The virtual wind tunnel's own roots: its sampled map linearised about equilibrium.

The tunnel (``rig.aero.tunnel.WindTunnel`` in the rig's DAQ loop) is a discrete map over one
DAQ sample: the physics' substeps with the air's load held as the hook holds it. Its state is
MuJoCo's (qpos, qvel, and qacc, which the load's extrapolation reads) and the hook's (the lag
states, the last sample's modal displacement and acceleration). Central finite differences of
that map about the equilibrium give its transition matrix; log(z) / H (H the sample) are the
twin's continuous-equivalent roots, to compare with the p-method's (the RFA's state space) and
with what the flutter test identifies. Whatever differs between the twin and the p-method
(modes above the basis, the hold, the integrator, the stingers' armatures) is in these roots,
except what is not smooth: the armatures' bearing friction (MuJoCo frictionloss, Coulomb) has
no linearisation about rest, so ``stiction=False`` takes it out (``stiction=True`` linearises
the stuck bearing, the limit of vanishing amplitude).
"""

from __future__ import annotations

import mujoco
import numpy as np

from rig.aero import tunnel


def sampled_map(tm: tunnel.TunnelModel, article, speed: float, density: float, *, hold: str | None = None,
                stiction: bool = False, eps: float = 1e-7) -> tuple[np.ndarray, float]:
    """(A, H): the transition matrix (n, n) of the truth's map over one DAQ sample of H seconds
    about equilibrium at ``speed`` (m/s) and ``density`` (kg/m^3), states (qpos, qvel, qacc, lag
    states, the modal displacement at the lag states' last update, the previous sample's modal
    acceleration); zero drive."""
    from rig import experiment

    hook = tunnel.WindTunnel(tm, float(speed), float(density), hold=hold)
    rig_ = experiment.Rig(article, physics_hook=hook)
    model = rig_.model
    if not stiction:
        model.dof_frictionloss[:] = 0.0
    data = rig_.article_data()
    hook.reset(model, data)
    nv, m, n, ns = model.nv, hook.m, hook.n, rig_.substeps
    i0 = 1000 * ns  # any sample index: the map does not depend on it

    def step(s: np.ndarray) -> np.ndarray:
        o = np.cumsum([0, nv, nv, nv, n * m, m, m])
        data.qpos[:], data.qvel[:], data.qacc[:] = s[o[0]:o[1]], s[o[1]:o[2]], s[o[2]:o[3]]
        hook.X[:] = s[o[3]:o[4]].reshape(n, m)
        hook.eta_prev[:] = s[o[4]:o[5]]
        hook.acc_prev = s[o[5]:o[6]].copy()
        hook.last_i, data.time = i0 - (1 if hook.every_substep else ns), 0.0  # the lag states' last update
        data.qacc_warmstart[:] = 0.0
        if hook.every_substep:
            for i in range(i0, i0 + ns):
                hook.apply(model, data, i)
                mujoco.mj_step(model, data)
        else:
            hook.apply(model, data, i0)
            mujoco.mj_step(model, data, ns)
        return np.concatenate([data.qpos, data.qvel, data.qacc, hook.X.ravel(), hook.eta_prev, hook.acc_prev])

    s0 = np.concatenate([article.qpos_eq, np.zeros(2 * nv + n * m), hook.eta_eq, np.zeros(m)])
    A = np.empty((len(s0), len(s0)))
    for j in range(len(s0)):
        d = np.zeros(len(s0))
        d[j] = eps
        A[:, j] = (step(s0 + d) - step(s0 - d)) / (2 * eps)
    return A, rig_.dt


def twin_roots(tm: tunnel.TunnelModel, article, speed: float, density: float, **options) -> np.ndarray:
    """The twin's continuous-equivalent roots (1/s, upper half-plane) at ``speed``: log of the
    sampled map's eigenvalues over its sample (``sampled_map``'s ``options``)."""
    A, H = sampled_map(tm, article, speed, density, **options)
    z = np.linalg.eigvals(A)
    p = np.log(z[np.abs(z) > 1e-12].astype(complex)) / H
    return p[p.imag > 0]


def nearest(roots: np.ndarray, p: complex) -> complex:
    return complex(roots[int(np.argmin(np.abs(roots - p)))])
