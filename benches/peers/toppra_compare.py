#!/usr/bin/env python3
"""Our TOTG durations against TOPP-RA (the `toppra` package) on the same paths.

Run by hand (not in CI):

    pip install toppra
    cargo run --release --example totg_paths -- out/totg_paths.jsonl 0.1
    python3 benches/peers/toppra_compare.py out/totg_paths.jsonl

For every path of the file (50 planned MotionBenchMaker Panda paths) this
builds the same geometric path armplan times -- straight segments joined by
circular blends no farther than `deviation` from each waypoint (Kunz &
Stilman 2012; the construction of src/path/totg.rs, written again here) --
and times it with toppra under the same joint velocity and acceleration
limits, rest to rest, on a grid with a node at every segment boundary
(steps of 1e-3 rad on lines and 0.01 rad of arc angle on arcs, as armplan's).
Where the path has no blend at a waypoint (it turns back), both stop there:
the pieces between such waypoints are timed separately and summed.

Prints one line per path and a summary: the ratio armplan / toppra.
"""

import json
import math
import sys

import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint

ta.setup_logging("WARNING")


class Blended(ta.interpolator.AbstractGeometricPath):
    """Lines and circular arcs; segment k starts at arc length offsets[k]."""

    def __init__(self, segments):
        self.segments = segments
        self.offsets = np.cumsum([0.0] + [s["len"] for s in segments])[:-1]
        self.length = float(sum(s["len"] for s in segments))
        self._dof = len(segments[0]["a"] if segments[0]["kind"] == "line" else segments[0]["c"])

    @property
    def dof(self):
        return self._dof

    @property
    def path_interval(self):
        return np.array([0.0, self.length])

    def _one(self, s, order):
        k = max(0, int(np.searchsorted(self.offsets, s, side="right")) - 1)
        seg = self.segments[k]
        u = min(max(s - self.offsets[k], 0.0), seg["len"])
        if seg["kind"] == "line":
            return [seg["a"] + u * seg["d"], seg["d"], np.zeros(self._dof)][order]
        r, th = seg["r"], u / seg["r"]
        x, y = seg["x"], seg["y"]
        if order == 0:
            return seg["c"] + r * (x * math.cos(th) + y * math.sin(th))
        if order == 1:
            return -x * math.sin(th) + y * math.cos(th)
        return -(x * math.cos(th) + y * math.sin(th)) / r

    def __call__(self, ss, order=0):
        if np.isscalar(ss):
            return self._one(float(ss), order)
        return np.array([self._one(float(s), order) for s in ss])

    def grid(self, line_step=1e-3, arc_step=0.01):
        pts = []
        for off, seg in zip(self.offsets, self.segments):
            step = line_step if seg["kind"] == "line" else arc_step * seg["r"]
            m = max(2, math.ceil(seg["len"] / step))
            pts.extend(off + seg["len"] * np.arange(m) / m)
        pts.append(self.length)
        return np.array(pts)


def pieces(waypoints, dev):
    """The blended path cut at the waypoints where it stops (no arc)."""
    pts = []
    for q in waypoints:
        q = np.asarray(q, dtype=float)
        if not pts or np.linalg.norm(q - pts[-1]) > 1e-12:
            pts.append(q)
    out, segs, cursor = [], [], pts[0]
    for i in range(1, len(pts)):
        q, end, arc = pts[i], pts[i], None
        if i + 1 < len(pts):
            a, b = q - pts[i - 1], pts[i + 1] - q
            la, lb = np.linalg.norm(a), np.linalg.norm(b)
            y1, y2 = a / la, b / lb
            alpha = math.acos(min(1.0, max(-1.0, float(y1 @ y2))))
            if 1e-9 < alpha < math.pi - 1e-6 and dev > 0:
                h = 0.5 * alpha
                l = min(0.5 * la, 0.5 * lb, dev * math.sin(h) / (1 - math.cos(h)))
                r = l / math.tan(h)
                bis = (y2 - y1) / np.linalg.norm(y2 - y1)
                c = q + bis * r / math.cos(h)
                p0 = q - l * y1
                end = p0
                arc = {"kind": "arc", "c": c, "x": (p0 - c) / r, "y": y1, "r": r, "len": r * alpha}
        d = end - cursor
        ln = np.linalg.norm(d)
        if ln > 1e-12:
            segs.append({"kind": "line", "a": cursor, "d": d / ln, "len": ln})
        if arc is not None:
            segs.append(arc)
            th = arc["len"] / arc["r"]
            cursor = arc["c"] + arc["r"] * (arc["x"] * math.cos(th) + arc["y"] * math.sin(th))
        else:
            cursor = end
            if i + 1 < len(pts) and segs:  # a corner without an arc: stop here
                out.append(segs)
                segs = []
    if segs:
        out.append(segs)
    return out


def toppra_duration(waypoints, vmax, amax, dev):
    vmax, amax = np.asarray(vmax), np.asarray(amax)
    vel = constraint.JointVelocityConstraint(np.vstack([-vmax, vmax]).T)
    acc = constraint.JointAccelerationConstraint(np.vstack([-amax, amax]).T)
    total = 0.0
    for segs in pieces(waypoints, dev):
        path = Blended(segs)
        inst = algo.TOPPRA([vel, acc], path, gridpoints=path.grid(), parametrizer="ParametrizeConstAccel")
        traj = inst.compute_trajectory(0.0, 0.0)
        if traj is None:
            return float("nan")
        total += traj.duration
    return total


def main():
    rows = [json.loads(l) for l in open(sys.argv[1] if len(sys.argv) > 1 else "out/totg_paths.jsonl")]
    ratios = []
    print(f"{'problem':<24} {'armplan_s':>10} {'toppra_s':>10} {'ratio':>7} {'trapezoid_s':>12}")
    for r in rows:
        t = toppra_duration(r["waypoints"], r["vmax"], r["amax"], r["deviation"])
        ratio = r["totg_s"] / t
        ratios.append(ratio)
        print(f"{r['problem']:<24} {r['totg_s']:>10.4f} {t:>10.4f} {ratio:>7.4f} {r['trapezoid_s']:>12.4f}")
    ratios = np.array(ratios)
    print(f"paths {len(ratios)}: armplan/toppra median {np.median(ratios):.4f}, "
          f"min {ratios.min():.4f}, max {ratios.max():.4f}; within 2 %: {(ratios <= 1.02).sum()}/{len(ratios)}")


if __name__ == "__main__":
    main()
