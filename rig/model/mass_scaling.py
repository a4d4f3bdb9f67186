"""Selective mass scaling: armature on the chain's stiffest joints, so a longer step stays stable.

Euler treats joint stiffness explicitly, so a step h is stable only while the stiffest mode has
w h < 2 (``build.STABLE_WH`` with a margin). The article's stiffest modes (800-860 Hz: short wing
segments and the forward fuselage segment bending) sit far above the physics of interest (below
60 Hz), so explicit dynamics' standard remedy applies (selective mass scaling, e.g. Olovsson,
Simonsson and Unosson, IJNME 2005): add inertia that the stiff modes feel and the low ones do not.
MuJoCo's joint armature is such an inertia: it adds a on the diagonal of the joint-space mass
matrix, so it never moves a rigid-body (suspension) motion and it acts on a low mode only through
that mode's relative rotation at the joint.

First order: armature a on dof j lowers mode i's frequency by a phi_ij^2 / 2 (phi mass-normalised).
The rule is greedy on that sensitivity: while the stiffest mode is above the cap, add armature on
the elastic dof where that mode moves most relative to the most any mode below ``keep_below_hz``
moves there, enough to lower the stiffest mode alone by about 2 %. It only adds inertia, never
stiffness, so every frequency falls; the shift of the modes below ``keep_below_hz`` is the price,
reported by the benchmark (``rig.analysis.step_benchmark``) and kept to Euler's own
discretisation error.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

RIGID_BODY_LIMIT_HZ = 1e-6
STEP_FRACTION = 0.04  # each addition lowers the stiffest mode's w^2 by about 4 % (its frequency by 2 %)


class MassScalingError(RuntimeError):
    pass


def selective_armature(M: np.ndarray, K: np.ndarray, dofs, max_hz: float, keep_below_hz: float = 60.0,
                       max_additions: int = 5000) -> np.ndarray:
    """Armature (nv,) in kg m^2 (or kg on a slide) on ``dofs`` that brings every mode under ``max_hz``.

    ``M``, ``K`` (nv, nv): the joint-space mass and stiffness matrices at the equilibrium;
    ``dofs``: indices of the dofs that may carry armature (the structure's elastic joints);
    ``max_hz``: the cap on the stiffest mode (Hz); modes below ``keep_below_hz`` (Hz) are the ones
    to keep. Raises MassScalingError when the cap cannot be reached on ``dofs``.
    """
    dofs = np.asarray(list(dofs), dtype=int)
    if max_hz <= keep_below_hz:
        raise MassScalingError(f"mass-scaling cap {max_hz:g} Hz must lie above the kept band ({keep_below_hz:g} Hz)")
    w2, phi = scipy.linalg.eigh(K, M)
    f = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    low = phi[:, (f > RIGID_BODY_LIMIT_HZ) & (f < keep_below_hz)]
    exposure = np.max(low[dofs] ** 2, axis=1) + 1e-30  # how much the kept modes feel armature on each dof
    armature = np.zeros(M.shape[0])
    for _ in range(max_additions):
        w2, phi = scipy.linalg.eigh(K, M + np.diag(armature), subset_by_index=[M.shape[0] - 1, M.shape[0] - 1])
        if np.sqrt(max(w2[0], 0.0)) / (2 * np.pi) <= max_hz:
            return armature
        v = phi[dofs, 0]
        j = int(np.argmax(v ** 2 / exposure))
        armature[dofs[j]] += STEP_FRACTION / v[j] ** 2
    raise MassScalingError(f"the stiffest mode stays above {max_hz:g} Hz after {max_additions} armature additions")
