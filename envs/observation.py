"""The flat observation vector of an n-joint arm, named: :class:`ObsLayout` and the block indices the
compiled kernels use (``row[Q_REF * n + j]`` is joint j's reference angle), so that nothing reads an
observation by bare index arithmetic.

Layout: seven n-wide blocks ``q, qd, q_ref, qd_ref, qdd_ref`` (rad, rad/s, rad/s²), the ``controlled``
and ``locked`` joint masks (0/1), then two scalars: the phase index (at ``PHASE * n``) and the phase's
progress in [0, 1] (at ``PHASE * n + 1``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

OBS_FIELDS = ("q", "qd", "q_ref", "qd_ref", "qdd_ref", "controlled", "locked", "phase", "progress")
# block indices: field k of the seven n-wide blocks starts at k * n; PHASE * n is the phase index
Q, QD, Q_REF, QD_REF, QDD_REF, CONTROLLED, LOCKED, PHASE = range(8)
BLOCKS = 7  # n-wide blocks before the two scalars


@dataclass(frozen=True)
class ObsLayout:
    """Where each quantity sits in the flat observation vector of an n-joint arm.

    ``q, qd, q_ref, qd_ref, qdd_ref`` (rad, rad/s, rad/s²), the ``controlled`` and ``locked`` joint
    masks (0/1), then the phase index and the phase's progress in [0, 1].
    """

    n: int

    @classmethod
    def of_size(cls, size: int) -> "ObsLayout":
        """The layout of an observation of ``size`` entries (7n + 2)."""
        if size < BLOCKS + 2 or (size - 2) % BLOCKS:
            raise ValueError(f"an arm's observation has 7n + 2 entries (n joints), found {size}")
        return cls((size - 2) // BLOCKS)

    @property
    def size(self) -> int:
        return BLOCKS * self.n + 2

    @cached_property
    def slices(self) -> dict[str, slice]:
        """Field name → its slice (computed once per layout: the task reads it every step)."""
        n = self.n
        out = {f: slice(i * n, (i + 1) * n) for i, f in enumerate(OBS_FIELDS[:BLOCKS])}
        out["phase"] = slice(PHASE * n, PHASE * n + 1)
        out["progress"] = slice(PHASE * n + 1, PHASE * n + 2)
        return out

    def span(self, first: str, last: str) -> slice:
        """The contiguous fields ``first`` … ``last`` (``span("q_ref", "qdd_ref")``: the whole reference)."""
        s = self.slices
        return slice(s[first].start, s[last].stop)

    def split(self, obs) -> dict[str, np.ndarray]:
        """Views of a single ``(size,)`` or batched ``(B, size)`` observation by field name."""
        obs = np.asarray(obs)
        if obs.ndim not in (1, 2) or obs.shape[-1] != self.size:
            raise ValueError(f"observation: expected shape ({self.size},) or (B, {self.size}) for a "
                             f"{self.n}-joint arm but found {obs.shape}")
        return {k: obs[..., s] for k, s in self.slices.items()}
