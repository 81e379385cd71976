"""Every bad input refused before any work, with a message naming what was wrong (one table).

Each case is ``(kind, input, message)``: ``message`` is a regular expression the ``ValueError`` (or,
for ``cli``, the one-line error on stderr with exit code 2) must match. Kinds: env keywords, reset
options, actions (single and batched), policies and their predict, hyperparameter files, sweep files,
CLI flags, leaderboard CSVs. No case may leave a run folder or an output behind.
"""

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import robustarms  # noqa: F401
from robustarms.cli import main

A, P, S = "robustarms/UArmII-AAA-v1", "robustarms/UArmII-PAP-v1", "robustarms/SCARA-v1"
NAN, INF = float("nan"), float("inf")
LB = (__import__("pathlib").Path(__file__).resolve().parents[1] / "leaderboard.csv").read_bytes()
FIRST_CREATED = LB.splitlines()[1].split(b",")[LB.splitlines()[0].split(b",").index(b"created_at")]  # the first row's
LB_LINE, LB_ROW = next((i, line) for i, line in enumerate(LB.splitlines(), 1) if b",lin-brandt,analytic," in line)
LB_KEY = b",".join(LB_ROW.split(b",")[:5]) + b","  # env_id,policy,kind,episodes,seed, of that row
_with = lambda episodes, seed: b",".join(LB_ROW.split(b",")[:3] + [episodes, seed]) + b","  # noqa: E731
VALID_KW = r"valid: config, disturbance"

