"""The Python package's README figures, in one run: is_valid_many on 100k
configurations against the Rust 8-lane batch (same data, same thread count),
and the overhead of `armplan.plan` over the same pipeline called from Rust.

    python python/examples/perf.py        (ARMPLAN_DATA: default ../shared)

The Rust side of each pair is timed inside the extension
(`_time_valid_batch_rust`, `_time_plan_rust`: loops in Rust, no Python
between calls), so both sides run the same build on the same data.
"""

import os
import statistics
import time
from pathlib import Path

import numpy as np

import armplan
from armplan import _armplan

ROOT = Path(__file__).resolve().parents[2]


def best(f, reps):
    out = []
    for _ in range(reps):
        t = time.perf_counter()
        f()
        out.append(time.perf_counter() - t)
    return min(out)


def batch(name, checker, n=100_000, reps=15):
    rng = np.random.default_rng(1)
    lim = checker.robot.limits
    q = rng.uniform(lim[:, 0], lim[:, 1], size=(n, checker.dof))
    valid = checker.is_valid_many(q)
    # Interleaved, best of `reps` each: other load on the machine hits all three alike.
    rust, py1, par = [], [], []
    for _ in range(reps):
        rust.append(_armplan._time_valid_batch_rust(checker, q, reps=1))
        py1.append(best(lambda: checker.is_valid_many(q, parallel=False), 1))
        par.append(best(lambda: checker.is_valid_many(q), 1))
    rust, py1, par = min(rust), min(py1), min(par)
    print(
        f"| {name} | {valid.mean() * 100:.0f} % | {rust / n * 1e9:.0f} | {py1 / n * 1e9:.0f} "
        f"({(py1 / rust - 1) * 100:+.1f} %) | {par / n * 1e9:.0f} ({rust / par:.2f}x) |"
    )


def overhead(name, checker, start, goal, n, rounds=9):
    rust, py = [], []
    for _ in range(rounds):
        rust.append(_armplan._time_plan_rust(checker, start, goal, reps=n))
        t = time.perf_counter()
        for _ in range(n):
            armplan.plan(checker, start, goal)
        py.append((time.perf_counter() - t) / n)
    r, p = statistics.median(rust), statistics.median(py)
    print(f"| {name} | {r * 1e6:.1f} | {p * 1e6:.1f} | {(p - r) * 1e6:+.1f} |")


def main() -> None:
    scene = armplan.Scene.load(ROOT / "scenes" / "panda_table.toml")
    print("is_valid_many, 100,000 uniform configurations (ns per configuration, best of 15, interleaved):")
    print()
    print("| scene | valid | Rust valid_batch32, 1 thread | is_valid_many(parallel=False) | is_valid_many (rayon, all cores) |")
    print("|---|---|---|---|---|")
    batch("bundled panda_table (51 spheres)", scene.checker)
    mbm = Path(os.environ.get("ARMPLAN_DATA", ROOT.parent / "shared")) / "benchmarks" / "mbm" / "panda"
    if mbm.is_dir():
        d = mbm / "problems" / "table_pick_panda"
        s = armplan.Scene.load(
            d / "scene0001.yaml", robot=mbm / "panda_spherized.urdf", srdf=mbm / "panda.srdf", group="panda_arm"
        )
        batch("MBM table_pick 1 (59 spheres)", s.checker)
    else:
        print(f"skipped: {mbm} is absent (MBM scene)")
    print()
    print("plan() from Python vs the same pipeline from Rust (µs per call, median of 9 interleaved rounds):")
    print()
    print("| query | Rust | Python | overhead |")
    print("|---|---|---|---|")
    ready = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    near = ready.copy()
    near[0] += 0.3
    overhead("ready -> joint 1 + 0.3 rad (straight edge free)", scene.checker, ready, near, 2000)
    q = scene.queries[0]
    overhead("over_the_box (search, shortcuts, repair)", scene.checker, q.start, q.goal, 100)


if __name__ == "__main__":
    main()
