"""Where the project's own files live (nothing outside the project is read).

The models (``models/ironbird``, ``models/calibration_stand``) are found, in this order:

1. ``$IRONBIRD_MODELS``, a folder holding ``ironbird/`` and ``calibration_stand/`` (a user's own
   copy of the models, to calibrate or edit without touching the installed ones);
2. the source checkout's ``models/`` beside ``rig/`` (a clone, or ``pip install -e .``);
3. ``<prefix>/share/ironbird-rig/models``, where ``pip install .`` puts them (``[tool.setuptools.
   data-files]`` in pyproject.toml), ``<prefix>`` being the environment's ``sys.prefix``.

The thesis's reference data and the committed survey table ship inside the package (``rig/data``).
"""

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
INSTALLED_MODELS = Path(sys.prefix) / "share" / "ironbird-rig" / "models"


def models_root() -> Path:
    """The folder holding the models, by the lookup above (the installed one when none exists)."""
    env = os.environ.get("IRONBIRD_MODELS")
    if env:
        return Path(env).expanduser().resolve()
    for candidate in (ROOT / "models", INSTALLED_MODELS):
        if (candidate / "ironbird" / "parameters.toml").is_file():
            return candidate
    return INSTALLED_MODELS


MODELS = models_root()
MODEL_DIR = MODELS / "ironbird"
ASSET_DIR = MODEL_DIR / "assets"
DEFAULT_PARAMETERS = MODEL_DIR / "parameters.toml"
DEFAULT_CONFIGURATIONS = MODEL_DIR / "configurations.toml"
REFERENCE_JSON = Path(__file__).resolve().parent / "data" / "reference.json"
SURVEY_TABLE = Path(__file__).resolve().parent / "data" / "modal_survey_reference.csv"
