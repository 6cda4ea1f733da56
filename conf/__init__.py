"""The Hydra config groups, shipped inside the package as ``quadnn.conf`` (``conf/`` of the checkout)."""

from pathlib import Path

CONF_DIR = Path(__file__).resolve().parent
