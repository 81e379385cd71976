"""The process environment around the package, settled before its subpackages import MuJoCo and numba.

- **numba's cache.** The compiled kernels are cached (``cache=True``) in ``__pycache__`` beside their
  source, or else in the user's cache folder. Where neither can be written (a read-only install and no
  writable HOME) numba refuses to compile at all ("cannot cache function"), so every command failed,
  ``--help`` included. Each kernel module calls :func:`settle_numba_cache` with its own folder before it
  compiles, which then points ``NUMBA_CACHE_DIR`` at a folder under the temporary directory, with a
  warning; a ``NUMBA_CACHE_DIR`` the user set is kept.
- **MUJOCO_GL.** MuJoCo reads it when it is imported and raises on a value it does not know, so a typo
  broke every command, even where nothing renders. :func:`import_mujoco` imports it with rendering
  disabled in that case; the value is checked where something renders (:func:`check_rendering`).
- **A Python without the core dependencies** (robustarms run from its source folder, or under a Python other
  than the one it was installed into). :func:`missing_core` finds which are absent without importing any;
  ``import robustarms`` then registers no environment, so that the front door's ``--help`` still works (it needs
  only the standard library), and :func:`require_core` refuses everything else with a message naming the Python
  (``gym.make`` of an id too, where Gymnasium itself imports: :func:`register_refusals`).
"""

from __future__ import annotations

import importlib.util
import os
import sys
import tempfile
import warnings

# The modules of pyproject.toml's core dependencies (tests/test_reliability.py keeps the two lists equal)
CORE_MODULES = ("gymnasium", "mujoco", "numpy", "scipy", "matplotlib", "tqdm", "yaml", "imageio", "numba")

# Every id envs/uarm2.py and envs/scara.py register, all versions (``robustarms.envs.ALL_IDS``; not ``envs.ENV_IDS``,
# the newest only; tests/test_reliability.py keeps them equal), named with the standard library only: a Python with
# Gymnasium but without another core dependency registers them as refusals (:func:`register_refusals`), so gym.make
# says what is missing, not Gymnasium's "Namespace robustarms not found".
REGISTERED_IDS = tuple(f"robustarms/UArmII-{c}-v{v}" for v in (0, 1) for c in ("AAA", "AAP", "APA", "PAA", "APP", "PAP", "PPA")
                ) + ("robustarms/SCARA-v0", "robustarms/SCARA-v1")

# MUJOCO_GL values Gymnasium's MuJoCo renderer accepts (it reads the variable at render time)
GL_BACKENDS = ("egl", "osmesa", "glfw")


def can_create_in(folder: str) -> bool:
    """Whether a file can be made in ``folder`` or, where it does not exist yet, in its nearest existing
    parent (tried, not inferred from permissions: root passes ``os.access`` on read-only mounts and /proc)."""
    probe = folder
    while not os.path.exists(probe):
        probe = os.path.dirname(probe) or "."
    if not os.path.isdir(probe):
        return False
    try:
        with tempfile.NamedTemporaryFile(dir=probe, prefix=".robustarms-probe-"):
            return True
    except OSError:
        return False


def numba_cache_dir(source_dir: str, environ=os.environ) -> str | None:
    """The ``NUMBA_CACHE_DIR`` to set for kernels in ``source_dir``, or None where numba can cache as it
    is (the variable is set, the folder's ``__pycache__`` or the user's cache folder can be written)."""
    if environ.get("NUMBA_CACHE_DIR"):
        return None
    user = os.path.join(environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "numba")
    if can_create_in(os.path.join(source_dir, "__pycache__")) or can_create_in(user):
        return None
    return os.path.join(tempfile.gettempdir(), f"robustarms-numba-cache-{os.getuid() if hasattr(os, 'getuid') else 0}")


def settle_numba_cache(source_dir: str) -> None:
    """Called by a kernel module (with its own folder) before it compiles with ``cache=True``."""
    folder = numba_cache_dir(source_dir)
    if folder is None:
        return
    warnings.warn(f"numba cannot write its cache beside robustarms' kernels ({source_dir}) or in the user's cache "
                  f"folder; caching them in {folder} (set NUMBA_CACHE_DIR to choose)", stacklevel=2)
    os.environ["NUMBA_CACHE_DIR"] = folder
    if "numba" in sys.modules:  # its configuration was read when it was imported; the cache locator reads this
        sys.modules["numba"].config.CACHE_DIR = folder


