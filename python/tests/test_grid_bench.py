"""Grid planners, Moving AI maps and scenarios, benchmark suites."""

import math

import numpy as np
import pytest

import armplan
from armplan import grid
from conftest import ROOT, shared


def test_empty_grid_known_length():
    occ = np.zeros((10, 10), bool)
    for algo in grid.ALGORITHMS:
        path, length = grid.plan(occ, (0, 0), (9, 3), algo=algo)
        assert path.dtype == np.int64 and path.shape[1] == 2
        assert path[0].tolist() == [0, 0] and path[-1].tolist() == [9, 3]
        if algo == "bfs":
            continue  # fewest moves, not shortest
        if algo in ("theta", "lazy-theta"):
            # Any-angle: the straight line.
            assert length == pytest.approx(math.hypot(9, 3)), algo
        elif algo in ("bug1", "bug2", "distbug", "wander"):
            # The sensor-based walkers move 4-connected: 9 + 3 cells.
            assert length == pytest.approx(12.0), algo
        elif algo == "rd":
            # Reaction-diffusion: approximate, within its documented 10 %.
            assert 6 + 3 * math.sqrt(2) - 1e-9 <= length <= 1.1 * (6 + 3 * math.sqrt(2)), algo
        elif algo == "voronoi":
            # Climbs the clearance diagonally to (3, 3), then along row 3:
            # 3·√2 + 6, the octile optimum here (tests/base/grid_voronoi.rs).
            assert length == pytest.approx(6 + 3 * math.sqrt(2)), algo
        else:
            assert length == pytest.approx(6 + 3 * math.sqrt(2)), algo
    _, four = grid.plan(occ, (0, 0), (9, 3), connectivity=4)
    assert four == pytest.approx(12.0)


def test_wall_with_a_gap():
    occ = np.zeros((10, 10), bool)
    occ[:, 5] = True
    occ[8, 5] = False  # the gap: column 5, row 8
    g = grid.Grid(occ)
    assert (g.width, g.height) == (10, 10)
    np.testing.assert_array_equal(g.occupancy, occ)
    path, length = g.plan((0, 0), (9, 0))
    assert [5, 8] in path.tolist()
    assert not occ[path[:, 1], path[:, 0]].any()
    occ[8, 5] = True
    with pytest.raises(armplan.PlanningError, match="no path"):
        grid.plan(occ, (0, 0), (9, 0))
    with pytest.raises(ValueError, match="not free"):
        grid.plan(occ, (5, 0), (9, 0))
    with pytest.raises(ValueError, match="outside"):
        grid.plan(occ, (0, 0), (10, 0))
    with pytest.raises(ValueError, match="unknown grid algorithm 'a-star'"):
        grid.plan(occ, (0, 0), (1, 0), algo="a-star")
    with pytest.raises(ValueError, match=r"shape \(H, W\)"):
        grid.plan(np.zeros(5, bool), (0, 0), (1, 0))


def test_bundled_ros_map():
    occ = grid.load_map(ROOT / "scenes" / "maps" / "office.yaml")
    assert occ.ndim == 2 and occ.dtype == np.bool_ and occ.any() and not occ.all()


def test_movingai_scenarios_match_the_published_optimum():
    d = shared("benchmarks/movingai")
    rows = grid.load_scenarios(d / "Berlin_0_512.map.scen")
    assert rows[0]["map"].endswith("Berlin_0_512.map")
    g = grid.Grid.load(d / "Berlin_0_512.map")
    assert (g.width, g.height) == (rows[0]["width"], rows[0]["height"])
    for r in rows[:: max(1, len(rows) // 40)]:
        for algo in ("astar", "jps"):
            _, length = g.plan(r["start"], r["goal"], algo=algo)
            assert length == pytest.approx(r["optimal_length"], rel=1e-5), (r, algo)


def test_bench_suite_records():
    recs = armplan.bench.run(ROOT / "scenes" / "bench" / "panda.toml", runs=1, threads=1, planners=["rrt-connect"])
    assert len(recs) >= 3
    for r in recs:
        assert r["planner"] == "rrt-connect" and r["robot"] == "panda"
        assert r["success"] is True
        assert r["time_s"] > 0
    with pytest.raises(ValueError, match="unknown planner"):
        armplan.bench.run(ROOT / "scenes" / "bench" / "panda.toml", planners=["nope"])
