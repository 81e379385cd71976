"""robustarms: Gymnasium environments of underactuated robot arms, their robust controllers, RL
agents and an evaluation harness. Importing it registers the environment ids.

In a Python that lacks a core dependency (see :mod:`robustarms.environment`) it registers no environment, so that
``robustarms --help`` still works there; importing a subpackage, or ``gym.make`` of an id, then says what is
missing and where.

The subpackages live in the repository's top-level folders: ``robustarms.envs`` (envs/),
``robustarms.baselines`` (baselines/), ``robustarms.eval`` (eval/), ``robustarms.train`` (train/).
"""

import os as _os
from pkgutil import extend_path

# Run from a source checkout with a non-editable install, this folder shadows the installed package:
# find the subpackages wherever else a `robustarms` folder is on the path.
__path__ = extend_path(__path__, __name__)
# Run from a source checkout with nothing installed (only its folder on the path), the subpackages are the
# checkout's top-level folders (pyproject's package-dir): looked for there last, after any installed copy.
_root = _os.path.dirname(_os.path.dirname(_os.path.abspath(__file__)))
if _os.path.isfile(_os.path.join(_root, "pyproject.toml")) and _os.path.isfile(_os.path.join(_root, "envs", "__init__.py")):
    __path__.append(_root)

from importlib import metadata as _metadata  # noqa: E402

from robustarms import environment as _environment  # noqa: E402

if not _environment.missing_core():
    # before any subpackage imports MuJoCo: a MUJOCO_GL it accepts (numba's cache is settled by each kernel module)
    _environment.import_mujoco()
    import robustarms.envs  # noqa: F401  (registers the ids)
else:
    _environment.register_refusals()  # gym.make then says what is missing (where Gymnasium itself imports)

try:
    __version__ = _metadata.version("robustarms")
except _metadata.PackageNotFoundError:  # pragma: no cover - not installed
    __version__ = "unknown"
