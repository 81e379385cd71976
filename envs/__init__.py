"""Gymnasium environments of robust-control benchmark arms; importing this module registers them.

Ids: ``robustarms/UArmII-{AAA,AAP,APA,PAA,APP,PAP,PPA}-v0`` and ``robustarms/SCARA-v0``.
"""

from __future__ import annotations

import math

from gymnasium.envs.registration import register, registry

from .arm_env import ArmEnv, ObsLayout
from .disturbances import Disturbance, PaperDisturbance, RandomDisturbance, make_disturbance
from .nominal import NominalModel
from .params import SCARA, UARM2, ArmParams, Robot
from .plans import CONFIGS, Phase, paper_plan, quintic, validate_plan
from .scara import EPISODE_SECONDS, SCARAEnv
from .uarm2 import UArmIIEnv

UARM_IDS = tuple(f"robustarms/UArmII-{c}-v0" for c in CONFIGS)
SCARA_ID = "robustarms/SCARA-v0"
ENV_IDS = UARM_IDS + (SCARA_ID,)

_UARM_DT, _UARM_HOLD = 0.005, 1.0


def _register() -> None:
    for config, env_id in zip(CONFIGS, UARM_IDS, strict=True):
        if env_id in registry:
            continue
        plan_time = sum(p.duration for p in paper_plan(config))
        register(id=env_id, entry_point="robustarms.envs.uarm2:UArmIIEnv", kwargs={"config": config},
                 max_episode_steps=int(math.ceil((plan_time + _UARM_HOLD) / _UARM_DT - 1e-9)))
    if SCARA_ID not in registry:
        register(id=SCARA_ID, entry_point="robustarms.envs.scara:SCARAEnv",
                 max_episode_steps=int(round(EPISODE_SECONDS / 0.010)))


_register()

__all__ = ["ENV_IDS", "UARM_IDS", "SCARA_ID", "ArmEnv", "ObsLayout", "UArmIIEnv", "SCARAEnv", "NominalModel",
           "ArmParams", "Robot", "UARM2", "SCARA", "Phase", "paper_plan", "validate_plan", "quintic", "CONFIGS",
           "Disturbance", "PaperDisturbance", "RandomDisturbance", "make_disturbance"]
