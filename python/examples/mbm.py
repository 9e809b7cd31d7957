"""RRT-Connect on all 700 MotionBenchMaker Panda problems from Python, one
thread: solved counts and planning / post-processing times per set, the
table of `cargo run --release --example mbm` (VAMP's terms, see
../shared/benchmarks/mbm/README.md), each time measured around the Python
call.

Per problem, as examples/mbm.rs does: load the scene (spherized Panda,
group panda_arm) and the request's start and goal; skip a problem whose
start or goal is invalid (checked before the clock starts); plan (10 s limit); shortcut 100 times and repair
until every edge is certified; count it solved when the final path is
certified.

    python python/examples/mbm.py [SEED]   (ARMPLAN_DATA: default ../shared)
"""

import os
import sys
import time
from pathlib import Path

import numpy as np

import armplan

ROOT = Path(__file__).resolve().parents[2]
SETS = [
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
    "box",
    "cage",
    "table_pick",
    "table_under_pick",
]


def stats(v):
    if not v:
        return float("nan"), float("nan"), float("nan")
    v = sorted(v)
    med = v[len(v) // 2]
    p95 = v[min(len(v), int(np.ceil(len(v) * 0.95))) - 1]
    return med, sum(v) / len(v), p95


def main() -> None:
    seed = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    data = Path(os.environ.get("ARMPLAN_DATA", ROOT.parent / "shared"))
    mbm = data / "benchmarks" / "mbm" / "panda"
    if not mbm.is_dir():
        raise SystemExit(f"error: {mbm} is missing (set ARMPLAN_DATA)")
    opts = dict(robot=mbm / "panda_spherized.urdf", srdf=mbm / "panda.srdf", group="panda_arm")
    all_plan, all_simp, inner_t = [], [], []
    total_valid = total_solved = 0
    print("post-processing: certified (python)")
    print("| set | solved / valid | plan median (µs) | plan mean (µs) | plan p95 (µs) | simplify median (µs) |")
    print("|---|---|---|---|---|---|")
    for name in SETS:
        d = mbm / "problems" / f"{name}_panda"
        plan_t, simp_t = [], []
        valid = solved = 0
        for i in range(1, 101):
            scene = armplan.Scene.load(d / f"scene{i:04}.yaml", **opts)
            q = scene.read_request(d / f"request{i:04}.yaml")
            c = scene.checker
            start, goal = q.start, q.goal
            # Valid problems only: the checks of Problem::validate (limits,
            # every contact), which examples/mbm.rs runs before the clock.
            if c.contacts(start) or c.contacts(goal) or not (c.is_valid(start) and c.is_valid(goal)):
                continue
            valid += 1
            t = time.perf_counter()
            sol = armplan.solve(c, start, goal, time_limit=10.0, seed=seed)
            plan_s = time.perf_counter() - t
            inner_t.append(sol.stats["time_s"] * 1e6)
            if not sol.success:
                continue
            t = time.perf_counter()
            try:
                path = armplan.postprocess(c, sol.path, shortcuts=100, seed=seed, time_limit=10.0)
            except armplan.PlanningError:
                continue
            simp_s = time.perf_counter() - t
            if c.path_certified(path):
                solved += 1
                plan_t.append(plan_s * 1e6)
                simp_t.append(simp_s * 1e6)
        all_plan += plan_t
        all_simp += simp_t
        total_valid += valid
        total_solved += solved
        m, a, p = stats(plan_t)
        sm = stats(simp_t)[0]
        print(f"| {name} | {solved} / {valid} | {m:.0f} | {a:.0f} | {p:.0f} | {sm:.0f} |")
    m, a, p = stats(all_plan)
    sm = stats(all_simp)[0]
    print(f"| **all** | {total_solved} / {total_valid} | {m:.0f} | {a:.0f} | {p:.0f} | {sm:.0f} |")
    print(f"planner's own time (Solution.stats['time_s']), median over valid problems: {stats(inner_t)[0]:.0f} µs")


if __name__ == "__main__":
    main()
