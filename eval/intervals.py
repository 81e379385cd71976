"""95 % intervals and the interquartile mean of the leaderboard's numbers (docs/seeds.md).

| name | what |
|---|---|
| :func:`iqm` | interquartile mean: the mean of the middle half (``scipy.stats.trim_mean(x, 0.25)``, rliable's IQM) |
| :func:`percentile_interval` | the (α/2, 1 − α/2) quantiles of bootstrap replicates |
| :func:`wilson` | Wilson's score interval of a success fraction (k of n) |
| :func:`episode_indices` | bootstrap resamples of episodes, ``(R, E)`` |
| :func:`stratified_indices` | resamples of seeds and, within each, of episodes, ``(R, S)`` and ``(R, S, E)`` |

Every resample is drawn batch first (one array of indices, no loop over replicates), from a seeded
generator, so an interval is reproducible. Why the percentile bootstrap and not BCa: its replicates
are the statistic itself on resampled episodes, so one code path serves means, maxima, medians and
IQMs; on 30 normal episodes its 95 % interval of a mean covers the truth 93–95 % of the time
(``tests/test_intervals.py`` measures it). A bootstrap of a fraction that is 0 or 1 in every episode
has no spread at all; the success rate's interval is therefore also never narrower than Wilson's.
"""

from __future__ import annotations

import numpy as np
from scipy import stats

from .metrics import columns

CONFIDENCE = 0.95
RESAMPLES = 2000
# the leaderboard numbers that get <metric>_lo and <metric>_hi columns: every metric of the table (the
# robustness categories are the parts of robustness_score, which has its own)
INTERVAL_METRICS = columns()


def iqm(x: np.ndarray, axis: int = -1) -> np.ndarray:
    """Interquartile mean along ``axis``: ``trim_mean(x, 0.25)`` (the lowest and highest quarter dropped,
    ``floor(n/4)`` values each side; the mean itself below 4 values)."""
    return stats.trim_mean(np.asarray(x, float), 0.25, axis=axis)


