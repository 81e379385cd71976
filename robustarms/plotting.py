"""matplotlib for every figure the package writes: files only (the Agg backend), so that no display is
needed; imported when a figure is drawn, never at start-up."""

from __future__ import annotations


def pyplot():
    """``matplotlib.pyplot`` on the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")  # files only; no display needed
    import matplotlib.pyplot as plt

    return plt
