"""Where the bundled scenes are: the source tree's ``scenes/`` folder when running from a
checkout or an editable install, the copy shipped as package data otherwise."""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def scenes_root() -> Path:
    """The folder holding ``paper/``, ``examples/`` and ``bench/``."""
    checkout = Path(__file__).resolve().parent.parent / "scenes"
    if (checkout / "paper").is_dir():
        return checkout
    return Path(str(resources.files("movplan") / "scenes"))
