"""Episode videos: the arm rendered offscreen, the reference as a translucent ghost arm, and an overlay.

:func:`record` runs one seeded episode of a policy on a single env and renders every ``k``-th control
step (``k`` = the control steps per video frame at ``fps``) from the model's ``top`` camera: the arm
as simulated, the reference pose q_ref drawn into the same scene as a translucent blue ghost (its
geoms added with ``mjv_addGeoms`` from a second ``MjData``, so the simulation is not touched), and a
text overlay with the time, the phase, the controlled joints' errors and which joints are braked.
:func:`write_mp4` encodes frames as H.264 MP4 through imageio-ffmpeg (its wheel ships ffmpeg: nothing
is downloaded), and :func:`grid` tiles several policies' frames of one episode side by side.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

GHOST_RGBA = (1.0, 0.55, 0.1, 0.45)  # orange: the arm itself is blue
SIZE = (480, 360)  # width, height (even: H.264 in yuv420p)


def check_video() -> None:
    """Refuse, before any episode runs, a video that cannot be made here: no imageio-ffmpeg, or no
    offscreen OpenGL context (MUJOCO_GL=egl or osmesa and its libraries)."""
    from robustarms.environment import check_rendering
    from robustarms.extras import require

    require("video", "--video")
    check_rendering("rgb_array")
    import mujoco

    try:
        renderer = mujoco.Renderer(mujoco.MjModel.from_xml_string("<mujoco/>"), 16, 16)
        renderer.close()
    except Exception as e:  # noqa: BLE001 - any failure to open a GL context is the same refusal
        raise ValueError(f"--video: no offscreen OpenGL context here ({type(e).__name__}: {e}); set MUJOCO_GL=egl "
                         f"(Debian: libegl1 libegl-mesa0 libgl1-mesa-dri) or MUJOCO_GL=osmesa") from None


def check_fps(fps) -> float:
    """``fps`` as a number in (0, 240], or a ValueError naming it."""
    if isinstance(fps, bool) or not isinstance(fps, (int, float, np.integer, np.floating)) or not 0 < fps <= 240:
        raise ValueError(f"--fps must be a number in (0, 240], found {fps!r}")
    return float(fps)


def _overlay(image: np.ndarray, lines: list[str]) -> np.ndarray:
    from PIL import Image, ImageDraw

    img = Image.fromarray(image)
    draw = ImageDraw.Draw(img)
    draw.rectangle([0, 0, img.width, 14 * len(lines) + 6], fill=(0, 0, 0))
    for i, line in enumerate(lines):
        draw.text((6, 4 + 14 * i), line, fill=(255, 255, 255))
    return np.asarray(img)


def record(env_id: str, policy, seed: int = 0, env_kwargs: dict | None = None, fps: float = 30.0,
           size: tuple[int, int] = SIZE, title: str = "", progress=None) -> np.ndarray:
    """Frames (F, H, W, 3) uint8 of one episode of ``policy`` (SB3's ``predict``) on ``env_id``.

    A frame is drawn at the episode's first observation and after every ``k``-th control step,
    k = max(1, round(1 / (fps · dt))), so F = 1 + ⌊steps / k⌋. ``progress`` (tqdm-like) gets one update a step.
    """
    import mujoco

    env = gym.make(env_id, **(env_kwargs or {}))
    u = env.unwrapped
    width, height = size
    model = u.model
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    renderer = mujoco.Renderer(model, height, width)
    ghost = mujoco.MjData(model)
    option, perturb = mujoco.MjvOption(), mujoco.MjvPerturb()
    k = max(1, round(1.0 / (fps * u.dt)))
    sl, n = u.obs_slices, u.n
    frames = []

    def frame(obs, t):
        renderer.update_scene(u.data, camera="top")
        # Mesa's software EGL here: 113 ms a 480 x 360 frame with shadows, 32 ms without
        renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        ghost.qpos[:] = obs[sl["q_ref"]]
        mujoco.mj_forward(model, ghost)
        scene = renderer.scene
        first = scene.ngeom
        mujoco.mjv_addGeoms(model, ghost, option, perturb, mujoco.mjtCatBit.mjCAT_DYNAMIC, scene)
        for g in range(first, scene.ngeom):
            scene.geoms[g].rgba[:] = GHOST_RGBA
        image = renderer.render()
        ctrl, locked = obs[sl["controlled"]] > 0.5, obs[sl["locked"]] > 0.5
        err = np.degrees(obs[sl["q"]] - obs[sl["q_ref"]])
        # ASCII only: PIL's built-in font has no degree sign
        lines = [f"{title}  t = {t:5.2f} s  phase {int(obs[sl['phase']][0]) + 1}/{len(u.plan)}",
                 "error (deg) " + "  ".join(f"q{j + 1} {err[j]:+7.3f}" if ctrl[j] else f"q{j + 1}    free" for j in range(n)),
                 "braked: " + (", ".join(f"q{j + 1}" for j in range(n) if locked[j]) or "none")
                 + "   ghost: the reference"]
        frames.append(_overlay(image, lines))

    try:
        obs, _ = env.reset(seed=seed)
        frame(obs, 0.0)
        done, steps = False, 0
        while not done:
            action, _ = policy.predict(obs, deterministic=True)
            obs, _, term, trunc, info = env.step(action)
            steps += 1
            done = term or trunc
            if steps % k == 0:
                frame(obs, info["time"])
            if progress is not None:
                progress.update(1)
    finally:
        renderer.close()
        env.close()
    return np.stack(frames)


def grid(videos: dict[str, np.ndarray], columns: int | None = None) -> np.ndarray:
    """Several policies' frames of one episode tiled in a grid (row-major), each at half size; a shorter
    video (a diverged episode) holds its last frame."""
    names = list(videos)
    columns = columns or math.ceil(math.sqrt(len(names)))
    rows = math.ceil(len(names) / columns)
    length = max(len(v) for v in videos.values())
    tiles = {k: v[:, ::2, ::2] for k, v in videos.items()}
    h, w = next(iter(tiles.values())).shape[1:3]
    out = np.zeros((length, rows * h, columns * w, 3), np.uint8)
    for i, name in enumerate(names):
        v = tiles[name]
        r, c = divmod(i, columns)
        padded = np.concatenate([v, np.repeat(v[-1:], length - len(v), axis=0)]) if len(v) < length else v
        out[:, r * h:(r + 1) * h, c * w:(c + 1) * w] = padded
    return out


def write_mp4(path: str, frames: np.ndarray, fps: float = 30.0) -> None:
    """Encode ``frames`` (F, H, W, 3) uint8 as H.264 MP4 (yuv420p: plays in browsers) at ``path``, through a
    temporary file renamed over it (no half-written video is left)."""
    import os
    import tempfile

    import imageio_ffmpeg

    F, H, W, _ = frames.shape
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".mp4", dir=folder)
    os.close(fd)
    try:
        writer = imageio_ffmpeg.write_frames(tmp, (W, H), fps=fps, codec="libx264", pix_fmt_out="yuv420p",
                                             macro_block_size=2, quality=7, ffmpeg_log_level="error")
        writer.send(None)
        for f in frames:
            writer.send(np.ascontiguousarray(f))
        writer.close()
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp's 0600 would make the video private
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def read_mp4(path: str) -> np.ndarray:
    """Frames (F, H, W, 3) uint8 of an MP4 (for tests and checks)."""
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(path)
    meta = reader.__next__()
    W, H = meta["size"]
    return np.stack([np.frombuffer(b, np.uint8).reshape(H, W, 3) for b in reader])