def percentile_interval(replicates: np.ndarray, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The central ``confidence`` interval of ``replicates`` (NaNs dropped; NaN, NaN without any)."""
    r = np.asarray(replicates, float)
    r = r[~np.isnan(r)]
    if not len(r):
        return float("nan"), float("nan")
    a = (1 - confidence) / 2
    lo, hi = np.quantile(r, [a, 1 - a])
    return float(lo), float(hi)


def wilson(k: float, n: float, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Wilson's score interval of k successes in n trials (NaN, NaN for n = 0)."""
    if n <= 0:
        return float("nan"), float("nan")
    z = stats.norm.ppf(0.5 + confidence / 2)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return float(max(0.0, centre - half)), float(min(1.0, centre + half))


def episode_indices(rng: np.random.Generator, episodes: int, resamples: int = RESAMPLES) -> np.ndarray:
    """``(resamples, episodes)`` indices drawn with replacement."""
    return rng.integers(0, episodes, size=(resamples, episodes))


def stratified_indices(rng: np.random.Generator, seeds: int, episodes: int,
                       resamples: int = RESAMPLES) -> tuple[np.ndarray, np.ndarray]:
    """Seeds drawn with replacement ``(R, S)``, and for each drawn seed its episodes drawn with
    replacement ``(R, S, E)``: the two-level (stratified) bootstrap of runs × episodes."""
    return (rng.integers(0, seeds, size=(resamples, seeds)),
            rng.integers(0, episodes, size=(resamples, seeds, episodes)))


def _take(per_episode: dict, idx: np.ndarray) -> dict:
    """Every per-episode array of ``per_episode`` at the episode indices ``idx`` (any shape)."""
    return {k: np.asarray(v)[idx] for k, v in per_episode.items()}


def episode_intervals(per_episode: dict, seed: int = 0, resamples: int = RESAMPLES,
                      confidence: float = CONFIDENCE) -> dict[str, tuple[float, float]]:
    """The 95 % interval of each number :func:`~robustarms.eval.metrics.reduce_episodes` makes of one
    policy's episodes: the percentile bootstrap over episodes; the success rate's also spans Wilson's."""
    from .metrics import reduce_episodes

    n = len(per_episode["success"])
    replicates = reduce_episodes(_take(per_episode, episode_indices(np.random.default_rng(seed), n, resamples)))
    out = {k: percentile_interval(v, confidence) for k, v in replicates.items()}
    out["success_rate"] = _widened(out["success_rate"], wilson(float(np.sum(per_episode["success"])), n, confidence))
    return out


def _widened(a: tuple[float, float], b: tuple[float, float]) -> tuple[float, float]:
    return (float(np.nanmin([a[0], b[0]])), float(np.nanmax([a[1], b[1]])))


def suite_intervals(success: np.ndarray, finals: np.ndarray, sizes: list[int], seed: int = 0,
                    resamples: int = RESAMPLES, confidence: float = CONFIDENCE) -> dict[str, tuple[float, float]]:
    """The robustness suite's intervals: its episodes resampled within each category (``sizes``: the
    categories' episode counts, in order), ``robustness_score`` the mean of the category means and
    ``robustness_error_deg`` the median final error of each resample."""
    rng = np.random.default_rng(seed)
    starts = np.cumsum([0] + list(sizes))[:-1]
    idx = [a + rng.integers(0, n, size=(resamples, n)) for a, n in zip(starts, sizes, strict=True)]
    score = np.mean([np.asarray(success, float)[i].mean(axis=1) for i in idx], axis=0)
    error = np.median(np.asarray(finals, float)[np.concatenate(idx, axis=1)], axis=1)
    pooled = wilson(float(np.sum(success)), len(success), confidence)  # a suite of all successes is not a point
    return {"robustness_score": _widened(percentile_interval(score, confidence), pooled),
            "robustness_error_deg": percentile_interval(error, confidence)}


def recipe_estimates(per_seed: list[dict], scalars: list[dict] | None = None, seed: int = 0,
                     resamples: int = RESAMPLES, confidence: float = CONFIDENCE) -> dict[str, tuple[float, float, float]]:
    """A recipe's numbers from its seeds: metric → (IQM over seeds, lo, hi).

    ``per_seed``: each seed's per-episode arrays (the same E episodes for every seed); a seed's number is
    :func:`~robustarms.eval.metrics.reduce_episodes` of its episodes, the recipe's the IQM over seeds,
    its interval the stratified bootstrap (seeds, then episodes within each). ``scalars``: per seed,
    numbers that are one value a seed (``l2_gain_worst``, the robustness columns): IQM over seeds,
    bootstrap over seeds alone. The success rate's interval also spans Wilson's of the pooled episodes."""
    from .metrics import reduce_episodes

    rng = np.random.default_rng(seed)
    S, E = len(per_seed), len(per_seed[0]["success"])
    if any(len(p["success"]) != E for p in per_seed):
        raise ValueError(f"every seed of a recipe is scored on the same episodes; found {[len(p['success']) for p in per_seed]}")
    stacked = {k: np.stack([np.asarray(p[k]) for p in per_seed]) for k in per_seed[0]}  # (S, E)
    point = {k: float(iqm(v)) for k, v in reduce_episodes(stacked).items()}  # (S,) → IQM
    si, ei = stratified_indices(rng, S, E, resamples)
    resampled = {k: v[si[..., None], ei] for k, v in stacked.items()}  # (R, S, E)
    out = {k: (point[k], *percentile_interval(iqm(v), confidence)) for k, v in reduce_episodes(resampled).items()}
    k, n = float(stacked["success"].sum()), S * E
    out["success_rate"] = (out["success_rate"][0], *_widened(out["success_rate"][1:], wilson(k, n, confidence)))
    for name in (scalars[0] if scalars else {}):
        x = np.array([s[name] for s in scalars], float)
        out[name] = (float(iqm(x)), *percentile_interval(iqm(x[si]), confidence))
    return out
