"""``robustarms compare``: several policies on the same seeds of one environment — table, CSV, figures."""

from __future__ import annotations

import math
import os

from tqdm.auto import tqdm

from robustarms.baselines import policy_names
from robustarms.envs.task_spec import TaskSpec

from . import results
from .commands import DEFAULT_ENV
from .evaluate import check_episodes, tracking_and_l2
from .load_policy import load_policy
from .metrics import aggregate, columns, episode_metrics
from .plots import episode_figure, error_figure
from .provenance import utc_now, version
from .robustness import CATEGORY_COLUMNS, robustness_suite
from .worst_case import worst_case_gain

TABLE = columns()  # every metric of the table


def compare(env_id: str = DEFAULT_ENV, policies=None, episodes: int = 5, seed: int = 0,
            out: str = "compare", env_kwargs: dict | None = None, full: bool = False, progress: bool = True,
            force: bool = False, video: bool = False, fps: float = 30.0) -> dict:
    """Run every policy on episodes with seeds ``seed, …, seed + episodes − 1``; write, into
    ``out/<env>/`` (``compare/UArmII-AAA-v1/``), ``compare.csv``, ``<policy>.png`` (episode ``seed``:
    positions and references, velocities, torques, disturbances, phases marked) and ``errors.png`` (the
    tracking errors overlaid). The files of an earlier comparison in that folder (``files.txt``) are
    removed first, so no figure of a policy that is not in this comparison is left beside them.
    ``full`` adds the worst-case L2 gain and the robustness suite. ``policies`` default: the
    registry's default policies defined on ``env_id``. ``video`` adds ``<policy>.mp4`` (episode ``seed``
    rendered, :mod:`.video`) and, with several policies, ``side_by_side.mp4``. Returns
    ``{"rows": [...], "files": [...]}``."""
    task = TaskSpec.make(env_id, **dict(env_kwargs or {}))  # the id and its keywords, checked once, before any work
    if video:
        from .video import check_fps, check_video

        check_video()
        fps = check_fps(fps)
    policies = policy_names(default=True, env_id=task) if policies is None else policies
    episodes = check_episodes(episodes)
    loaded = [load_policy(p, task, force) for p in policies]  # every name/path is checked before any work
    if not loaded:
        raise ValueError("compare needs at least one policy")
    out = os.path.join(out, env_id.split("/")[-1])
    records, files = {}, []
    seen = {}
    for pol in loaded:  # two models with one name (two "ppo" runs) get distinct rows and figures
        seen[pol.name] = seen.get(pol.name, 0) + 1
        if seen[pol.name] > 1:
            pol.name = f"{pol.name}-{seen[pol.name]}"
    rows = [_row(task, pol, episodes, seed, full, records) for pol in
            tqdm(loaded, desc="policies", unit="policy", disable=not progress)]
    _remove_earlier(out)
    for pol in loaded:
        rec = records[pol.name]
        short = env_id.split("/")[-1]
        files.append(episode_figure(rec, 0, f"{short}, {pol.name}, seed {seed}, load ε = {rec['load'][0]:.2f}",
                                    os.path.join(out, f"{_safe(pol.name)}.png"), plan=task.plan))
    files.append(error_figure(records, 0, f"{env_id.split('/')[-1]}: tracking error, seed {seed}",
                              os.path.join(out, "errors.png"), plan=task.plan))
    if video:
        files += _videos(task, loaded, seed, out, fps, progress)
    csv_path = os.path.join(out, "compare.csv")
    results.atomic_write(csv_path, results.to_csv(rows))
    files.insert(0, csv_path)
    results.atomic_write(os.path.join(out, "files.txt"), "".join(os.path.basename(f) + "\n" for f in files))
    return {"rows": rows, "files": files}


def _videos(task: TaskSpec, loaded, seed: int, out: str, fps: float, progress: bool) -> list[str]:
    """One MP4 per policy of episode ``seed``, and all of them tiled in ``side_by_side.mp4``."""
    from .video import grid, record, write_mp4

    videos, files = {}, []
    with tqdm(total=task.episode_steps * len(loaded), desc="video", unit="step", disable=not progress, leave=False) as bar:
        for pol in loaded:
            videos[pol.name] = record(task.env_id, pol, seed, task.chosen, fps, title=pol.name, progress=bar)
            files.append(os.path.join(out, f"{_safe(pol.name)}.mp4"))
            write_mp4(files[-1], videos[pol.name], fps)
    if len(videos) > 1:
        files.append(os.path.join(out, "side_by_side.mp4"))
        write_mp4(files[-1], grid(videos), fps)
    return files


def _remove_earlier(out: str) -> None:
    """Remove the files an earlier comparison listed in ``out/files.txt`` (and nothing else)."""
    listing = os.path.join(out, "files.txt")
    if not os.path.exists(listing):
        return
    with open(listing, encoding="utf-8") as f:
        names = [line.strip() for line in f if line.strip()]
    for name in names:
        path = os.path.join(out, os.path.basename(name))
        if os.path.isfile(path):
            os.remove(path)
    os.remove(listing)


def _row(task: TaskSpec, pol, episodes: int, seed: int, full: bool, records: dict) -> dict:
    """One policy's compare row (its episodes' record kept in ``records`` for the figures)."""
    rec, gain = tracking_and_l2(task, pol, [seed + i for i in range(episodes)])
    row = {"env_id": task.env_id, "policy": pol.name, "kind": pol.kind, "seed": seed, **aggregate(episode_metrics(rec))}
    row["l2_gain"] = gain
    worst = worst_case_gain(task, pol, seed=seed)["gain"] if full else math.nan
    row["l2_gain_worst"] = max(worst, row["l2_gain"]) if full else math.nan
    rob = robustness_suite(task, pol, seed=seed) if full else {}
    for c in ("robustness_score",) + CATEGORY_COLUMNS + ("robustness_error_deg",):
        row[c] = rob.get(c, math.nan)
    row.update(version=version(), created_at=utc_now())
    records[pol.name] = rec
    return row


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def format_table(rows: list[dict], columns=TABLE) -> str:
    widths = [max(12, len(c) + 2) for c in columns]
    head = f"{'policy':<14}" + "".join(f"{c:>{w}}" for c, w in zip(columns, widths, strict=True))
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(f"{r['policy']:<14}" + "".join(f"{_num(r.get(c)):>{w}}" for c, w in zip(columns, widths, strict=True)))
    return "\n".join(lines)


def _num(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    return f"{v:.4g}" if isinstance(v, float) else str(v)
