"""Which optional extra a command needs, checked before any work.

The core install (``pip install -e .``) runs ``compare``, ``eval``, ``leaderboard`` and ``bench`` with the
analytic laws. The rest needs an extra of ``pyproject.toml``:

=================================================  ===============  ================================
what                                               extra            modules
=================================================  ===============  ================================
``train``, ``sweep``, loading an agent (.zip)      ``rl``           stable_baselines3, torch
``--backend ray``                                  ``distributed``  ray
``compare --video``, ``eval --video``              ``video``        imageio_ffmpeg (ships ffmpeg)
=================================================  ===============  ================================
"""

from __future__ import annotations

import importlib.util

EXTRAS = {"rl": ("stable_baselines3", "torch"), "distributed": ("ray",), "video": ("imageio_ffmpeg",)}


def missing(extra: str) -> list[str]:
    """The modules of ``extra`` that cannot be imported here (found, not imported: nothing heavy loads)."""
    return [m for m in EXTRAS[extra] if importlib.util.find_spec(m) is None]


def require(extra: str, what: str) -> None:
    """Refuse ``what`` with the install line to type, where a module of ``extra`` is missing."""
    if extra not in EXTRAS:
        raise KeyError(f"unknown extra {extra!r}; known: {', '.join(EXTRAS)}")
    absent = missing(extra)
    if absent:
        raise ValueError(f"{what} needs the {extra} extra ({', '.join(absent)} not installed): "
                         f"pip install 'robustarms[{extra}]' (from a checkout: pip install -e '.[{extra}]')")
