"""Lin & Brandt's robust LQR: the paper's gain, and the SCARA regulation of Figs. 2–4."""

import gymnasium as gym
import numpy as np
import pytest

import robustarms.envs  # noqa: F401
from robustarms.baselines import PAPER_P, lin_brandt_design, make_policy
from robustarms.eval.rollout import run_episode, tracking_summary


def test_paper_gain_from_paper_P():
    G = lin_brandt_design(PAPER_P)
    np.testing.assert_allclose(G[:, :2], np.eye(2), atol=1e-9)  # u = −x1 − …
    np.testing.assert_allclose(G[:, 2:], [[14.8038, 1.3591], [1.3591, 2.8553]], atol=5e-5)


def test_bad_P():
    with pytest.raises(ValueError, match=r"expected a \(2n, 2n\) matrix"):
        lin_brandt_design(np.eye(3))
    with pytest.raises(ValueError, match="positive semi-definite"):
        lin_brandt_design(-np.eye(4))


def test_scara_regulation_is_robust_to_the_load():
    trajectories = {}
    for eps in (0.0, 0.5, 1.0):
        env = gym.make("robustarms/SCARA-v0", load=eps, disturbance="none")
        ep = run_episode(env, make_policy("lin-brandt", env), seed=0)
        assert tracking_summary(ep)["final_error_deg"] < 1.0, eps
        trajectories[eps] = np.rad2deg(ep["q"])
        t = ep["time"]
    # The paper's point: the response barely depends on the load. Measured: the three responses stay
    # within 0.95° of each other over the whole 80 s (2 % of the 60° travel); at the end within 0.002°.
    spread = max(np.abs(trajectories[a] - trajectories[b]).max() for a in trajectories for b in trajectories)
    assert spread < 1.2
    assert max(np.abs(trajectories[a][-1] - trajectories[b][-1]).max() for a in trajectories for b in trajectories) < 0.01
    q1_60s = trajectories[1.0][np.searchsorted(t, 60.0), 0]
    assert 0.5 < q1_60s < 1.5  # slow, as the paper's Fig. 2–4 and DESIGN.md §3 say (≈1° left after 60 s)
