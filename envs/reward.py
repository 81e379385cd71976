"""The reward's terms, defined once: the table both the numpy and the compiled task step read.

``reward = Σ_k reward_<name_k>`` with ``reward_<name> = −<keyword> · Σ_j |x_j|^power`` of one per-step
signal ``x`` (:data:`SIGNALS`): the tracking error and its rate on the controlled joints, the normalized
action, or 1 on divergence. Each term's weight is an env keyword (validated by
:meth:`~.task_spec.TaskSpec.build`), each term is in ``info``. Adding a term over these signals is one
:class:`RewardTerm` row here and its line in the Rewards section of the domains' docstrings
(tests/test_architecture.py adds a toy one).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ERROR, ERROR_RATE, ACTION, DIVERGED = range(4)  # the per-step signals a term may weight
SIGNALS = ("error", "error_rate", "action", "diverged")


@dataclass(frozen=True)
class RewardTerm:
    """One reward term: ``info["reward_<name>"] = −weight · Σ_j |signal_j|^power`` (``power`` 1 or 2;
    the divergence signal is 1 on divergence, else 0)."""

    name: str
    keyword: str
    default: float
    signal: int
    power: int = 2
    doc: str = ""

    def __post_init__(self):
        if self.signal not in range(len(SIGNALS)) or (self.signal != DIVERGED and self.power not in (1, 2)):
            raise ValueError(f"reward term {self.name!r}: signal must be one of {SIGNALS} (by index) and power 1 or 2, "
                             f"found signal={self.signal!r}, power={self.power!r}")

    @property
    def info_key(self) -> str:
        return f"reward_{self.name}"


REWARD_TERMS: list[RewardTerm] = [
    RewardTerm("tracking", "tracking_weight", 10.0, ERROR, 2, "Σ_c (q − q_ref)² over the controlled joints (rad)"),
    RewardTerm("velocity", "velocity_weight", 0.1, ERROR_RATE, 2, "Σ_c (q̇ − q̇_ref)² over the controlled joints"),
    RewardTerm("torque", "torque_weight", 0.01, ACTION, 2, "Σ a² of the normalized action"),
    RewardTerm("divergence", "divergence_penalty", 100.0, DIVERGED, 0, "1 on divergence"),
]


def info_keys() -> tuple[str, ...]:
    """The terms' ``info`` keys, in the table's order."""
    return tuple(t.info_key for t in REWARD_TERMS)


def kernel_table(weights: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(signal, power, weight)`` per term, as the compiled step reads them."""
    return (np.array([t.signal for t in REWARD_TERMS], np.int64), np.array([t.power for t in REWARD_TERMS], np.int64),
            np.array([weights[t.name] for t in REWARD_TERMS], float))


def terms_numpy(weights: dict, e: np.ndarray, ed: np.ndarray, a: np.ndarray, diverged: np.ndarray) -> dict:
    """Every term of N instances, ``{info key: (N,)}``, from the step's signals (each (N, ·); ``diverged`` (N,))."""
    signals = {ERROR: e, ERROR_RATE: ed, ACTION: a}
    out = {}
    for t in REWARD_TERMS:
        w = weights[t.name]
        if t.signal == DIVERGED:
            out[t.info_key] = np.where(diverged, -w, 0.0)
        else:
            x = signals[t.signal]
            out[t.info_key] = -w * np.add.reduce(x**2 if t.power == 2 else np.abs(x), axis=1)
    return out
