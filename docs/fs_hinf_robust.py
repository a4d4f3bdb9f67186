"""FS-Hinf (robust on the frequency family) on the model, against FS-Hinf-nominal.

    OMP_NUM_THREADS=1 python docs/fs_hinf_robust.py [V1,V2,...] [FS-Hinf|FS-Hinf-set]

(the second argument: the robust law of the rows, default FS-Hinf; its "family max" is then over
the law's whole design set.)

The figures of README, Active flutter suppression, "FS-Hinf, robust over the family": at each
speed (m/s) each law designed on configuration 0 (FS-Hinf by the worst-case iteration, its members tried),
its gamma (1.2x the least), the largest growth rate (1/s) of the rig's sampled loop over the
family delta in [0, 1] and on each configuration's own model; for FS-Hinf the real-parameter
margin k (the loop stable for delta in [0.5 - 0.5 k, 0.5 + 0.5 k], scanned in steps of 0.1 up to
k = 4: the structured singular value of the family centred at 0.5 is 1 / k) and the complex
small-gain figure of its delta channel on that centred family (the H-infinity norm of the
closed loop seen by the twelve delta channels, its largest diagonal entry's mode, and the closed
loop's spectral radius at that entry's peak: a lower bound on the complex structured singular value
of the repeated delta that no D-scale lowers).
"""

import sys

import numpy as np
from slycot import ab13dd

from rig.aero import robust_suppression as R, suppression as S
from rig.model import configurations as cf, params as pm

speeds = [float(v) for v in sys.argv[1].split(",")] if len(sys.argv) > 1 else [30.0, 31.24, 33.0, 35.7, 40.0, 44.0]
rho, model = S.configuration_models()
nominal = model(0)
configs = {c: nominal if c == 0 else model(c) for c in range(7)}
U = S.design_U()
LAW = sys.argv[2] if len(sys.argv) > 2 else "FS-Hinf"
robust = R.design_set(pm.load(), cf.load_all(pm.load()), nominal, U, LAW)


def hinf_norm(A, B, C):
    n = A.shape[0]
    return ab13dd("D", "I", "N", "Z", n, B.shape[1], C.shape[0], A, np.eye(n), B, C, np.zeros((C.shape[0], B.shape[1])))


def delta_peak(law, V):
    """(the norm, (the largest diagonal peak, its mode, Hz), the spectral radius there) of the delta channels
    about delta = 0.5, radius 0.5."""
    em = R.member(nominal, U, 0.5)
    p = S.sampled_plant(em, V, rho)
    Bd, Cd = S.delta_channel(em, V, rho, U, p.A.shape[0])
    nk = law.A.shape[0]
    A = np.block([[p.A + p.B @ law.D @ p.C, p.B @ law.C], [law.B @ p.C, law.A]])
    B, C = np.vstack([0.5 * Bd, np.zeros((nk, Bd.shape[1]))]), np.hstack([Cd, np.zeros((Cd.shape[0], nk))])
    names = [n for n in U if n in em.tm.basis.names]
    diag = [(hinf_norm(A, B[:, [i]], C[[i]]), n) for i, n in enumerate(names)]
    (g, f), name = max(diag, key=lambda t: t[0][0])
    M = C @ np.linalg.solve(np.exp(1j * f) * np.eye(A.shape[0]) - A, B)
    return hinf_norm(A, B, C)[0], (g, name, f / S.DT / (2 * np.pi)), float(np.max(np.abs(np.linalg.eigvals(M))))


def margin(law, V, k_max=4.0):
    for k in np.arange(1.0, k_max + 1e-9, 0.1):
        if max(R.family_growth(nominal, V, rho, law, U, [0.5 - 0.5 * k, 0.5 + 0.5 * k])) >= 0:
            return f"{k:.1f}"
    return f"> {k_max:g}"


for V in speeds:
    for name in (LAW, "FS-Hinf-nominal"):
        try:
            if name == LAW:
                law, d = R.hinf_worst_case(nominal, V, rho, robust, name=LAW)
                gamma, fam, extra = d.gamma, np.array(list(d.growth.values())), f"  designed on {' then '.join(d.tried)}"
            else:
                law, gamma = S.hinf(nominal, V, rho, U)
                fam, extra = R.family_growth(nominal, V, rho, law, U), ""
        except S.DesignLimitError as e:
            print(f"{V:6.2f} m/s {name:16s} {e}")
            continue
        cfg = " ".join(f"{S.growth(S.closed_loop_poles(em, V, rho, law))[0]:+.4f}" for em in configs.values())
        print(f"{V:6.2f} m/s {name:16s} gamma {gamma:8.3g}{extra}  family max {np.max(fam):+.4f} 1/s  configs 0-6: {cfg}")
        if name == LAW:
            norm, (g, mode, f), rho_M = delta_peak(law, V)
            print(f"{'':11s} real margin k {margin(law, V)}  delta channels' peak {norm:.3g} (largest diagonal {g:.3g}: "
                  f"{mode} at {f:.2f} Hz, spectral radius there {rho_M:.3g})")
