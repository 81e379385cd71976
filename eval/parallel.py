"""Run independent jobs in parallel and yield their results as they finish: on a local process pool
or as Ray tasks. The leaderboard's (env, policy) pairs and the sweep's train-and-evaluate jobs use it.
"""

from __future__ import annotations

import os
from typing import Callable, Iterable

BACKENDS = ("local", "ray")


def run_jobs(fn: Callable, jobs: list, backend: str = "local", workers: int | None = None,
             address: str | None = None) -> Iterable:
    """``fn(job)`` for every job, yielded as each finishes. ``local``: this process when one worker is
    asked for (what it registered is there), else a spawned process pool; ``ray``: Ray tasks on the
    cluster at ``address`` (default: a local instance), one CPU each."""
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; valid: {', '.join(BACKENDS)}")
    workers = max(1, min(workers or os.cpu_count() or 1, len(jobs) or 1))
    return _ray(fn, jobs, address, workers) if backend == "ray" else _local(fn, jobs, workers)


def check_ray() -> None:
    """Refuse the ray backend, before any work, where Ray is not installed."""
    try:
        import ray  # noqa: F401
    except ImportError as e:
        raise ValueError("the ray backend needs the distributed extra: pip install 'robustarms[distributed]'") from e


def _ignore_sigint() -> None:
    """Workers leave Ctrl-C to the parent, which stops them (no traceback from every worker)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def share_cores(threads: int) -> None:
    """Use ``threads`` threads in this process for the physics rollout and torch: a worker's share of
    the cores (oversubscribed, two leaderboard workers with two threads each ran a pair 15-20 % slower)."""
    import robustarms.envs.batched as batched

    batched.DEFAULT_THREADS = threads
    try:
        import torch
    except ImportError:  # pragma: no cover - torch comes with the rl extra
        return
    torch.set_num_threads(threads)


def die_with_parent(parent: int) -> None:
    """End this worker when its parent ends, however it ends (SIGKILL included, where no handler of the
    parent runs): Linux's parent-death signal, and a thread watching the parent's pid (other systems,
    and a parent that ended before the signal was set). Without it a killed leaderboard left its
    workers (~430 MB each) blocked on the pipe for minutes."""
    import ctypes
    import threading
    import time

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, 9)  # PR_SET_PDEATHSIG, SIGKILL
    except (OSError, AttributeError):  # pragma: no cover - not Linux: the watcher alone
        pass

    def watch():
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, name="die-with-parent", daemon=True).start()


def _worker_init(threads: int, parent: int) -> None:
    die_with_parent(parent)
    _ignore_sigint()
    share_cores(threads)


def _sharing(fn, threads, job):
    share_cores(threads)
    return fn(job)


def _local(fn, jobs, workers):
    if workers == 1:
        for job in jobs:
            yield fn(job)
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    # spawn, not fork: a forked child inherits mujoco.rollout's thread pool without its threads and hangs
    threads = max(1, (os.cpu_count() or 1) // workers)
    pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"), initializer=_worker_init,
                               initargs=(threads, os.getpid()))
    try:
        for f in as_completed([pool.submit(fn, j) for j in jobs]):
            yield f.result()
    except BaseException:  # Ctrl-C (or a failed job): drop the queue and stop the running jobs now
        for p in list(getattr(pool, "_processes", {}).values()):
            p.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()


def _ray(fn, jobs, address, workers):
    check_ray()
    import ray

    started = not ray.is_initialized()
    if started:
        ray.init(address=address, num_cpus=None if address else workers, include_dashboard=False,
                 log_to_driver=False, ignore_reinit_error=True)
    try:
        task = ray.remote(num_cpus=1)(_sharing)  # one CPU each: one thread each
        pending = [task.remote(fn, 1, j) for j in jobs]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield ray.get(done[0])
    finally:
        if started:
            ray.shutdown()