ENV = [  # (id, keywords)
    ((A, {"lod": 0.5}), r"unknown keyword argument 'lod' for UArmIIEnv; " + VALID_KW),
    ((A, {"": 1}), r"unknown keyword argument '' for UArmIIEnv"),
    ((A, {"duration": 3}), r"unknown keyword argument 'duration' for UArmIIEnv"),
    ((A, {"damping": 0.1}), r"unknown keyword argument 'damping'"),
    ((A, {"lod": 1, "lad": 2}), r"unknown keyword arguments 'lad', 'lod'"),
    ((S, {"config": "AAA"}), r"unknown keyword argument 'config' for SCARAEnv"),
    ((S, {"reference": 3}), r"reference must be one of measured, rest, found 3"),
    ((A, {"friction_scale": ""}), r"friction_scale: expected finite non-negative numbers \(a scalar or 3 values\), found ''"),
    ((A, {"config": "PAP"}), r"config='PAP' contradicts the id, whose configuration is AAA; make robustarms/UArmII-PAP-v1"),
    ((A, {"config": "XYZ"}), r"AAA, AAP, APA, PAA, APP, PAP, PPA"),
    ((A, {"max_speed": 0}), r"max_speed must be a finite number > 0 and <= [^,]+, found 0"),
    ((A, {"max_speed": -1}), r"max_speed must be a finite number > 0 and <= [^,]+, found -1"),
    ((A, {"max_speed": NAN}), r"max_speed must be a finite number > 0 and <= [^,]+, found nan"),
    ((A, {"max_speed": INF}), r"max_speed must be a finite number > 0 and <= [^,]+, found inf"),
    ((A, {"max_speed": "abc"}), r"max_speed must be a finite number > 0 and <= [^,]+, found 'abc'"),
    ((A, {"max_speed": True}), r"max_speed must be a finite number > 0 and <= [^,]+, found True"),
    ((A, {"hold_time": "x"}), r"hold_time must be a finite number >= 0, found 'x'"),
    ((A, {"hold_time": -1}), r"hold_time must be a finite number >= 0, found -1"),
    ((A, {"hold_time": NAN}), r"hold_time must be a finite number >= 0, found nan"),
    ((A, {"tracking_weight": -1.0}), r"tracking_weight must be a finite number >= 0 and <= [^,]+, found -1.0"),
    ((A, {"tracking_weight": "x"}), r"tracking_weight must be a finite number >= 0 and <= [^,]+, found 'x'"),
    ((A, {"velocity_weight": INF}), r"velocity_weight must be a finite number >= 0 and <= [^,]+, found inf"),
    ((A, {"velocity_weight": -1}), r"velocity_weight must be a finite number >= 0 and <= [^,]+, found -1"),
    ((A, {"torque_weight": NAN}), r"torque_weight must be a finite number >= 0 and <= [^,]+, found nan"),
    ((A, {"torque_weight": True}), r"torque_weight must be a finite number >= 0 and <= [^,]+, found True"),
    ((A, {"divergence_penalty": -100.0}), r"divergence_penalty must be a finite number >= 0 and <= [^,]+, found -100.0"),
    ((A, {"divergence_penalty": NAN}), r"divergence_penalty must be a finite number >= 0 and <= [^,]+, found nan"),
    ((A, {"reset_noise_scale": -0.1}), r"reset_noise_scale must be a finite number >= 0 and <= [^,]+, found -0.1"),
    ((A, {"reset_noise_scale": INF}), r"reset_noise_scale must be a finite number >= 0 and <= [^,]+, found inf"),
    ((A, {"reset_noise_scale": "x"}), r"reset_noise_scale must be a finite number >= 0 and <= [^,]+, found 'x'"),
    ((A, {"load": True}), r"load must be a number or a \(low, high\) pair in \[0, 1\], found True"),
    ((A, {"load": -0.1}), r"load must satisfy 0 <= low <= high <= 1 \(ε, a fraction of the rated payload\), found -0.1"),
    ((A, {"load": 1.5}), r"load must satisfy 0 <= low <= high <= 1 .*found 1.5"),
    ((S, {"load": 2}), r"load must satisfy 0 <= low <= high <= 1 .*found 2"),
    ((A, {"load": (0.5, 0.2)}), r"load must satisfy 0 <= low <= high <= 1 .*found \(0.5, 0.2\)"),
    ((A, {"load": (0.5, 1.2)}), r"load must satisfy 0 <= low <= high <= 1 .*found \(0.5, 1.2\)"),
    ((A, {"load": NAN}), r"load must satisfy .*found nan"),
    ((A, {"load": (0.1, 0.2, 0.3)}), r"load must be a number or a \(low, high\) pair, found \(0.1, 0.2, 0.3\)"),
    ((A, {"load": "heavy"}), r"load must be a number or a \(low, high\) pair, found 'heavy'"),
    ((A, {"disturbance": "wind"}), r"unknown disturbance 'wind'; valid: none, paper, random, or a callable"),
    ((A, {"disturbance": 3}), r"unknown disturbance 3; valid: none, paper, random"),
    ((A, {"plane": "diagonal"}), r"plane must be 'horizontal' or 'vertical', found 'diagonal'"),
    ((A, {"plan": "fast"}), r"plan must be 'default', 'redundant' or a sequence of phases, found 'fast'"),
    ((P, {"plan": []}), r"plan must have at least one phase"),
    ((S, {"plan": "x"}), r"plan must be 'default' or a sequence of phases, found 'x'"),
    ((A, {"setpoint": [1, 2]}), r"setpoint: expected a finite scalar or 3 values but found \[1, 2\]"),
    ((A, {"setpoint": "x"}), r"setpoint: expected a finite scalar or 3 values but found 'x'"),
    ((A, {"setpoint": [NAN, 0, 0]}), r"setpoint: expected a finite scalar or 3 values but found \[nan, 0, 0\]"),
    ((P, {"setpoint": [0, 0]}), r"setpoint: expected a finite scalar or 3 values"),
    ((A, {"q0": "abc"}), r"q0: expected a finite scalar or 3 values but found 'abc'"),
    ((S, {"q0": [1, 2, 3]}), r"q0: expected a finite scalar or 2 values but found \[1, 2, 3\]"),
    ((S, {"q0": [INF, 0]}), r"q0: expected a finite scalar or 2 values but found \[inf, 0\]"),
    ((A, {"mass_scale": 0.0}), r"mass_scale: expected a positive scalar or 3 positive values, found 0.0"),
    ((A, {"mass_scale": -1}), r"mass_scale: expected a positive scalar or 3 positive values, found -1"),
    ((A, {"mass_scale": [1, 1]}), r"mass_scale: expected a positive scalar or 3 positive values, found \[1, 1\]"),
    ((A, {"mass_scale": "x"}), r"mass_scale: expected a positive scalar or 3 positive values, found 'x'"),
    ((S, {"mass_scale": 0}), r"mass_scale: expected a positive scalar or 2 positive values, found 0"),
    ((A, {"inertia_scale": [1.0, 0.0, 1.0]}), r"inertia_scale: expected a positive scalar or 3 positive values"),
    ((A, {"inertia_scale": NAN}), r"inertia_scale: expected a positive scalar or 3 positive values, found nan"),
    ((A, {"friction_scale": -1}), r"friction_scale: expected finite non-negative values but found \[-1.0"),
    ((A, {"torque_limits": [1, 2]}), r"torque_limits: expected a finite scalar or 3 values but found \[1, 2\]"),
    ((A, {"torque_limits": -1}), r"torque_limits must be > 0, found \[-1.0, -1.0, -1.0\]"),
    ((A, {"width": 0}), r"width must be an integer in \[1, 8192\] \(pixels\), found 0"),
    ((A, {"width": 1.5}), r"width must be an integer in \[1, 8192\] \(pixels\), found 1.5"),
    ((A, {"height": -5}), r"height must be an integer in \[1, 8192\] \(pixels\), found -5"),
    ((A, {"height": "x"}), r"height must be an integer in \[1, 8192\] \(pixels\), found 'x'"),
    ((A, {"render_mode": "human3"}), r"render_mode must be one of \['human', 'rgb_array'\] or None, found 'human3'"),
    ((S, {"nominal_load": "x"}), r"nominal_load must be a finite number >= 0 and <= [^,]+, found 'x'"),
    ((S, {"nominal_load": -1}), r"nominal_load must be a finite number >= 0 and <= [^,]+, found -1"),
    ((S, {"duration": 0}), r"duration must be a finite number > 0, found 0"),
    ((S, {"hold_time": "x"}), r"hold_time must be a finite number >= 0, found 'x'"),
    ((A, {"physics_timestep": -0.001}), r"physics_timestep must be a number > 0 \(s\) or None, found -0.001"),
    ((A, {"physics_timestep": 0}), r"physics_timestep must be a number > 0 \(s\) or None, found 0"),
    ((A, {"physics_timestep": "x"}), r"physics_timestep must be a number > 0 \(s\) or None, found 'x'"),
    ((A, {"physics_timestep": 0.003}), r"physics_timestep=0.003 does not divide the control period of 0.005 s"),
    ((A, {"frame_skip": 0}), r"frame_skip must be an integer in \[1, 1000\] or None, found 0"),
    ((A, {"frame_skip": 2.5}), r"frame_skip must be an integer in \[1, 1000\] or None, found 2.5"),
    ((A, {"reference": "loose"}), r"reference must be one of measured, rest, found 'loose'"),
    ((A, {"paper_joints": "all"}), r"paper_joints must be one of active, ends, found 'all'"),
    ((A, {"paper_joints": 1}), r"paper_joints must be one of active, ends, found 1"),
    # magnitudes no arm has, and numbers given as bools or strings (issue 32)
    ((A, {"q0": 1e300}), r"q0: expected magnitudes <= 6.28319 rad \(one turn\)"),
    ((A, {"q0": [0, 0, 7.0]}), r"q0: expected magnitudes <= 6.28319 rad"),
    ((A, {"setpoint": -1e9}), r"setpoint: expected magnitudes <= 6.28319 rad"),
    ((S, {"nominal_load": 1e9}), r"nominal_load must be a finite number >= 0 and <= 1, found 1000000000.0"),
    ((S, {"nominal_load": 1.5}), r"nominal_load must be a finite number >= 0 and <= 1, found 1.5"),
    ((S, {"nominal_load": True}), r"nominal_load must be a finite number >= 0 and <= 1, found True"),
    ((A, {"width": 100000, "render_mode": "rgb_array"}), r"width must be an integer in \[1, 8192\] \(pixels\), found 100000"),
    ((A, {"height": True}), r"height must be an integer in \[1, 8192\]"),
    ((A, {"mass_scale": 1e12}), r"mass_scale: expected magnitudes <= 1000"),
    ((A, {"inertia_scale": [1, 1, 5000]}), r"inertia_scale: expected magnitudes <= 1000"),
    ((A, {"friction_scale": 1e12}), r"friction_scale: expected magnitudes <= 1000"),
    ((A, {"torque_limits": 1e12}), r"torque_limits: expected magnitudes <= 10000 N·m"),
    ((A, {"disturbance_amplitude": 1e12}), r"disturbance_amplitude: expected magnitudes <= 10000 N·m"),
    ((A, {"disturbance_amplitude": "0.1"}), r"disturbance_amplitude must be a finite number >= 0, found '0.1'"),
    ((A, {"max_speed": 1e300}), r"max_speed must be a finite number > 0 and <= 10000, found 1e\+300"),
    ((A, {"max_speed": "3"}), r"max_speed must be a finite number > 0 and <= 10000, found '3'"),
    ((A, {"tracking_weight": 1e300}), r"tracking_weight must be a finite number >= 0 and <= 1e\+06"),
    ((A, {"divergence_penalty": 1e12}), r"divergence_penalty must be a finite number >= 0 and <= 1e\+06"),
    ((A, {"reset_noise_scale": 1e9}), r"reset_noise_scale must be a finite number >= 0 and <= 6.28319"),
    ((A, {"hold_time": "1"}), r"hold_time must be a finite number >= 0, found '1'"),
    ((A, {"load": False}), r"load must be a number or a \(low, high\) pair in \[0, 1\], found False"),
    ((A, {"load": (True, 1)}), r"load must be a number or a \(low, high\) pair, found \(True, 1\)"),
    ((A, {"load": np.array([0.1, 2.0])}), r"load must satisfy 0 <= low <= high <= 1"),
]

