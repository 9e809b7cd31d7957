"""Benchmark suites (``armplan bench``) from Python."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Optional, Sequence, Union

from ._armplan import bench_run as _bench_run

PathLike = Union[str, "os.PathLike[str]"]


def run(
    suite_path: PathLike,
    runs: Optional[int] = None,
    threads: Optional[int] = None,
    planners: Optional[Sequence[str]] = None,
    data: Optional[PathLike] = None,
    group: Optional[str] = None,
    shard: Optional[str] = None,
) -> List[Dict[str, Any]]:
    """Runs a benchmark suite (TOML) and returns one record per run, as the
    dicts of the JSON lines ``armplan bench`` writes (planner, robot, query,
    seed, success, time_s, path_length, ...; see docs/benchmarks.md).

    ``runs`` replaces the suite's runs per (query, planner); ``threads``
    runs at once (default: all cores); ``planners`` replaces the suite's
    list; ``data`` the data folder of its MoveIt problem sets; ``group``
    the planning group; ``shard`` ``"I/N"`` runs one shard of N. Runs
    without the GIL; Ctrl-C stops it.
    """
    lines = _bench_run(
        suite_path,
        runs=runs,
        threads=threads,
        planners=list(planners) if planners is not None else None,
        data=data,
        group=group,
        shard=shard,
    )
    return [json.loads(line) for line in lines]


__all__ = ["run"]
