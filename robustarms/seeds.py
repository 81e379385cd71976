"""The seed protocol (docs/seeds.md): three disjoint ranges of seeds, one per use.

| range | seeds | used by |
|---|---|---|
| ``TRAIN`` | 0 – 999 999 | a training run's ``--seed`` (its network's initialisation and its envs' random stream) |
| ``VALIDATION`` | 1 000 000 – 1 999 999 | every choice: learning curves and checkpoints, A/B of recipes, ``robustarms tune`` |
| ``TEST`` | 2 000 000 – 2 999 999 | the leaderboard alone: no choice is ever made on these |

An episode seed is what ``env.reset(seed=...)`` takes: it fixes the episode's load, disturbance and
start. A training run reseeds its envs once from its ``--seed`` and then draws every later episode
from their own random streams, so training sees only episodes of ``TRAIN``-range streams; the other two
ranges are reset seeds far above every training seed.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SeedRange:
    """The seeds ``start, start + 1, …, stop − 1`` and what they are for."""

    name: str
    start: int
    stop: int
    use: str

    def __contains__(self, seed) -> bool:
        return self.start <= seed < self.stop

    def seeds(self, n: int, offset: int = 0) -> list[int]:
        """``n`` consecutive seeds from ``start + offset``; refused if they leave the range."""
        first = self.start + offset
        if offset < 0 or n < 0 or first + n > self.stop:
            raise ValueError(f"{n} {self.name} seeds from offset {offset} leave the {self.name} range "
                             f"[{self.start}, {self.stop})")
        return list(range(first, first + n))

    def check(self, first: int, last: int, what: str) -> None:
        """Refuse ``what`` (its seeds ``first`` … ``last``) unless every one lies in this range."""
        if first not in self or last not in self:
            raise ValueError(f"{what} uses seeds {first} … {last}, outside the {self.name} range "
                             f"[{self.start}, {self.stop}) ({self.use}); docs/seeds.md has the protocol")


TRAIN = SeedRange("train", 0, 1_000_000, "training runs' --seed")
VALIDATION = SeedRange("validation", 1_000_000, 2_000_000, "every choice: learning curves, checkpoints, A/B, tuning")
TEST = SeedRange("test", 2_000_000, 3_000_000, "the leaderboard alone")
RANGES = (TRAIN, VALIDATION, TEST)


def range_of(seed: int) -> SeedRange | None:
    """The range holding ``seed`` (None above them all)."""
    return next((r for r in RANGES if seed in r), None)


RECIPE_SEEDS = 5  # a learned leaderboard row is a recipe trained from at least this many --seed values