RESET = [  # (id, options)
    ((A, {"load": 2.0}), r"load must satisfy 0 <= low <= high <= 1 .*found 2.0"),
    ((A, {"load": -1.0}), r"load must satisfy .*found -1.0"),
    ((A, {"load": "x"}), r"load must be a number or a \(low, high\) pair, found 'x'"),
    ((A, {"disturbance": "wind"}), r"unknown disturbance 'wind'"),
    ((A, {"q0": [1]}), r"q0: expected a finite scalar or 3 values but found \[1\]"),
    ((A, {"q0": "x"}), r"q0: expected a finite scalar or 3 values but found 'x'"),
    ((S, {"q0": [NAN, 0]}), r"q0: expected a finite scalar or 2 values but found \[nan, 0\]"),
    ((A, {"mass": 1.0}), r"unknown reset options \['mass'\]; allowed: load, q0, disturbance"),
    ((A, {"reset_mask": [True]}), r"unknown reset options \['reset_mask'\]"),
    ((A, "notadict"), r"reset options must be a dict of load, q0, disturbance, found 'notadict'"),
    ((A, [("load", 0.5)]), r"reset options must be a dict"),
    ((A, {"load": (0.2, 0.5)}), r"reset option load must be one number, this episode's load, found \(0.2, 0.5\)"),
    ((A, {"load": True}), r"load must be a number or a \(low, high\) pair, found True"),
    ((A, {"q0": 1e300}), r"q0: expected magnitudes <= 6.28319 rad"),
    ((S, {"q0": [0, -10]}), r"q0: expected magnitudes <= 6.28319 rad"),
]

