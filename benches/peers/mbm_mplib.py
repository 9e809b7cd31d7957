#!/usr/bin/env python3
"""armplan's RRT-Connect against mplib's (OMPL) on the MotionBenchMaker Panda set.

Run by hand through `benches/peers/mbm_mplib.sh` (it makes the venv with
mplib and builds the example); directly:

    python3 benches/peers/mbm_mplib.py [--limit N] [--time-limit S] [--seed K]
        [--range R] [--armplan-bin PATH] [--data DIR]

For every problem of the 7 sets (problems 1..N of each, N = 100 by default):
the scene's obstacles (boxes, cylinders, spheres) become FCL objects of
mplib's planning world, the robot is the spherized Panda
(`panda_spherized.urdf` + `panda.srdf`, the model armplan's `mbm` example
plans with) plus the scene's allowed-collision pairs, and mplib's
RRTConnect (`OMPLPlanner.plan`, no simplification) plans from the request's
start to its goal configuration within `--time-limit` seconds. The planning
time is wall time (`time.perf_counter`) around that one call; the calling
thread's CPU time over it too (on a loaded machine a 50-ms call is
descheduled far more often than a 0.3-ms one, so the CPU columns are the
fairer comparison there). A problem
counts as solved only when the status is "Exact solution" and the path runs
from the start to the goal; start and goal are checked for collision first
and against the joint limits (a problem failing that is invalid and left
out of the counts; mplib is still asked, and what it answers is printed:
0.2.1 plans from a colliding start after a warning and may report "Exact
solution", so its status alone would not do). After timing,
each solved path is re-checked with mplib's own checker every 0.005 rad
(not timed; the count of paths with a colliding sample is printed).

The same invocation runs armplan's `mbm` example with `--records`, before
mplib (the table's figures) and again after (its summary line printed, to
show how the machine's load moved), with
the same `--limit` and seed, and prints one row per set: problems, valid,
solved by each (armplan's: certified after post-processing, within its 10 s;
in brackets those planned within mplib's limit), the median planning time of
each over the problems it solved, the ratio of those medians mplib / armplan,
and the median of the per-problem ratios over problems both solved; then a
row over all problems.

mplib cannot load the mesh model `panda.urdf` of the set: 0.2.1 stops at
link6's collision mesh ("Mesh Face064_002_001_002_001.001 has a face with 2
vertices. This is not supported"), so both plan with the spheres.
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

import mplib
from mplib.collision_detection import fcl
from mplib.pymp import Pose

SETS = [
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
    "box",
    "cage",
    "table_pick",
    "table_under_pick",
]
ARM = [f"panda_joint{k}" for k in range(1, 8)]
REPO = Path(__file__).resolve().parents[2]


def quat_mul(a, b):
    """Hamilton product of quaternions in MoveIt's (x, y, z, w) order."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def quat_rotate(q, v):
    """v rotated by the unit quaternion q (x, y, z, w)."""
    qv = np.array([v[0], v[1], v[2], 0.0])
    conj = np.array([-q[0], -q[1], -q[2], q[3]])
    return quat_mul(quat_mul(q, qv), conj)[:3]


def compose(a, b):
    """(p, q) of a ∘ b, poses as (position, quaternion xyzw)."""
    pa, qa = a
    pb, qb = b
    return pa + quat_rotate(qa, pb), quat_mul(qa, qb)


