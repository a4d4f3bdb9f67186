"""Argument helpers shared by the experiment scripts."""

from __future__ import annotations

import argparse
from pathlib import Path

from rig.model.reference import CONFIG_IDS


def config_list(text: str) -> list[int]:
    """'all', 'N' or 'N,M,...' -> configuration ids, refused with a clear message otherwise."""
    if text == "all":
        return list(CONFIG_IDS)
    out = []
    for part in text.split(","):
        try:
            cid = int(part)
        except ValueError:
            raise argparse.ArgumentTypeError(f"--config {text!r}: {part!r} is not a configuration number (0-6 or 'all')") from None
        if cid not in CONFIG_IDS:
            raise argparse.ArgumentTypeError(f"--config {text!r}: unknown configuration {cid} (expected 0-6 or 'all')")
        out.append(cid)
    return out


def positive_int(text: str) -> int:
    """A whole number >= 1 (counts of samples, jobs, workers), refused with a clear message otherwise."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{n} is too small: at least 1")
    return n


def controller_list(text: str) -> list[str]:
    """'all' or a comma list of the suite's controllers."""
    from rig.controllers import suite

    names = list(suite.NAMES) if text == "all" else [t.strip() for t in text.split(",") if t.strip()]
    for n in names:
        if n not in suite.NAMES:
            raise argparse.ArgumentTypeError(f"--controllers {text!r}: unknown controller {n!r} (expected {', '.join(suite.NAMES)} or 'all')")
    return names


def loop_list(text: str) -> list[str]:
    """'all', 'none', suite names and/or .npz files (the files are checked when they are loaded)."""
    from rig.controllers import suite

    if text == "none":
        return []
    items = list(suite.NAMES) if text == "all" else [t.strip() for t in text.split(",") if t.strip()]
    for n in items:
        if n not in suite.NAMES and not n.endswith(".npz"):
            raise argparse.ArgumentTypeError(f"--controllers {text!r}: {n!r} is neither a controller of the suite "
                                             f"({', '.join(suite.NAMES)}) nor an .npz file")
    if len(set(items)) != len(items):
        raise argparse.ArgumentTypeError(f"--controllers {text!r}: give each controller once")
    return items


def signal_list(text: str) -> list[str]:
    """'all' or a comma list of the campaign's test signals, each once."""
    from rig.campaign.runs import SIGNALS

    names = list(SIGNALS) if text == "all" else [t.strip() for t in text.split(",") if t.strip()]
    for n in names:
        if n not in SIGNALS:
            raise argparse.ArgumentTypeError(f"--signals {text!r}: unknown signal {n!r} (expected {', '.join(SIGNALS)} or 'all')")
    if len(set(names)) != len(names) or not names:
        raise argparse.ArgumentTypeError(f"--signals {text!r}: give each signal once")
    return names


def add_model_arguments(p: argparse.ArgumentParser) -> None:
    """--model-source, --identified, --parameters, --configurations: the design model's inputs."""
    from rig.analysis.modal_model import SOURCES
    from rig.paths import DEFAULT_CONFIGURATIONS, DEFAULT_PARAMETERS

    p.add_argument("--model-source", choices=SOURCES, default="fe-thesis", help="design model (default fe-thesis, as the thesis did)")
    p.add_argument("--identified", type=Path, default=None, help="folder of an `ironbird identify` run (for --model-source identified)")
    p.add_argument("--parameters", type=Path, default=DEFAULT_PARAMETERS)
    p.add_argument("--configurations", type=Path, default=DEFAULT_CONFIGURATIONS)


def add_loop_arguments(p: argparse.ArgumentParser, controllers=loop_list) -> None:
    """The loops of a campaign and where they run: --controllers (parsed by ``controllers``), --workers/--scheduler, seeds, model."""
    p.add_argument("--controllers", type=controllers, default=None, help="'all' (default), suite names and/or .npz files; 'none' for open loop only")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: the machine's cores; 1: in this process)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address (tcp://host:port) instead of local workers")
    p.add_argument("--seed", type=int, default=0, help="base seed (default 0); each run's seed derives from it and its specification")
    p.add_argument("--hardware-seed", type=int, default=0, help="which actuator units the rig has (default 0)")
    add_model_arguments(p)  # of the suite's controllers