ACTION = [  # (id, action) on a reset single env
    ((A, np.array([NAN, 0, 0])), r"action must be finite, found \[nan, 0.0, 0.0\]"),
    ((A, np.array([0, -INF, 0])), r"action must be finite, found \[0.0, -inf, 0.0\]"),
    ((A, np.array([1j, 0, 0])), r"action must be real"),
    ((A, np.array(["a", "b", "c"])), r"action must be an array of real numbers, found array\(\['a', 'b', 'c'\]"),
    ((A, [0, 0]), r"Action dimension mismatch: expected shape \(3,\) but found \(2,\)"),
    ((A, np.zeros(4)), r"Action dimension mismatch: expected shape \(3,\) but found \(4,\)"),
    ((A, np.zeros((1, 3))), r"Action dimension mismatch: expected shape \(3,\) but found \(1, 3\)"),
    ((A, None), r"Action dimension mismatch: expected shape \(3,\) but found \(\)"),
    ((P, np.zeros(3)), r"Action dimension mismatch: expected shape \(1,\) but found \(3,\)"),
    ((S, np.zeros(3)), r"Action dimension mismatch: expected shape \(2,\) but found \(3,\)"),
    ((S, {"a": 1}), r"action must be an array of real numbers, found \{'a': 1\}"),
]

BATCHED = [  # (id, reset options or None, actions or None) on BatchedArmEnv(id, 2)
    ((A, None, np.zeros((3, 3))), r"actions: expected shape \(2, 3\) but found \(3, 3\)"),
    ((A, None, np.zeros(3)), r"actions: expected shape \(2, 3\) but found \(3,\)"),
    ((A, None, np.array([["a"] * 3] * 2)), r"actions must be an array of real numbers"),
    ((A, None, np.full((2, 3), 1j)), r"actions must be real"),
    ((A, {"mass": 1}, None), r"unknown reset options \['mass'\]; allowed: load, q0, disturbance, reset_mask"),
    ((A, "x", None), r"reset options must be a dict"),
    ((A, {"reset_mask": [0, 1]}, None), r"reset_mask: expected 2 bools \(one per instance\), found \[0, 1\]"),
    ((A, {"reset_mask": [True]}, None), r"reset_mask: expected 2 bools"),
    ((A, {"reset_mask": "yes"}, None), r"reset_mask: expected 2 bools"),
    ((A, {"load": [0.2, 0.5, 0.7]}, None), r"reset option load must be one number"),
    ((A, {"q0": np.full((2, 3), 9.0)}, None), r"q0: expected magnitudes <= 6.28319 rad"),
]

BATCHED_NEW = [  # BatchedArmEnv(id, num_envs) and its reset seeds
    ((A, True, None), r"num_envs must be an integer in \[1, 65536\], found True"),
    ((A, 10**7, None), r"num_envs must be an integer in \[1, 65536\], found 10000000"),
    ((A, 2.0, None), r"num_envs must be an integer in \[1, 65536\], found 2.0"),
    ((A, 2, -1), r"seed: expected an integer >= 0 or a list of 2 of them \(or None\), found -1"),
    ((A, 2, "x"), r"seed: expected an integer >= 0 or a list of 2 of them"),
    ((A, 2, [0, -3]), r"seed: expected an integer >= 0 or a list of 2 of them"),
    ((A, 2, [0, 1, 2]), r"seed: expected an integer >= 0 or a list of 2 of them"),
    ((A, 2, True), r"seed: expected an integer >= 0 or a list of 2 of them"),
]


def _tiny_model_dir(tmp_path, name="run"):
    import shutil

    from robustarms.eval.load_policy import models_folder

    run = tmp_path / name
    shutil.copytree(f"{models_folder()}/UArmII-AAA-v1/ppo", run)
    return run


POLICY = [  # (env id, name or a callable of tmp_path giving a path)
    ((A, "magic"), r"unknown policy 'magic'; valid: hinf, lin-brandt, pd, pid, hinf-i, adaptive, pid-tuned, hinf-i-tuned, adaptive-tuned, the shipped agents ppo"),
    ((A, ""), r"unknown policy ''; valid"),
    ((A, "HINF"), r"unknown policy 'HINF'"),
    ((A, "missing/model.zip"), r"policy file 'missing/model.zip' does not exist"),
    ((A, lambda t: (t / "x.zip").write_text("not a zip") and t / "x.zip"), r"is not a stable-baselines3 model \(not a zip archive\)"),
    ((A, lambda t: t), r"policy file .*model.zip' does not exist"),
    ((P, lambda t: _tiny_model_dir(t)), r"was trained on robustarms/UArmII-AAA-v1, not robustarms/UArmII-PAP-v1.*--force"),
    ((A, lambda t: _tiny_model_dir(t, "a,b")), r"holds a comma or a control character"),
    ((A, lambda t: _tiny_model_dir(t, "x\ty")), r"holds a comma or a control character"),
]

PREDICT = [  # (env id, policy name, observation edit)
    ((A, "hinf", (0, NAN)), r"predict: the observation holds a non-finite value at index \[0, 0\]; policy 'hinf' cannot"),
    ((A, "pd", (4, INF)), r"predict: the observation holds a non-finite value at index \[0, 4\]; policy 'pd'"),
    ((A, "lin-brandt", (1, -INF)), r"non-finite value at index \[0, 1\]; policy 'lin-brandt'"),
    ((A, "ppo", (0, NAN)), r"non-finite value at index \[0, 0\]; policy 'ppo' cannot act on it"),
    ((S, "hinf", (3, NAN)), r"non-finite value at index \[0, 3\]; policy 'hinf'"),
]

