"""The serial work of a campaign and a Monte Carlo as tasks: the design model, each controller's
design, the Monte Carlo's uncertainty survey and each controller's margin sweep. On a cluster
they go to the workers ahead of the runs (``PRIORITY``), so the client only submits and stores;
in one process they run here, in the same order as before. The functions are the workers' side:
module-level, importable, and their results do not depend on the process (tested: the
controllers and the Monte Carlo's tables of one worker and of a cluster are identical)."""

from __future__ import annotations

import time

PRIORITY = 1_000_000  # above every run's (runs.py's priorities are <= 0): a worker takes these first


def design_model(source: str, identified, parameters, configurations) -> tuple[object, object, float]:
    """(design model, the rig's full model of the nominal configuration, seconds it took)."""
    from rig.controllers.sources import design_models

    t = time.perf_counter()
    model, full, _ = design_models(source, identified, parameters, configurations)
    return model, full, time.perf_counter() - t


def design(name: str, built: tuple) -> tuple[dict, dict, float]:
    """({name: Design} or {}, {name: cause} or {}, seconds) of the suite's ``name`` on ``built``
    (``design_model``'s result)."""
    from rig.controllers import suite

    t = time.perf_counter()
    made, causes = suite.design_all([name], built[0])
    return made, causes, time.perf_counter() - t


def uncertainty(parameters, configurations) -> tuple[dict, object]:
    """(U of the rig-model family, the nominal article's full model) from the survey of the
    thesis's configurations (``rig.analysis.mode_uncertainty``)."""
    from rig.analysis import modal_model, mode_uncertainty

    surveyed = mode_uncertainty.survey(parameters, configurations)
    U = mode_uncertainty.rig_U(surveyed, mode_uncertainty.max_hz(parameters))
    return U, modal_model.rig_model(surveyed[0].article, surveyed[0].modes)


def margins(name: str, design, surveyed: tuple) -> tuple[float, float, list[str]]:
    """(delta_min, delta_max, mode names): the modal-delta interval in which the robustness
    analysis predicts ``design``'s loop stable (the rig rows of ``ironbird robustness``: the
    sampled-loop sweep on ``uncertainty``'s full model and U)."""
    from rig.analysis import sampled_robustness

    U, full = surveyed
    mg = sampled_robustness.sampled_sweep(full, design.discrete(), U, performance=False)
    return -mg.rs_minus.delta, mg.rs_plus.delta, list(design.model.names)
