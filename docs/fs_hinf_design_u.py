"""FS-Hinf on the thesis's U (table modes) and on the robust margin's (suspension modes too), on the model.

    OMP_NUM_THREADS=1 python docs/fs_hinf_design_u.py

The figures of README, Active flutter suppression, "The two cells left": at each speed the law
designed on configuration 0 with each U, its least admissible gamma (x 1.2, the central
controller's), and the growth rate (1/s) and frequency (Hz) of the least damped pole of the rig's
sampled loop on configuration 3's own model and on configuration 0's.
"""

from rig.aero import suppression as S
from rig.analysis.lft import measured_U

rho, model = S.configuration_models()
nominal, cfg3 = model(0), model(3)
for name, U in (("thesis U (table modes)", measured_U()), ("margin U (twin: + suspension)", S.design_U())):
    for V in (30.0, 31.24, 33.0, 35.7):
        law, gamma = S.hinf(nominal, V, rho, U)
        g3, f3 = S.growth(S.closed_loop_poles(cfg3, V, rho, law))
        g0, _ = S.growth(S.closed_loop_poles(nominal, V, rho, law))
        print(f"{name:30s} {V:6.2f} m/s  gamma {gamma:8.3g}  cfg 3: {g3:+.4f} 1/s at {f3:.3f} Hz  cfg 0: {g0:+.4f} 1/s")