HYPERPARAMS = [  # the text of a hyperparameter file for ppo on AAA (None: the file is missing)
    (None, r"hyperparameter file '.*hp.yml' does not exist"),
    ("default: {policy: [MlpPolicy\n", r"hyperparameter file '.*hp.yml' is not valid YAML"),
    ("- 1\n- 2\n", r"expected a mapping of env ids \(and 'default'\) to hyperparameters, found a list"),
    ("robustarms/SCARA-v1: {gamma: 0.9}\n", r"no entry for 'robustarms/UArmII-AAA-v1' and no 'default' entry"),
    ("default: 3\n", r"the entry 'default' must be a mapping of hyperparameters, found 3"),
    ("default: {policy: MlpPolicy, learning_rate: fast}\n", r"hyperparameter learning_rate must be a number or lin_<number > 0> \(a linear schedule\), found 'fast'"),
    ("default: {policy: MlpPolicy, n_stepz: 64}\n", r"ppo cannot be built .*n_stepz"),
    ("default: {policy: MlpPolicy, n_envs: 0}\n", r"hyperparameter n_envs must be a positive int, found 0"),
    ("default: {policy: MlpPolicy, n_envs: two}\n", r"hyperparameter n_envs must be a positive int, found 'two'"),
    ("default: {policy: MlpPolicy, n_timesteps: -5}\n", r"hyperparameter n_timesteps must be a positive int, found -5"),
    ("default: {policy: MlpPolicy, normalize_reward: maybe}\n", r"hyperparameter normalize_reward must be a bool, found 'maybe'"),
    ("default: {policy: MlpPolicy, normalize_obs: 1}\n", r"hyperparameter normalize_obs must be a bool, found 1"),
    ("default: {policy: MlpPolicy, action_scale: -1}\n", r"hyperparameter action_scale must be a number >= 0, found -1"),
    ("default: {policy: MlpPolicy, action_scale: 0}\n", r"residual scale must be in \(0, 2\]"),
    ("default: {policy: MlpPolicy, action_scale: 5}\n", r"residual scale must be in \(0, 2\] .*found 5"),
    ("default: {policy: MlpPolicy, action_noise_std: x}\n", r"hyperparameter action_noise_std must be a number >= 0, found 'x'"),
    ("default: {policy: MlpPolicy, env_kwargs: [1]}\n", r"hyperparameter env_kwargs must be a mapping, found \[1\]"),
    ("default: {policy: MlpPolicy, env_kwargs: {lod: 1}}\n", r"unknown keyword argument 'lod' for UArmIIEnv"),
    ("default: {policy: MlpPolicy, env_kwargs: {max_speed: -1}}\n", r"max_speed must be a finite number > 0 and <= [^,]+, found -1"),
    ("default: {policy: MlpPolicy, features: errors}\n", r"features must be one of raw, error, error_integral, error_fine, found 'errors'"),
    ("default: {policy: MlpPolicy, reward: {bonus: 1}}\n", r"reward: unknown keys \['bonus'\]; valid: abs_weight"),
    ("default: {policy: MlpPolicy, reward: {abs_weight: -1}}\n", r"reward: abs_weight must be a finite number >= 0, found -1"),
    ("default: {policy: MlpPolicy, reward: {bonus_width_deg: 0}}\n", r"reward: bonus_width_deg must be > 0"),
    ("default: {policy: MlpPolicy, reward: 3}\n", r"reward must be a mapping of abs_weight"),
    ("default: {policy: NoSuchPolicy}\n", r"ppo cannot be built .*NoSuchPolicy"),
]

SWEEP = [  # the text of a sweep file
    ("algos: [dqn]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\n", r"unknown algorithm 'dqn'"),
    ("algos: [sac]\nenvs: [robustarms/Nope-v0]\nseeds: [0]\n", r"unknown environment 'robustarms/Nope-v0'; valid"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\nextra: 1\n", r"unknown keys \['extra'\]"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: []\n", r"'seeds' must be a non-empty list, found \[\]"),
    ("algos: sac\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\n", r"'algos' must be a non-empty list, found 'sac'"),
    ("envs: [robustarms/SCARA-v1]\nseeds: [0]\n", r"'algos' must be a non-empty list, found None"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [abc]\n", r"seeds must be integers >= 0, found 'abc'"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [-1]\n", r"seeds must be integers >= 0, found -1"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [1.5]\n", r"seeds must be integers >= 0, found 1.5"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\ntimesteps: 0\n", r"timesteps must be integers >= 1, found 0"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\ntimesteps: lots\n", r"timesteps must be integers >= 1"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\nresidual: sac\n", r"residual must be null or one of hinf"),
    ("algos: [ppo]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\nrobust: yes please\n", r"robust must be true or false, found 'yes please'"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\neval: {episode: 3}\n", r"unknown eval key 'episode'; valid"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\neval: {episodes: x}\n", r"eval episodes must be integers >= 1"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\neval: {population: 1}\n", r"eval population must be integers >= 2"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\neval: {robustness: 1}\n", r"eval robustness must be a bool"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\neval: [1]\n", r"'eval' must be a mapping"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\nrefresh: yes please\n", r"refresh must be true or false"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v1]\nseeds: [0]\nout: 3\n", r"out must be a path, found 3"),
    ("algos: [sac\nenvs: [x]\n", r"is not valid YAML"),
    ("- a\n- b\n", r"a sweep file is a mapping"),
]

