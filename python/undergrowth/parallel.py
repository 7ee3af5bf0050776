"""One task per sequence, run serially, in local processes (``workers``) or on Ray.

``map_tasks(fn, items)`` returns ``[fn(x) for x in items]`` in order whichever way it runs, so
a parallel evaluation or labelling job gives the same report as the serial one. ``fn`` must be
a module-level function and its items and results picklable.

Ray is the optional ``cluster`` extra (``pip install 'undergrowth[cluster]'``): ``ray="local"``
starts a local instance with ``workers`` CPUs (or all), ``ray="auto"`` joins the running
cluster, any other string is a cluster address (``ray://host:10001``).
"""

from __future__ import annotations

import logging
import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import Any, TypeVar

log = logging.getLogger(__name__)

__all__ = ["map_tasks"]

T = TypeVar("T")
R = TypeVar("R")

_RAY_HINT = "Ray is not installed: pip install 'undergrowth[cluster]'  (or: pip install ray)"


def _ray():
    try:
        import ray
    except ImportError:
        raise ImportError(_RAY_HINT) from None
    return ray


def map_tasks(
    fn: Callable[[T], R], items: Sequence[T], workers: int = 1, ray: str | None = None
) -> list[R]:
    """``[fn(x) for x in items]``, computed serially, by ``workers`` processes or on Ray."""
    if workers < 1:
        raise ValueError(f"workers: must be >= 1, got {workers}")
    items = list(items)
    if ray:
        return _on_ray(fn, items, workers, ray)
    if workers == 1 or len(items) <= 1:
        return [fn(x) for x in items]
    ctx = multiprocessing.get_context("spawn")  # no fork of a process holding C++ state
    with ProcessPoolExecutor(max_workers=min(workers, len(items)), mp_context=ctx) as pool:
        return list(pool.map(fn, items))


def _on_ray(fn: Callable[[Any], Any], items: list[Any], workers: int, address: str) -> list:
    ray = _ray()
    started = False
    if not ray.is_initialized():
        if address == "local":
            ray.init(num_cpus=workers if workers > 1 else None, include_dashboard=False,
                     log_to_driver=False, configure_logging=False)  # fmt: skip
        else:
            ray.init(address=address, log_to_driver=False, configure_logging=False)
        started = True
    try:
        task = ray.remote(fn)
        log.info("ray: %d tasks on %s", len(items), ray.cluster_resources())
        return ray.get([task.remote(x) for x in items])
    finally:
        if started:
            ray.shutdown()