def as_pose(p, q):
    """An mplib Pose; its quaternion is (w, x, y, z)."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q)
    return Pose(np.asarray(p, dtype=float), np.array([q[3], q[0], q[1], q[2]]))


def read_pose(d):
    if d is None:
        return np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0])
    return (
        np.asarray(d.get("position", [0, 0, 0]), dtype=float),
        np.asarray(d.get("orientation", [0, 0, 0, 1]), dtype=float),
    )


def geometry(prim):
    """FCL geometry of one shape_msgs/SolidPrimitive."""
    kind, dims = prim["type"], [float(x) for x in prim["dimensions"]]
    if kind == "box":
        return fcl.Box(dims[0], dims[1], dims[2])
    if kind == "cylinder":  # dimensions [height, radius], axis = local z
        return fcl.Cylinder(dims[1], dims[0])
    if kind == "sphere":
        return fcl.Sphere(dims[0])
    raise ValueError(f"unsupported primitive {kind}")


def load_scene(path):
    """[(name, geometry, (p, q))] and the allowed link pairs of a PlanningScene."""
    s = yaml.safe_load(path.read_text())
    shapes = []
    for obj in (s.get("world") or {}).get("collision_objects") or []:
        outer = read_pose(obj.get("pose"))
        prims = obj.get("primitives") or []
        poses = obj.get("primitive_poses") or []
        for k, (prim, pp) in enumerate(zip(prims, poses)):
            shapes.append((f"{obj['id']}_{k}", geometry(prim), compose(outer, read_pose(pp))))
    allowed = []
    acm = s.get("allowed_collision_matrix") or {}
    names = acm.get("entry_names") or []
    for i, row in enumerate(acm.get("entry_values") or []):
        row = row["enabled"] if isinstance(row, dict) else row
        allowed += [(names[i], names[j]) for j, on in enumerate(row) if on and j > i]
    return shapes, allowed


def load_request(path):
    """(start, goal) arm configurations of a MotionPlanRequest."""
    r = yaml.safe_load(path.read_text())
    js = r["start_state"]["joint_state"]
    start_by_name = dict(zip(js["name"], js["position"]))
    goal_by_name = {c["joint_name"]: c["position"] for c in r["goal_constraints"][0]["joint_constraints"]}
    start = np.array([float(start_by_name[j]) for j in ARM])
    goal = np.array([float(goal_by_name[j]) for j in ARM])
    return start, goal


def make_planner(robot_dir, shapes, allowed):
    planner = mplib.Planner(
        str(robot_dir / "panda_spherized.urdf"),
        "panda_hand",
        srdf=str(robot_dir / "panda.srdf"),
    )
    assert planner.user_joint_names == ARM, planner.user_joint_names
    for name, geom, (p, q) in shapes:
        planner.planning_world.add_object(name, fcl.CollisionObject(geom, as_pose(p, q)))
    for a, b in allowed:
        planner.acm.set_entry(a, b, True)
    return planner


def in_collision(planner, q):
    planner.robot.set_qpos(q, True)
    return len(planner.planning_world.check_collision()) > 0


def within_limits(planner, q):
    lim = planner.joint_limits
    return bool(np.all(q >= lim[:, 0] - 1e-9) and np.all(q <= lim[:, 1] + 1e-9))


def colliding_samples(planner, path, step=0.005):
    """How many configurations every `step` rad (L-inf) along `path` collide."""
    bad = 0
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, math.ceil(np.max(np.abs(b - a)) / step))
        for k in range(n + 1):
            if in_collision(planner, a + (b - a) * (k / n)):
                bad += 1
    return bad


def run_mplib(args, robot_dir):
    recs = []
    invalid_status = []
    for set_name in SETS:
        t_set = time.perf_counter()
        for i in range(1, args.limit + 1):
            d = robot_dir / "problems" / f"{set_name}_panda"
            shapes, allowed = load_scene(d / f"scene{i:04d}.yaml")
            start, goal = load_request(d / f"request{i:04d}.yaml")
            planner = make_planner(robot_dir, shapes, allowed)
            bad_start = in_collision(planner, start) or not within_limits(planner, start)
            bad_goal = in_collision(planner, goal) or not within_limits(planner, goal)
            valid = not (bad_start or bad_goal)
            mplib.set_global_seed(args.seed)
            planner.robot.set_qpos(start, True)
            c = time.thread_time()
            t = time.perf_counter()
            status, path = planner.planner.plan(
                start,
                [goal],
                time=args.time_limit,
                range=args.range,
                simplify=False,
            )
            plan_us = (time.perf_counter() - t) * 1e6
            cpu_us = (time.thread_time() - c) * 1e6
            path = np.asarray(path)
            ok = (
                status == "Exact solution"
                and path.ndim == 2
                and path.shape[0] >= 2
                and np.allclose(path[0], start, atol=1e-6)
                and np.allclose(path[-1], goal, atol=1e-6)
            )
            if not valid:
                # Ask once more with the bad configuration as the start: mplib
                # 0.2.1 then samples a free state near it ("invalid start
                # state!! (collision)", printed by mplib) and may answer
                # "Exact solution" with a path that begins at the colliding
                # start. Only the collision check before planning marks such
                # a problem invalid; this shows what mplib says.
                a, b = (start, goal) if bad_start else (goal, start)
                st2, p2 = planner.planner.plan(a, [b], time=args.time_limit, range=args.range, simplify=False)
                p2 = np.asarray(p2)
                from_a = p2.ndim == 2 and p2.shape[0] > 0 and np.allclose(p2[0], a, atol=1e-6)
                invalid_status.append((set_name, i, bad_start, bad_goal, status, ok, st2, p2.shape[0], from_a))
            rec = {
                "set": set_name,
                "index": i,
                "valid": valid,
                "solved": bool(valid and ok),
                "planning_us": plan_us,
                "planning_cpu_us": cpu_us,
                "status": status,
                "waypoints": int(path.shape[0]) if path.ndim == 2 else 0,
            }
            if rec["solved"] and args.recheck:
                rec["colliding_samples"] = colliding_samples(planner, path)
            recs.append(rec)
        print(
            f"mplib {set_name}: {args.limit} problems in {time.perf_counter() - t_set:.1f} s",
            file=sys.stderr,
        )
    return recs, invalid_status


def run_armplan(args, name):
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(args.out or tmp) / f"{name}.jsonl"
        cmd = [args.armplan_bin, "--records", str(out), "--limit", str(args.limit), str(args.seed)]
        print("running:", " ".join(cmd), file=sys.stderr)
        proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
        if proc.returncode != 0:
            sys.exit(f"armplan's mbm example failed ({proc.returncode}):\n{proc.stderr}")
        last = [line for line in proc.stdout.splitlines() if line.startswith("mbm: ")]
        recs = [json.loads(line) for line in out.read_text().splitlines()]
    return recs, (last[-1] if last else "")


def med(v):
    return statistics.median(v) if v else float("nan")


def row(name, a, m, limit_us):
    key = lambda r: (r["set"], r["index"])  # noqa: E731
    a_by, m_by = {key(r): r for r in a}, {key(r): r for r in m}
    assert a_by.keys() == m_by.keys(), "armplan and mplib ran different problems"
    valid_a = sum(r["valid"] for r in a)
    valid_m = sum(r["valid"] for r in m)
    a_sol = [r["planning_us"] for r in a if r["solved"]]
    m_sol = [r["planning_us"] for r in m if r["solved"]]
    a_cpu = [r["planning_cpu_us"] for r in a if r["solved"] and r.get("planning_cpu_us") is not None]
    m_cpu = [r["planning_cpu_us"] for r in m if r["solved"]]
    a_fast = sum(1 for t in a_sol if t <= limit_us)
    both = [k for k in a_by if a_by[k]["solved"] and m_by[k]["solved"]]
    ratios = [m_by[k]["planning_us"] / a_by[k]["planning_us"] for k in both]
    am, mm = med(a_sol), med(m_sol)
    ac, mc = med(a_cpu), med(m_cpu)
    valid = f"{valid_a}" if valid_a == valid_m else f"{valid_a} / {valid_m}"
    return (
        f"| {name} | {len(a)} | {valid} | {len(a_sol)} ({a_fast}) | {len(m_sol)} "
        f"| {am:.0f} | {mm:.0f} | **{mm / am:.0f}** | {med(ratios):.0f} | {ac:.0f} | {mc:.0f} | {mc / ac:.0f} |"
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limit", type=int, default=100, help="problems 1..N of each set (default 100)")
    ap.add_argument("--time-limit", type=float, default=10.0, help="mplib's planning time limit, s (default 10, as armplan's mbm example)")
    ap.add_argument("--seed", type=int, default=1, help="seed of both planners (default 1)")
    ap.add_argument("--range", type=float, default=1.0, help="RRT-Connect range, rad (default 1.0: armplan's default for the Panda)")
    ap.add_argument("--no-recheck", dest="recheck", action="store_false", help="skip the 0.005-rad re-check of mplib's paths")
    ap.add_argument("--out", help="folder for the per-problem records (armplan_before/after.jsonl, mplib.jsonl)")
    ap.add_argument("--armplan-bin", default=str(REPO / "target/release/examples/mbm"))
    ap.add_argument("--data", default=os.environ.get("ARMPLAN_DATA", str(REPO.parent / "shared")))
    args = ap.parse_args()
    args.limit = max(1, min(args.limit, 100))
    robot_dir = Path(args.data) / "benchmarks/mbm/panda"

    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
    # armplan runs before and after mplib: the table uses the first run, the
    # second shows how much the machine's load moved in between.
    a, last = run_armplan(args, "armplan_before")
    m, invalid_status = run_mplib(args, robot_dir)
    if args.out:
        with open(Path(args.out) / "mplib.jsonl", "w") as f:
            f.writelines(json.dumps(r) + "\n" for r in m)
    a2, last2 = run_armplan(args, "armplan_after")

    print(f"mplib {mplib.__version__} (OMPL RRTConnect, spherized Panda, FCL), time limit {args.time_limit} s, "
          f"range {args.range} rad, seed {args.seed}; armplan RRT-Connect (10 s limit), seed {args.seed}; "
          f"problems 1..{args.limit} of each set")
    print()
    print("| set | problems | valid | armplan solved (≤ limit) | mplib solved | armplan median µs "
          "| mplib median µs | ratio of medians mplib / armplan | median per-problem ratio "
          "| armplan CPU median µs | mplib CPU median µs | CPU ratio |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    limit_us = args.time_limit * 1e6
    for s in SETS:
        print(row(s, [r for r in a if r["set"] == s], [r for r in m if r["set"] == s], limit_us))
    print(row("**all**", a, m, limit_us))
    print()
    for set_name, i, bs, bg, status, ok, st2, n2, from_a in invalid_status:
        what = " and ".join(w for w, b in (("start", bs), ("goal", bg)) if b)
        print(f"invalid (not counted): {set_name} #{i}: {what} in collision or out of limits; "
              f"mplib's plan() said {status!r}{' with a start-to-goal path' if ok else ''}; "
              f"with the bad configuration as the start it said {st2!r}, {n2} waypoints, "
              f"{'beginning at' if from_a else 'not beginning at'} that start")
    a_valid = {(r["set"], r["index"]) for r in a if r["valid"]}
    m_valid = {(r["set"], r["index"]) for r in m if r["valid"]}
    if a_valid != m_valid:
        print(f"validity differs: armplan only {sorted(a_valid - m_valid)}, mplib only {sorted(m_valid - a_valid)}")
    else:
        print(f"armplan and mplib agree on which problems are valid ({len(a_valid)})")
    if any("colliding_samples" in r for r in m):
        bad = [r for r in m if r.get("colliding_samples")]
        checked = sum("colliding_samples" in r for r in m)
        print(f"mplib paths with a colliding sample at 0.005 rad (mplib's own checker, not timed): "
              f"{len(bad)} of {checked} ({sum(r['colliding_samples'] for r in bad)} samples); "
              "counted as solved all the same, as mplib reports them (armplan counts certified paths only)")
    print("µs: planning wall time (CPU: the planning thread's CPU time), medians over the problems "
          "each solved; per-problem ratio over those both solved")
    if last:
        print(f"armplan, before mplib: {last}")
    if last2:
        print(f"armplan, after mplib:  {last2}")


if __name__ == "__main__":
    main()
