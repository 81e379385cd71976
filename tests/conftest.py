import os

# Offscreen rendering without a screen: must be chosen before mujoco is imported.
os.environ.setdefault("MUJOCO_GL", "egl")
