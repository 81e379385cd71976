"""What a learned agent sees: the environment's observation turned into features, then normalised.

The same :class:`AgentInputs` runs in training (``robustarms.train.shaping.FeatureVecEnv``, under
SB3's ``VecNormalize``) and in evaluation (:class:`AgentPolicy`, with the normalisation statistics
saved in the run folder's ``inputs.json``), so an agent is scored on exactly the inputs it was
trained on. The analytic policies and the residual base always see the raw observation.

========================  ===========================================================================
``features``              the agent's input vector (``n`` joints; e = q − q_ref and ė = q̇ − q̇_ref on
                          the controlled joints, 0 elsewhere)
========================  ===========================================================================
``raw``                   the env observation as it is (``7n + 2``)
``error``                 the observation, then e and ė (``9n + 2``)
``error_integral``        ``error``, then ∫e dt over the episode so far (``10n + 2``): lets a memoryless
                          policy remove a steady offset (a load mismatch, a slow disturbance)
``error_fine``            ``error``, then tanh(e / 0.5°) (``10n + 2``): the error at the resolution of
                          the success band, where e itself, normalised by its spread over training
                          (degrees), hardly moves the input
========================  ===========================================================================

``progress=False`` holds the phase-progress entry of the observation at 0: a time-invariant law, for
a set-point task scored on longer episodes than it trains on (the SCARA trains on 10 s and is scored on
80 s, where the progress runs 8× slower than the agent learned it).

``action_repeat=k`` makes the agent decide every k control steps and hold its action in between (a
zero-order hold, as dm_control's and DrQ's action repeat): in training the env repeats the action
(``robustarms.train.shaping.ActionRepeat``), in evaluation :class:`AgentPolicy` holds it, counting from
each episode's first observation; the integral then advances k control periods per decision.

The integral is state: it restarts wherever an observation is an episode's first (phase 0 at
progress 0), so it needs no episode-start signal and behaves alike in SB3's autoreset, in
:func:`~robustarms.eval.rollout.rollout_batched` and in a single env.
"""

from __future__ import annotations

import numpy as np

from robustarms.envs.observation import ObsLayout

FEATURES = ("raw", "error", "error_integral", "error_fine")
FINE_SCALE = np.radians(0.5)  # rad: the error_fine feature's width


