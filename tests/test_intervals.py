"""The leaderboard's intervals and IQM (eval/intervals.py) against known cases."""

import numpy as np
import pytest
from scipy import stats

from robustarms.eval.intervals import episode_indices, episode_intervals, iqm, percentile_interval, recipe_estimates, wilson
from robustarms.eval.metrics import reduce_episodes


def _episodes(rms, success=None):
    """A per-episode record with the given RMS errors (the other metrics filled plausibly)."""
    rms = np.asarray(rms, float)
    ok = np.ones(len(rms), bool) if success is None else np.asarray(success, bool)
    return {"rms_error_deg": rms, "max_error_deg": 2 * rms, "final_error_deg": rms / 2, "settle_time_s": np.ones(len(rms)),
            "success": ok, "torque_rms": rms, "control_energy": rms, "l2_gain": rms}


def test_the_percentile_bootstrap_of_a_mean_covers_the_truth_near_95_percent_on_normal_data():
    rng = np.random.default_rng(0)
    datasets, n = 400, 30
    x = rng.normal(1.0, 2.0, size=(datasets, n))
    covered = 0
    for d in range(datasets):
        lo, hi = percentile_interval(x[d][episode_indices(rng, n)].mean(axis=1))
        covered += lo <= 1.0 <= hi
    # percentile bootstrap at n = 30 is slightly liberal (its width uses the n-divisor spread): ~93-95 %;
    # 400 datasets give a binomial standard error of 1.1 %
    assert 0.90 <= covered / datasets <= 0.98


def test_the_bootstrap_interval_agrees_with_scipy_s_percentile_bootstrap():
    x = np.random.default_rng(1).normal(5.0, 1.0, 30)
    ours = episode_intervals(_episodes(x), seed=3, resamples=20000)["rms_error_deg"]
    ref = stats.bootstrap((x,), np.mean, confidence_level=0.95, n_resamples=20000, method="percentile",
                          random_state=4).confidence_interval
    assert ours == pytest.approx((ref.low, ref.high), abs=0.03)  # Monte Carlo error of 20 000 resamples
    assert ours[0] < x.mean() < ours[1]


def test_wilson_interval_against_its_closed_form():
    z2 = stats.norm.ppf(0.975) ** 2
    assert wilson(30, 30) == pytest.approx((30 / (30 + z2), 1.0))  # all successes: n / (n + z²)
    assert wilson(0, 30) == pytest.approx((0.0, z2 / (30 + z2)))
    lo, hi = wilson(15, 30)
    assert lo == pytest.approx(1 - hi) and lo == pytest.approx(0.3315, abs=1e-4)  # symmetric about 1/2; the tabulated value
    assert np.isnan(wilson(0, 0)).all()


def test_a_success_rate_of_one_is_not_a_point():
    """Every bootstrap resample of 30 successes is 1.0: the interval is Wilson's, not [1, 1]."""
    lo, hi = episode_intervals(_episodes(np.ones(30)))["success_rate"]
    assert hi == 1.0 and lo == pytest.approx(wilson(30, 30)[0]) and lo < 0.9


def test_iqm_is_the_mean_of_the_middle_half_by_hand():
    assert iqm(np.array([1, 2, 3, 4, 5, 6, 7, 100])) == pytest.approx((3 + 4 + 5 + 6) / 4)
    assert iqm(np.array([50.0, 1, 3, 2, 4])) == pytest.approx((2 + 3 + 4) / 3)  # 5 seeds: one dropped each side
    assert iqm(np.array([[1.0, 2, 3, 10], [0, 0, 4, 4]])) == pytest.approx([2.5, 2.0])  # along the last axis


def test_a_recipe_s_number_is_the_iqm_over_its_seeds_of_each_seed_s_mean():
    seeds = [_episodes(np.full(30, v)) for v in (1.0, 2.0, 3.0, 4.0, 100.0)]
    est = recipe_estimates(seeds, [{"l2_gain_worst": v} for v in (1.0, 2.0, 3.0, 4.0, 5.0)])
    assert est["rms_error_deg"][0] == pytest.approx(3.0)  # IQM of 1, 2, 3, 4, 100
    assert est["max_error_deg"][0] == pytest.approx(6.0)
    assert est["l2_gain_worst"][0] == pytest.approx(3.0)
    lo, hi = est["rms_error_deg"][1:]
    # the episodes within a seed are all equal, so the whole spread is the seeds': resamples of 5 seeds
    # give IQMs from 1 (every draw seed 1) to 100; the central 95 % lies well inside and around 3
    assert 1.0 <= lo < 3.0 < hi <= 100.0


def test_the_stratified_interval_is_wider_than_one_seed_s_when_seeds_differ():
    rng = np.random.default_rng(2)
    same = [_episodes(rng.normal(1.0, 0.1, 30)) for _ in range(5)]
    apart = [_episodes(rng.normal(1.0 + 0.5 * s, 0.1, 30)) for s in range(5)]
    width = lambda est: est["rms_error_deg"][2] - est["rms_error_deg"][1]  # noqa: E731
    assert width(recipe_estimates(apart)) > 5 * width(recipe_estimates(same))


def test_reduce_episodes_is_batch_first():
    a, b = _episodes([1.0, 3.0], [True, False]), _episodes([2.0, 2.0], [False, False])
    both = {k: np.stack([a[k], b[k]]) for k in a}
    r = reduce_episodes(both)
    assert r["rms_error_deg"] == pytest.approx([2.0, 2.0]) and r["max_error_deg"] == pytest.approx([6.0, 4.0])
    assert r["success_rate"] == pytest.approx([0.5, 0.0])
    assert r["settle_time_s"][0] == 1.0 and np.isnan(r["settle_time_s"][1])  # no success: no settle time


def test_recipe_estimates_refuses_seeds_scored_on_different_episodes():
    with pytest.raises(ValueError, match="same episodes"):
        recipe_estimates([_episodes(np.ones(30)), _episodes(np.ones(29))])
