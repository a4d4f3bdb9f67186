"""Where the project's own files live (nothing outside the repository is read)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MODEL_DIR = ROOT / "models" / "ironbird"
ASSET_DIR = MODEL_DIR / "assets"
DEFAULT_PARAMETERS = MODEL_DIR / "parameters.toml"
DEFAULT_CONFIGURATIONS = MODEL_DIR / "configurations.toml"
REFERENCE_JSON = Path(__file__).resolve().parent / "data" / "reference.json"
SURVEY_TABLE = Path(__file__).resolve().parent / "data" / "modal_survey_reference.csv"