CLI = [  # argv (exit code 2, the message on stderr)
    (["eval", "--env", A, "--policy", "pd", "--env-kwarg", "lod=0.5"], r"unknown keyword argument 'lod' for UArmIIEnv"),
    (["eval", "--env", A, "--policy", "pd", "--env-kwarg", "=1"], r"--env-kwarg expects key=value with a keyword name, found '=1'"),
    (["eval", "--env", A, "--policy", "pd", "--env-kwarg", "load"], r"--env-kwarg expects key=value, found 'load'"),
    (["eval", "--env", A, "--policy", "pd", "--env-kwarg", "hold_time=x"], r"hold_time must be a finite number >= 0, found 'x'"),
    (["eval", "--env", A, "--policy", "pd", "--env-kwarg", "max_speed=abc"], r"max_speed must be a finite number > 0 and <= [^,]+, found 'abc'"),
    (["eval", "--env", S, "--policy", "pd", "--env-kwarg", "q0=abc"], r"q0: expected a finite scalar or 2 values but found 'abc'"),
    (["eval", "--env", A, "--policy", "pd", "--seed", "-1"], r"argument --seed: expected an integer >= 0, found '-1'"),
    (["eval", "--env", A, "--policy", "pd", "--seed", "x"], r"argument --seed: expected an integer >= 0, found 'x'"),
    (["eval", "--env", A, "--policy", "pd", "--episodes", "0"], r"argument --episodes: expected an integer >= 1, found '0'"),
    (["eval", "--env", A, "--policy", "pd", "--repetitions", "0"], r"argument --repetitions: expected an integer >= 1"),
    (["eval", "--env", A, "--policy", ""], r"unknown policy ''; valid"),
    (["eval", "--env", "", "--policy", "pd"], r"unknown environment ''; valid"),
    (["eval", "--env", "robustarms/UArmII-XYZ-v1", "--policy", "pd"], r"unknown environment 'robustarms/UArmII-XYZ-v1'"),
    (["eval", "--env", A], r"the following arguments are required: --policy"),
    (["eval", "--env", A, "--policy", "pd", "--json", "/proc/m.json"], r"--json '/proc/m.json' cannot be created"),
    (["compare", "--policies", ""], r"compare needs at least one policy"),
    (["compare", "--policies", ",,"], r"compare needs at least one policy"),
    (["compare", "--policies", "hinf,lqr"], r"unknown policy 'lqr'"),
    (["compare", "--episodes", "0"], r"argument --episodes: expected an integer >= 1, found '0'"),
    (["compare", "--out", "/proc/cmp"], r"--out '/proc/cmp' cannot be created"),
    (["leaderboard", "--policies", ""], r"unknown policy ''; valid: hinf, lin-brandt, pd, pid, hinf-i, adaptive, pid-tuned, hinf-i-tuned, adaptive-tuned, agents"),
    (["leaderboard", "--policies", "magic"], r"unknown policy 'magic'"),
    (["leaderboard", "--envs", ""], r"unknown environment ''; valid"),
    (["leaderboard", "--envs", "robustarms/Nope-v0"], r"unknown environment 'robustarms/Nope-v0'"),
    (["leaderboard", "--workers", "0"], r"argument --workers: expected an integer >= 1, found '0'"),
    (["leaderboard", "--backend", "spark"], r"argument --backend: invalid choice: 'spark'"),
    (["leaderboard", "--population", "1"], r"argument --population: expected an integer >= 2"),
    (["leaderboard", "--iterations", "0"], r"argument --iterations: expected an integer >= 1, found '0'"),
    (["leaderboard", "--out", "/proc/lb.csv"], r"--out '/proc/lb.csv' cannot be created"),
    (["leaderboard", "--markdown", "/proc/lb.md"], r"--markdown '/proc/lb.md' cannot be created"),
    (["train", "--algo", "dqn", "--env", A], r"unknown algorithm 'dqn'; valid: ppo, sac, td3"),
    (["train", "--algo", "ppo", "--env", "robustarms/Nope-v1"], r"unknown environment 'robustarms/Nope-v1'"),
    (["train", "--algo", "ppo", "--env", A, "--timesteps", "0"], r"argument --timesteps: expected an integer >= 1, found '0'"),
    (["train", "--algo", "ppo", "--env", A, "--timesteps", "-5"], r"argument --timesteps: expected an integer >= 1"),
    (["train", "--algo", "ppo", "--env", A, "--scale", "-1"], r"residual scale must be in \(0, 2\]"),
    (["train", "--algo", "ppo", "--env", A, "--scale", "abc"], r"argument --scale: invalid float value: 'abc'"),
    (["train", "--algo", "ppo", "--env", A, "--device", "bogus"], r"--device must be auto, cpu, cuda, cuda:N or mps, found 'bogus'"),
    (["train", "--algo", "ppo", "--env", A, "--hyperparams", "/nonexistent.yml"], r"hyperparameter file '/nonexistent.yml' does not exist"),
    (["train", "--algo", "ppo", "--env", A, "--residual", "ppo"], r"--residual must name a registered policy \(hinf, lin-brandt, pd, pid, hinf-i, adaptive\)"),
    (["train", "--algo", "ppo", "--env", A, "--eval-freq", "-1"], r"eval_freq must be an integer >= 0, found -1"),
    (["train", "--algo", "ppo", "--env", A, "--checkpoint-freq", "0"], r"argument --checkpoint-freq: expected an integer >= 1"),
    (["train", "--algo", "ppo", "--env", A, "--eval-episodes", "0"], r"argument --eval-episodes: expected an integer >= 1"),
    (["train", "--algo", "ppo", "--env", A, "--torch-threads", "0"], r"argument --torch-threads: expected an integer >= 1"),
    (["sweep", "/nonexistent.yml"], r"sweep file '/nonexistent.yml' does not exist"),
    (["sweep", "examples/sweep.yml", "--backend", "spark"], r"unknown backend 'spark'; valid: local, ray"),
    (["sweep", "examples/sweep.yml", "--workers", "0"], r"argument --workers: expected an integer >= 1, found '0'"),
    (["bench", "--out", "/proc/x.json"], r"--out '/proc/x.json' cannot be created"),
    (["nosuch"], r"argument command: invalid choice: 'nosuch'"),
    (["eval", "--env", A, "--policy", "pd", "--env-kwarg", "load=0.1", "--env-kwarg", "load=0.2"], r"--env-kwarg load is given twice"),
    (["compare", "--policies", "pd,hinf,pd"], r"--policies names 'pd' more than once"),
    (["leaderboard", "--envs", f"{A},{S},{A}", "--policies", "pd"], r"--envs names 'robustarms/UArmII-AAA-v1' more than once"),
    (["leaderboard", "--envs", A, "--policies", "hinf,hinf"], r"--policies names 'hinf' more than once"),
    (["leaderboard", "--envs", A, "--address", "1.2.3.4:6379"], r"--address '1.2.3.4:6379' is a Ray cluster address, used only with --backend ray"),
    (["sweep", "examples/sweep.yml", "--address", "h:1"], r"used only with --backend ray \(found --backend local\)"),
    (["leaderboard", "--envs", A, "--out", "/proc/self/status"], r"/proc/self/status: malformed leaderboard header"),
    (["leaderboard", "--envs", A, "--out", "a.csv", "--markdown", "a.csv"], r"--markdown and --out are the same file"),
    (["leaderboard", "--envs", A, "--markdown", "r.md", "--readme", "r.md"], r"--readme and --markdown are the same file"),
    (["bench", "--out", "m.json", "--leaderboard-meta", "m.json"], r"--out and --leaderboard-meta are the same file"),
    (["train", "--algo", "ppo", "--env", A, "--device", "cuda:7"], r"--device cuda:7: this machine has"),
    (["tune", "--env", A, "--policy", "pd"], r"--policy: no search for 'pd'; tunable: pid, hinf-i, adaptive"),
    (["tune", "--env", A, "--policy", "pid", "--budget", "30"], r"a budget of 30 episodes buys no iteration of 8 candidates"),
    (["tune", "--env", A, "--policy", "pid", "--population", "2"], r"population must be at least 3"),
    (["tune", "--env", "robustarms/UArmII-XYZ-v1", "--policy", "pid"], r"unknown environment 'robustarms/UArmII-XYZ-v1'"),
    (["tune", "--env", A, "--policy", "pid,pid"], r"--policy names 'pid' more than once"),
    (["tune", "--env", A, "--policy", "pid", "--out", "/proc/x.json"], r"--out '/proc/x.json' cannot be created"),
    (["tune", "--env", A, "--policy", "pid", "--env-kwarg", "lod=1"], r"unknown keyword argument 'lod'"),
]

