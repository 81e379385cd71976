"""Episode videos: frames as the episode ran, the simulation untouched, MP4s that read back, refusals."""

import gymnasium as gym
import numpy as np
import pytest

import robustarms  # noqa: F401
from robustarms.baselines import make_policy
from robustarms.cli import main
from robustarms.eval.video import grid, read_mp4, record, write_mp4

pytest.importorskip("imageio_ffmpeg")
AAA = "robustarms/UArmII-AAA-v1"
SHORT = {"plan": [{"controlled": (0, 1, 2), "duration": 0.6, "target": (0.6, -0.4, 0.3)}], "hold_time": 0.1}


def test_frames_follow_the_episode_and_the_video_reads_back(tmp_path):
    env = gym.make(AAA, **SHORT)
    u = env.unwrapped
    frames = record(AAA, make_policy("pid", env), seed=0, env_kwargs=SHORT, fps=20.0)
    k = round(1 / (20.0 * u.dt))  # control steps per frame: 10 at 5 ms
    assert frames.shape == (1 + u.episode_steps // k, 360, 480, 3) and frames.dtype == np.uint8
    # the arm moves during the quintic: consecutive frames differ there
    moving = np.abs(frames[3].astype(int) - frames[4].astype(int)).sum()
    assert moving > 1000
    path = tmp_path / "pid.mp4"
    write_mp4(str(path), frames, fps=20.0)
    back = read_mp4(str(path))
    assert back.shape == frames.shape
    assert np.abs(back.astype(int) - frames.astype(int)).mean() < 8  # H.264 is lossy, not wrong


def test_recording_leaves_the_simulation_as_it_is():
    # the ghost arm is drawn from a second MjData: the episode's torques are those of an unrecorded run
    env = gym.make(AAA, **SHORT)
    policy = make_policy("pd", env)
    obs, _ = env.reset(seed=0)
    done, torques = False, []
    while not done:
        obs, _, term, trunc, info = env.step(policy.predict(obs)[0])
        torques.append(info["torque"])
        done = term or trunc

    class Spy:
        def __init__(self):
            self.inner, self.obs = make_policy("pd", env), []

        def predict(self, o, deterministic=True):
            self.obs.append(o)
            return self.inner.predict(o)

    spy = Spy()
    record(AAA, spy, seed=0, env_kwargs=SHORT, fps=50.0)
    replay = gym.make(AAA, **SHORT)
    o, _ = replay.reset(seed=0)
    for seen in spy.obs:
        np.testing.assert_array_equal(seen, o)
        o, *_ = replay.step(spy.inner.predict(o)[0])


def test_side_by_side_tiles_each_policy_and_holds_a_short_one():
    a = np.full((5, 8, 12, 3), 10, np.uint8)
    b = np.full((3, 8, 12, 3), 200, np.uint8)
    g = grid({"a": a, "b": b})
    assert g.shape == (5, 4, 12, 3)  # two half-size tiles in one row
    assert (g[:, :, :6] == 10).all() and (g[4, :, 6:] == 200).all()


def test_compare_video_writes_one_mp4_per_policy_and_the_grid(tmp_path):
    assert main(["compare", "--env", AAA, "--policies", "pd,pid", "--episodes", "1", "--video", "--fps", "10",
                 "--out", str(tmp_path), "--quiet", *sum([["--env-kwarg", f"{k}={v!r}"] for k, v in SHORT.items()], [])]) == 0
    folder = tmp_path / "UArmII-AAA-v1"
    for name in ("pd.mp4", "pid.mp4", "side_by_side.mp4"):
        assert len(read_mp4(str(folder / name))) == 1 + gym.make(AAA, **SHORT).unwrapped.episode_steps // 20
    assert "side_by_side.mp4" in (folder / "files.txt").read_text()


@pytest.mark.parametrize("argv, message", [
    (["eval", "--env", AAA, "--policy", "pd", "--video", "/proc/x.mp4"], r"--video '/proc/x.mp4' cannot be created"),
    (["eval", "--env", AAA, "--policy", "pd", "--video", "x.avi"], r"--video names an .mp4 file, found 'x.avi'"),
    (["compare", "--policies", "pd", "--video", "--fps", "0"], r"--fps must be a number in \(0, 240\], found 0.0"),
])
def test_bad_video_options_are_refused_before_any_work(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert __import__("re").search(message, capsys.readouterr().err)
    assert not any(tmp_path.iterdir())


def test_video_without_the_extra_names_the_install_line(monkeypatch, capsys, tmp_path):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "imageio_ffmpeg" else real(name, *a))
    assert main(["compare", "--policies", "pd", "--video", "--out", str(tmp_path / "c"), "--quiet"]) == 2
    assert "needs the video extra (imageio_ffmpeg not installed): pip install 'robustarms[video]'" in capsys.readouterr().err
    assert not (tmp_path / "c").exists()


def test_video_without_offscreen_rendering_is_refused_before_any_episode(monkeypatch, capsys, tmp_path):
    monkeypatch.setenv("MUJOCO_GL", "nope")
    assert main(["eval", "--env", AAA, "--policy", "pd", "--video", str(tmp_path / "x.mp4")]) == 2
    assert "MUJOCO_GL='nope' is not one of" in capsys.readouterr().err and not any(tmp_path.iterdir())
