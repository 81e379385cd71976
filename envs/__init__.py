"""Gymnasium environments of robust-control benchmark arms; importing this module registers them.

Ids: ``robustarms/UArmII-{AAA,AAP,APA,PAA,APP,PAP,PPA}-v1`` and ``robustarms/SCARA-v1`` (``ENV_IDS``,
the newest), and their ``-v0`` forms (``V0_IDS``; what each version changed is in the classes'
Version History and ``VERSIONS``). Each domain module (:mod:`.uarm2`, :mod:`.scara`) declares and
registers its own.
"""

from __future__ import annotations

import robustarms.environment as _environment

_environment.require_core()  # a Python without them: the message naming it, not a bare "No module named"
_environment.import_mujoco()  # a MUJOCO_GL it accepts, before the domains import MuJoCo

from . import scara, uarm2  # noqa: E402
from .arm_env import LATEST, VERSIONS, ArmEnv, ObsLayout  # noqa: E402
from .disturbances import Disturbance, PaperDisturbance, RandomDisturbance, make_disturbance  # noqa: E402
from .nominal import NominalModel  # noqa: E402
from .params import SCARA, UARM2, ArmParams, Robot  # noqa: E402
from .plans import Phase, quintic, quintic_profile, validate_plan  # noqa: E402
from .scara import EPISODE_SECONDS, SCARAEnv  # noqa: E402
from .task import PlanTable, Task, joint_vector, load_range  # noqa: E402
from .uarm2 import CONFIGS, UArmIIEnv, paper_plan  # noqa: E402

UARM_IDS = uarm2.LATEST_IDS
SCARA_ID = scara.ID
ENV_IDS = UARM_IDS + (SCARA_ID,)  # the newest version of every environment: what the leaderboard runs
IDS_BY_VERSION = {v: uarm2.IDS[v] + (scara.IDS[v],) for v in VERSIONS}
V0_IDS = IDS_BY_VERSION[0]
ALL_IDS = tuple(i for v in sorted(VERSIONS, reverse=True) for i in IDS_BY_VERSION[v])

uarm2.register_ids()
scara.register_ids()


def check_id(env_id) -> str:
    """``env_id`` if it is a robustarms id (any version), else ``ValueError`` naming the valid ones."""
    if env_id not in ALL_IDS:
        older = sorted(set(ALL_IDS) - set(ENV_IDS))
        raise ValueError(f"unknown environment {env_id!r}; valid: {', '.join(ENV_IDS)} (the newest), "
                         f"or the older {', '.join(older)}")
    return env_id

__all__ = ["check_id", "ENV_IDS", "ALL_IDS", "V0_IDS", "IDS_BY_VERSION", "VERSIONS", "LATEST", "UARM_IDS", "SCARA_ID",
           "ArmEnv", "ObsLayout", "UArmIIEnv", "SCARAEnv", "NominalModel", "ArmParams", "Robot", "UARM2", "SCARA",
           "Phase", "paper_plan", "validate_plan", "quintic", "quintic_profile", "CONFIGS", "EPISODE_SECONDS",
           "PlanTable", "Task", "joint_vector", "load_range", "Disturbance", "PaperDisturbance", "RandomDisturbance",
           "make_disturbance"]
