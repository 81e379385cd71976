"""Where a result came from: the package version, the machine, the time."""

from __future__ import annotations

import datetime as _dt
import os
import platform
from importlib import metadata


def version() -> str:
    try:
        return metadata.version("robustarms")
    except metadata.PackageNotFoundError:
        return "unknown"


def machine() -> dict:
    import gymnasium as gym
    import mujoco
    import numpy as np

    return {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
            "cpus": os.cpu_count(), "python": platform.python_version(), "mujoco": mujoco.__version__,
            "numpy": np.__version__, "gymnasium": gym.__version__}


def utc_now() -> str:
    """ISO 8601 time in UTC to the second, as the results' ``created_at``."""
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
