"""failcast: failure prediction from pseudo acoustic emission of DEM rock samples."""

from pathlib import Path

__version__ = "0.2.0"

# the checkout: engine sources, deck templates, config and schema live beside src/
REPO_ROOT = Path(__file__).resolve().parents[2]