def import_mujoco():
    """``import mujoco``, with rendering disabled for the import where MUJOCO_GL holds a value MuJoCo
    rejects (restored after it, so :func:`check_rendering` reports it where it matters)."""
    if "mujoco" in sys.modules and sys.modules["mujoco"] is not None:
        return sys.modules["mujoco"]
    value = os.environ.get("MUJOCO_GL")
    if value is None or value.lower().strip() in GL_BACKENDS + ("", "glx", "disable", "disabled", "off"):
        return _mujoco_or_say_where()
    os.environ["MUJOCO_GL"] = "disable"
    try:
        return _mujoco_or_say_where()
    finally:
        os.environ["MUJOCO_GL"] = value


def missing_core() -> list[str]:
    """The core dependencies' modules this Python cannot import (found, not imported: nothing heavy loads)."""
    return [m for m in CORE_MODULES if importlib.util.find_spec(m) is None]


def not_installed(what: str, name: str | None = None) -> ModuleNotFoundError:
    """The error for a Python that lacks ``what`` (core dependencies of robustarms), naming that Python and
    the install line for it."""
    # not told apart by package metadata: a source folder's robustarms.egg-info reads as an install
    return ModuleNotFoundError(
        f"robustarms needs {what}, which this Python ({sys.executable}) lacks: robustarms' dependencies were "
        f"not installed into it (robustarms was installed into another environment, installed with --no-deps, or "
        f"is imported from a source folder on the path). Activate the environment robustarms was installed into, "
        f"or install it here with its dependencies: `{sys.executable} -m pip install -e .` from the project folder",
        name=name)


def require_core() -> None:
    """Refuse, with :func:`not_installed`'s message, a Python that lacks a core dependency."""
    missing = missing_core()
    if missing:
        which = f"the core dependenc{'y' if len(missing) == 1 else 'ies'} {', '.join(missing)}"
        raise not_installed(which, missing[0])


def register_refusals() -> None:
    """In a Python that lacks a core dependency but imports Gymnasium: register every id with an entry point that
    refuses with :func:`require_core`'s message (where Gymnasium itself cannot be imported, nothing is registered)."""
    try:
        from gymnasium.envs.registration import register, registry
    except ImportError:  # gymnasium is absent, or one of its own dependencies (numpy) is
        return
    for env_id in REGISTERED_IDS:
        if env_id not in registry:
            register(id=env_id, entry_point="robustarms.environment:refuse_make")


def refuse_make(**kwargs):
    """The entry point of :func:`register_refusals`' ids: says which core dependency this Python lacks."""
    require_core()
    raise RuntimeError("robustarms registered its ids as refusals when a core dependency was missing; it is "
                       "importable now: start a new Python")  # only if one was installed into this running Python


def _mujoco_or_say_where():
    """A Python without MuJoCo is one the package's dependencies were not installed into (mujoco is a core
    dependency): seen (2026-12-21) as a bare "No module named 'mujoco'" where robustarms ran under a Python
    other than the environment it was installed into, or from the source folder alone. Say which Python it
    was and how to install robustarms into it with its dependencies."""
    try:
        import mujoco
    except ModuleNotFoundError as e:
        if e.name != "mujoco":
            raise
        raise not_installed("MuJoCo (a core dependency, mujoco>=4.0,<5)", "mujoco") from None
    return mujoco


def check_rendering(render_mode: str | None) -> None:
    """Refuse, before any work, a render mode this process cannot serve: an unknown MUJOCO_GL, or
    ``human`` (a window) with no display to open it on."""
    if render_mode is None:
        return
    gl = os.environ.get("MUJOCO_GL")
    if gl is not None and gl.lower() not in GL_BACKENDS:
        raise ValueError(f"render_mode={render_mode!r}: MUJOCO_GL={gl!r} is not one of {', '.join(GL_BACKENDS)} "
                         f"(egl or osmesa render offscreen)")
    if render_mode == "human":
        if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            raise ValueError("render_mode='human' opens a window, and there is no display (DISPLAY is not set); "
                             "use render_mode='rgb_array' with MUJOCO_GL=egl to render offscreen")
        if gl is not None and gl.lower() in ("egl", "osmesa"):
            raise ValueError(f"render_mode='human' opens a window, which MUJOCO_GL={gl!r} (offscreen) cannot; "
                             f"unset MUJOCO_GL or set it to glfw")