def check_action_repeat(value) -> int:
    """``value`` as the control steps per decision (an integer >= 1), or a ValueError naming it."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"action_repeat must be an integer >= 1, found {value!r}")
    return int(value)


class AgentInputs:
    """Features of (B, 7n + 2) observations, and their normalisation.

    Parameters
    ----------
    n : int
        Joints of the arm.
    features : str
        One of :data:`FEATURES`.
    dt : float
        The control period (s), for the integral.
    mean, var : array_like, optional
        Normalisation statistics of the features (SB3's ``VecNormalize.obs_rms``); None: no normalisation.
    clip, epsilon : float
        As ``VecNormalize``: ``clip((x − mean) / sqrt(var + epsilon), −clip, clip)``.
    progress : bool
        Whether the agent sees the phase progress; False holds that entry at 0.
    action_repeat : int
        Control steps per decision (1: every step); :class:`AgentPolicy` holds the action in between.
    """

    def __init__(self, n: int, features: str = "raw", dt: float = 0.005, mean=None, var=None,
                 clip: float = 10.0, epsilon: float = 1e-8, progress: bool = True, action_repeat: int = 1):
        if features not in FEATURES:
            raise ValueError(f"features must be one of {', '.join(FEATURES)}, found {features!r}")
        if not isinstance(progress, (bool, np.bool_)):
            raise ValueError(f"progress must be true or false, found {progress!r}")
        if not (np.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a positive number, found {dt!r}")
        self.n, self.features, self.dt, self.progress = int(n), features, float(dt), bool(progress)
        self.action_repeat = check_action_repeat(action_repeat)
        self.raw_size, self.slices = ObsLayout(self.n).size, ObsLayout(self.n).slices  # the env's observation
        self.clip, self.epsilon = float(clip), float(epsilon)
        self.mean = None if mean is None else np.asarray(mean, float)
        self.var = None if var is None else np.asarray(var, float)
        for name, v in (("mean", self.mean), ("var", self.var)):
            if v is not None and v.shape != (self.size,):
                raise ValueError(f"inputs {name}: expected ({self.size},) but found {v.shape}")
        self._integral = None

    @property
    def size(self) -> int:
        return self.raw_size + {"raw": 0, "error": 2 * self.n, "error_integral": 3 * self.n,
                                "error_fine": 3 * self.n}[self.features]

    @property
    def stateful(self) -> bool:
        return self.features == "error_integral"

    def errors(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        sl = self.slices
        ctrl = obs[:, sl["controlled"]] > 0.5
        return (np.where(ctrl, obs[:, sl["q"]] - obs[:, sl["q_ref"]], 0.0),
                np.where(ctrl, obs[:, sl["qd"]] - obs[:, sl["qd_ref"]], 0.0))

    def first(self, obs: np.ndarray) -> np.ndarray:
        """(B,) whether each of ``obs`` (B, 7n + 2) is an episode's first observation (phase 0 at progress 0)."""
        return (obs[:, self.slices["phase"]][:, 0] == 0) & (obs[:, self.slices["progress"]][:, 0] == 0)

    def transform(self, obs, rows=None) -> np.ndarray:
        """Features of ``obs`` (B, 7n + 2), or of the instances ``rows`` (indices into the integral's
        batch) when ``obs`` holds only those; advances the integral of those instances."""
        obs = np.asarray(obs, float)
        single = obs.ndim == 1
        obs = obs[None] if single else obs
        if obs.ndim != 2 or obs.shape[1] != self.raw_size:
            raise ValueError(f"observation: expected (B, {self.raw_size}) but found {obs.shape}")
        if self.features == "raw":
            out = obs
        else:
            e, ed = self.errors(obs)
            parts = [obs, e, ed]
            if self.stateful:
                parts.append(self._integrate(obs, e, rows))
            elif self.features == "error_fine":
                parts.append(np.tanh(e / FINE_SCALE))
            out = np.concatenate(parts, axis=1)
        if not self.progress:  # after the integral, which finds episode starts by the raw progress
            out = out.copy() if out is obs else out
            out[:, self.slices["progress"]] = 0.0
        return out[0] if single else out

    def _integrate(self, obs, e, rows) -> np.ndarray:
        if rows is None:
            if self._integral is None or len(self._integral) != len(obs):
                self._integral = np.zeros((len(obs), self.n))
            rows = np.arange(len(obs))
        rows = np.asarray(rows)
        # a decision every action_repeat control periods: the error holds for that long between them
        value = np.where(self.first(obs)[:, None], 0.0, self._integral[rows]) + e * (self.dt * self.action_repeat)
        self._integral[rows] = value
        return value

    def normalize(self, x: np.ndarray) -> np.ndarray:
        if self.mean is None:
            return x
        return np.clip((x - self.mean) / np.sqrt(self.var + self.epsilon), -self.clip, self.clip)

    def __call__(self, obs, rows=None) -> np.ndarray:
        # float32 features, then VecNormalize's float64 arithmetic: bitwise what training fed the agent
        return self.normalize(self.transform(obs, rows).astype(np.float32)).astype(np.float32)

    def to_dict(self) -> dict:
        d = {"features": self.features, "n": self.n, "dt": self.dt, "clip": self.clip, "epsilon": self.epsilon}
        if not self.progress:  # written only where it differs: the shipped inputs.json files stay as they are
            d["progress"] = False
        if self.action_repeat != 1:
            d["action_repeat"] = self.action_repeat
        if self.mean is not None:
            d.update(mean=self.mean.tolist(), var=self.var.tolist())
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "AgentInputs":
        unknown = set(d) - {"features", "n", "dt", "clip", "epsilon", "mean", "var", "progress", "action_repeat"}
        if unknown:
            raise ValueError(f"inputs: unknown keys {sorted(unknown)}")
        return cls(d["n"], d.get("features", "raw"), d.get("dt", 0.005), d.get("mean"), d.get("var"),
                   d.get("clip", 10.0), d.get("epsilon", 1e-8), d.get("progress", True), d.get("action_repeat", 1))


class AgentPolicy:
    """An SB3 model behind its :class:`AgentInputs`: ``predict`` takes the env's raw observation.

    With ``inputs.action_repeat = k > 1`` it is stateful: each instance of the batch decides at its
    episode's first observation and every k calls after it, and returns its held action in between,
    as the training env's :class:`~robustarms.train.shaping.ActionRepeat` played it."""

    def __init__(self, model, inputs: AgentInputs):
        self.model, self.inputs = model, inputs
        self.action_space = model.action_space
        if tuple(model.observation_space.shape) != (inputs.size,):
            raise ValueError(f"model's observation shape {tuple(model.observation_space.shape)} does not fit its "
                             f"inputs ({inputs.features!r} features of {inputs.n} joints: ({inputs.size},))")
        self._held, self._count = None, None  # per instance: the held action, control steps since a decision

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        from . import sb3_predict
        from .registry import refuse_non_finite

        refuse_non_finite(observation, "a learned agent")
        if self.inputs.action_repeat == 1:
            return sb3_predict.predict(self.model, self.inputs(observation), deterministic)
        obs = np.asarray(observation, float)
        single = obs.ndim == 1
        obs = obs[None] if single else obs
        if self._held is None or len(self._held) != len(obs):  # a new batch: every instance decides now
            self._held = np.zeros((len(obs), *self.action_space.shape), np.float32)
            self._count = np.zeros(len(obs), np.int64)
        self._count[self.inputs.first(obs)] = 0
        decide = self._count % self.inputs.action_repeat == 0
        if decide.all():
            self._held = np.asarray(sb3_predict.predict(self.model, self.inputs(obs), deterministic)[0], np.float32)
        elif decide.any():
            rows = np.flatnonzero(decide)
            self._held[rows] = sb3_predict.predict(self.model, self.inputs(obs[rows], rows), deterministic)[0]
        self._count += 1
        return (self._held[0].copy() if single else self._held.copy()), None