CSV = [  # the bytes of an existing leaderboard file
    (b"", r"empty file, not a leaderboard"),
    (b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe", r"not a text CSV"),
    (b"a,b,c\n1,2,3\n", r"malformed leaderboard header"),
    (b"env_id,policy\nx,y\n", r"malformed leaderboard header"),
    (LB[:900], r"ends without a newline \(the file was cut short\?\)"),
    (LB + LB.splitlines(keepends=True)[0], rf"line {len(LB.splitlines()) + 1} repeats the header"),
    (LB.replace(b"," + FIRST_CREATED, b",yesterday", 1), r"line 2: created_at 'yesterday' is not an ISO 8601 time"),
    (LB.replace(LB_KEY, _with(b"1.5", b"0"), 1), rf"line {LB_LINE}: episodes '1.5' is not an integer >= 0"),
    (LB.replace(LB_KEY, _with(b"30", b"True"), 1), rf"line {LB_LINE}: seed 'True' is not a number"),
]

CASES = ([("env", c, m) for c, m in ENV] + [("reset", c, m) for c, m in RESET] + [("action", c, m) for c, m in ACTION]
         + [("batched", c, m) for c, m in BATCHED] + [("batched_new", c, m) for c, m in BATCHED_NEW] + [("policy", c, m) for c, m in POLICY]
         + [("predict", c, m) for c, m in PREDICT] + [("hyperparams", c, m) for c, m in HYPERPARAMS]
         + [("sweep", c, m) for c, m in SWEEP] + [("cli", c, m) for c, m in CLI] + [("csv", c, m) for c, m in CSV])


def test_the_table_is_large_enough():
    assert len(CASES) >= 150, len(CASES)


def _refuse(kind, case, tmp_path):
    """Run one case; it must raise ValueError (cli: return 2 or exit 2)."""
    from robustarms.envs.batched import BatchedArmEnv
    from robustarms.eval import results
    from robustarms.eval.load_policy import load_policy
    from robustarms.train.sweep import load_sweep
    from robustarms.train.train import train

    if kind == "env":
        gym.make(case[0], **case[1])
    elif kind == "reset":
        gym.make(case[0], disable_env_checker=True).reset(seed=0, options=case[1])
    elif kind == "action":
        env = gym.make(case[0], disable_env_checker=True)
        env.reset(seed=0)
        env.step(case[1])
    elif kind == "batched":
        env = BatchedArmEnv(case[0], 2)
        env.reset(seed=[0, 1], options=case[1])
        env.step(case[2])
    elif kind == "batched_new":
        BatchedArmEnv(case[0], case[1]).reset(seed=case[2])
    elif kind == "policy":
        target = case[1](tmp_path) if callable(case[1]) else case[1]
        load_policy(str(target), gym.make(case[0]))
    elif kind == "predict":
        env = gym.make(case[0])
        obs, _ = env.reset(seed=0)
        obs = np.array(obs, float)
        obs[case[2][0]] = case[2][1]
        load_policy(case[1], env).predict(obs[None])
    elif kind == "hyperparams":
        hp = tmp_path / "hp.yml"
        if case is not None:
            hp.write_text(case)
        train("ppo", A, timesteps=64, out=str(tmp_path / "runs"), hyperparams=str(hp), progress=False)
    elif kind == "sweep":
        f = tmp_path / "s.yml"
        f.write_text(case)
        load_sweep(str(f))
    elif kind == "csv":
        f = tmp_path / "lb.csv"
        f.write_bytes(case)
        results.read(str(f))
    else:
        raise AssertionError(kind)


def _case_id(kind, case) -> str:
    """A test id that says what the case is: ``env-max_speed=nan``, ``cli-eval --seed -1``."""
    import re

    if kind in ("env", "reset"):
        text = case[0].split("/")[-1] + " " + (", ".join(f"{k}={v!r}" for k, v in case[1].items())
                                               if isinstance(case[1], dict) else repr(case[1]))
    elif kind == "cli":
        text = " ".join(a.split("/")[-1] if a.startswith("robustarms/") else a for a in case)
    elif kind in ("hyperparams", "sweep", "csv"):
        text = repr(case)[:60]
    elif callable(getattr(case, "__getitem__", None)) and len(case) > 1 and callable(case[1]):
        text = case[0].split("/")[-1] + " " + case[1].__name__
    else:
        text = repr(case)[:60]
    return f"{kind}-" + re.sub(r"\s+", " ", re.sub(r"[^\w =.,:'()\[\]{}<>+-]", "", text)).strip()[:70]


@pytest.mark.parametrize("kind, case, message", CASES, ids=[_case_id(k, c) for k, c, _ in CASES])
def test_bad_input_is_refused_with_a_message_naming_it(kind, case, message, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path) if kind != "cli" or "examples/sweep.yml" not in case else None
    if kind == "cli":
        try:
            code = main(case)
        except SystemExit as e:  # the parser's own refusals
            code = e.code
        err = capsys.readouterr().err
        assert code == 2, err
        lines = err.strip().splitlines()
        assert "Traceback" not in err and sum("error:" in line for line in lines) == 1, err  # usage, then one error
        assert lines[-1].startswith("robustarms") and "error:" in lines[-1], err
        import re

        assert re.search(message, err), err
    else:
        with pytest.raises(ValueError, match=message):
            _refuse(kind, case, tmp_path)
    assert not (tmp_path / "runs").exists()  # nothing was trained or written


FINITE = st.floats(allow_nan=True, allow_infinity=True, width=64)
VALUES = st.one_of(FINITE, st.integers(-10, 10), st.text(max_size=4), st.booleans(), st.none(),
                   st.lists(FINITE, min_size=0, max_size=4))
KEYWORDS = ("max_speed", "hold_time", "tracking_weight", "velocity_weight", "torque_weight", "divergence_penalty",
            "reset_noise_scale", "load", "mass_scale", "inertia_scale", "friction_scale", "setpoint", "q0",
            "disturbance_amplitude", "physics_timestep", "frame_skip", "width", "height")


@settings(max_examples=150, deadline=None)
@given(key=st.sampled_from(KEYWORDS), value=VALUES)
def test_any_keyword_value_makes_a_working_env_or_a_valueerror_naming_the_keyword(key, value):
    """No value of any keyword gives a raw library error or a broken env: either the env resets and
    steps to finite observations, or ValueError names the keyword."""
    try:
        env = gym.make(A, disable_env_checker=True, **{key: value})
    except ValueError as e:
        assert key in str(e), (key, value, str(e))
        return
    obs, _ = env.reset(seed=0)
    obs, *_ = env.step(np.zeros(env.action_space.shape))
    assert np.all(np.isfinite(obs)), (key, value)
