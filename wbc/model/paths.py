"""Where the project's robot files live.

``models/`` sits at the repository root beside ``wbc/`` (an editable install, ``pip install -e .``,
uses it in place). ``WBC_MODELS_DIR`` overrides the location.
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["models_dir"]


def models_dir() -> Path:
    """Directory holding one folder per robot (``exo12/``, ...)."""
    env = os.environ.get("WBC_MODELS_DIR")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[2] / "models"
