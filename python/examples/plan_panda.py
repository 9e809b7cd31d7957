"""Plans a Panda motion in the bundled table scene and prints a summary
(the Python twin of `cargo run --release`).

    python python/examples/plan_panda.py [--planner NAME] [--seed N] [--out FILE]
"""

import argparse
import time
from pathlib import Path

import numpy as np

import armplan

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", type=Path, default=ROOT / "scenes" / "panda_table.toml")
    ap.add_argument("--query", default=None)
    ap.add_argument("--planner", default="rrt-connect", choices=armplan.PLANNERS)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--time", type=float, default=5.0, help="planning time limit (s)")
    ap.add_argument("--out", type=Path, default=None, help="write the trajectory JSON here")
    a = ap.parse_args()

    scene = armplan.Scene.load(a.scene)
    query = scene.query(a.query)
    checker = scene.checker
    t0 = time.perf_counter()
    plan = armplan.plan(checker, query.start, query.goal, planner=a.planner, time_limit=a.time, seed=a.seed)
    wall = time.perf_counter() - t0
    s = plan.stats

    print(f"planner: {plan.planner} (seed {plan.seed})")
    print(f"scene: {a.scene}  query: {query.name}")
    print(
        f"robot: {scene.robot.name} ({scene.robot.dof} dof, {checker.sphere_count} spheres, "
        f"{len(scene.world)} obstacles)"
    )
    print(
        f"result: {plan.termination} in {s['planning_time_s']:.6f} s, {s['iterations']} iterations, "
        f"{s['nodes']} nodes"
    )
    print(
        f"checks (planning + post-processing): {s['validity_checks']} validity, "
        f"{s['motion_checks']} motion"
    )
    print(
        f"path: {len(plan.raw_path)} -> {len(plan.path)} waypoints, length {s['path_length_raw']:.4f} -> "
        f"{s['path_length']:.4f} rad, simplification {s['simplify_time_s']:.6f} s"
    )
    # A second opinion from Python: every state 0.005 rad apart, in one batch.
    pieces = [plan.path[:1]]
    for a_, b_ in zip(plan.path[:-1], plan.path[1:]):
        n = max(1, int(np.ceil(np.max(np.abs(b_ - a_)) / 0.005)))
        pieces.append(a_ + (np.arange(1, n + 1)[:, None] / n) * (b_ - a_))
    dense = np.concatenate(pieces)
    ok = checker.is_valid_many(dense).all()
    print(f"dense re-check (0.005 rad, {len(dense)} states): {'valid' if ok else 'INVALID'}")
    print(f"continuous check: {'certified' if checker.path_certified(plan.path) else 'NOT certified'} (sphere model)")
    tr = plan.trajectory
    print(f"duration: {tr.duration:.3f} s (trapezoidal; URDF velocity limits, 2 rad/s^2), {len(tr)} points")
    print(f"python call: {wall:.6f} s")
    if a.out:
        a.out.parent.mkdir(parents=True, exist_ok=True)
        a.out.write_text(plan.to_json())
        print(f"trajectory: {a.out}")
    if not ok:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
