"""Training speed-ups that change no number. On these small MLPs and ~30 µs env steps much of a run is SB3's
bookkeeping, not arithmetic; each function here removes one piece of it and is tested bitwise against the
plain path (tests/test_train.py: the same run with and without ends with equal networks). ``train`` applies
them all to every run, new or resumed.

Measured (cProfile of 25k steps of ``robustarms train --algo sac --env robustarms/UArmII-PPA-v1`` beside two
training runs, 106 s in ``learn``): the module walks of ``set_training_mode`` took 4.0 s, DummyVecEnv's deep
copies of each step's info dicts and observations 3.9 s, VecNormalize's running statistics on one row at a
time (``np.mean``/``np.var`` of a (1, n) array) 4.3 s.
"""

from __future__ import annotations

import copyreg
import functools
import types

import numpy as np


def multi_tensor_updates(model) -> list:
    """Switch the model's Adam optimizers to torch's multi-tensor (``foreach``) update: the same arithmetic
    on every parameter, bitwise (tests/test_train.py), in a few calls rather than one per parameter tensor.
    Why: on these small MLPs an update is call overhead, not arithmetic; a SAC gradient step here took
    4.0 ms against 4.6-5.2 ms (batch 256, [64, 64], one thread). Set after a checkpoint is loaded too: the
    saved optimizer state carries the flag it was saved with. Returns the optimizers switched."""
    import torch

    holders = [model, model.policy] + [getattr(model.policy, k) for k in ("actor", "critic") if hasattr(model.policy, k)]
    optimizers = {id(v): v for h in holders for v in vars(h).values() if isinstance(v, torch.optim.Optimizer)}
    switched = []
    for opt in optimizers.values():
        if all("foreach" in g for g in opt.param_groups):
            for g in opt.param_groups:
                g["foreach"] = True
            switched.append(opt)
    return switched


def mode_switch_when_changed(policy) -> None:
    """Make ``policy.set_training_mode`` act only when the mode changes, and then set the flags of the
    modules it would walk directly. SB3's off-policy agents ask for eval mode before every action
    (``predict``) and for training mode before every update, and each asking walks every module (0.21 ms
    for a SAC [64, 64] policy, measured beside two training runs; an env step at sac.yml's ``train_freq: 4``
    is ~1.9 ms): three walks in five changed nothing, and the two that change a mode still cost a
    recursive walk each. The modules a switch sets are found once, by switching both ways with SB3's own
    method (so SAC's and TD3's target networks, which SB3 keeps in eval mode, are left out); a module
    with its own ``train`` (or a switch that leaves the policy's own flag) keeps the walk. The mode only
    toggles dropout and batch norm, which these MLPs lack, so no number changes (tests/test_train.py). The
    list is kept on the policy and the function bound with ``MethodType``, so a deep copy of the policy
    switches its own modules; the policy is not pickled with the model (SB3 saves its ``state_dict``)."""
    import torch

    walk = type(policy).set_training_mode
    start = policy.training
    walk(policy, True)
    on = [m for m in policy.modules() if m.training]
    walk(policy, False)
    followers = [m for m in on if not m.training]
    walk(policy, start)
    # a plain list attribute, not a ModuleList: the state dict and module tree stay as SB3 built them
    object.__setattr__(policy, "_mode_followers", followers)
    # the walk stays where a module has its own train() or the switch does not set the policy's own flag
    plain = any(m is policy for m in followers) and all(type(m).train is torch.nn.Module.train for m in followers)

    def set_training_mode(self, mode: bool) -> None:
        if self.training == mode:
            return
        if not plain:
            walk(self, mode)
            return
        for m in self._mode_followers:
            m.training = mode

    policy.set_training_mode = types.MethodType(set_training_mode, policy)


class _InfosCopiedByDict(list):
    """DummyVecEnv's info buffer, whose deep copy (SB3 takes one every step) copies each info dict, not its
    values: the envs build new info dicts and arrays every step (``Task.info``: "new arrays every call, as
    Gymnasium asks"), and every wrapper here assigns keys rather than changing a value in place."""

    def __deepcopy__(self, memo):
        return [dict(info) for info in self]


class _ObsCopiedByArray(dict):
    """DummyVecEnv's observation buffer (keys to arrays), whose deep copy copies each array with ``np.copy``."""

    def __deepcopy__(self, memo):
        return {k: np.copy(v) for k, v in self.items()}


@functools.cache
def _one_row_statistics() -> type:
    """``RunningMeanStd`` with the moments of a single row written out: ``np.mean`` over one row is that row
    and ``np.var`` is ``(x - x) ** 2`` (zero, or NaN where x is not finite), in the row's dtype, as numpy
    computes them; more rows take SB3's own update. It pickles and copies as SB3's own class, so a saved
    ``vecnormalize.pkl`` loads without robustarms. Built on first use: SB3 is imported only when training."""
    from stable_baselines3.common.running_mean_std import RunningMeanStd

    class OneRowRunningMeanStd(RunningMeanStd):
        def update(self, arr: np.ndarray) -> None:
            if arr.shape[0] != 1:
                super().update(arr)
                return
            row = arr[0]
            d = row - row
            self.update_from_moments(row, d * d, 1)

        def __reduce_ex__(self, protocol):
            # the stdlib's reconstructor: pickle refuses __newobj__ with a class other than the object's
            return copyreg._reconstructor, (RunningMeanStd, object, None), dict(vars(self))

    return OneRowRunningMeanStd


def lean_bookkeeping(venv) -> None:
    """Apply the VecEnv speed-ups to the training VecEnv chain ``venv`` (``venv`` and the VecEnvs it wraps):
    DummyVecEnv's per-step deep copies (:class:`_InfosCopiedByDict`, :class:`_ObsCopiedByArray`) and
    VecNormalize's one-row statistics (:func:`_one_row_statistics`). Nothing saved changes: the VecEnv is not
    pickled, and the statistics pickle as SB3's ``RunningMeanStd``."""
    from stable_baselines3.common.running_mean_std import RunningMeanStd
    from stable_baselines3.common.vec_env import DummyVecEnv, VecEnvWrapper, VecNormalize

    v = venv
    while True:
        if isinstance(v, VecNormalize):
            for rms in (vars(v).get("obs_rms"), vars(v).get("ret_rms")):  # obs_rms only with norm_obs
                if type(rms) is RunningMeanStd:  # a dict of them (dict observations) keeps SB3's
                    rms.__class__ = _one_row_statistics()
        if isinstance(v, DummyVecEnv):
            v.buf_infos = _InfosCopiedByDict(v.buf_infos)
            v.buf_obs = _ObsCopiedByArray(v.buf_obs)
        if not isinstance(v, VecEnvWrapper):
            return
        v = v.venv


def apply_all(model, venv) -> None:
    """Every speed-up here, on a model and its training VecEnv chain: what ``train`` runs, new or resumed, and what
    ``train_steps_per_s`` (train/bench.py) measures, so the bench times the code that trains."""
    multi_tensor_updates(model)
    mode_switch_when_changed(model.policy)
    lean_bookkeeping(venv)
