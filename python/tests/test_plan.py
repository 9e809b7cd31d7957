"""Checking and planning in the bundled scene; worlds built from Python;
roadmaps."""

import json

import numpy as np
import pytest

import armplan
from conftest import ROOT, densify, uniform


def test_scene(scene):
    assert [q.name for q in scene.queries] == ["over_the_box", "ready_to_left"]
    assert scene.world.names == ["table", "box", "can"]
    assert scene.robot.dof == 7 and scene.checker.dof == 7
    q = scene.query("ready_to_left")
    np.testing.assert_allclose(q.start, [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    assert scene.query().name == "over_the_box"
    with pytest.raises(ValueError, match="over_the_box"):
        scene.query("nope")


def test_plan_is_valid_at_fine_resolution(scene):
    q = scene.queries[0]
    c = scene.checker
    p = armplan.plan(c, q.start, q.goal, seed=1)
    path = p.path
    assert path.shape[1] == 7 and len(path) >= 2
    np.testing.assert_array_equal(path[0], q.start)
    np.testing.assert_array_equal(path[-1], q.goal)
    # The straight edge is blocked by the box, so the path bends.
    assert not c.motion_valid(q.start, q.goal)
    assert len(path) > 2
    dense = densify(path, 0.005)
    assert np.max(np.abs(np.diff(dense, axis=0))) <= 0.005 + 1e-12
    assert len(dense) > 100
    assert c.is_valid_many(dense).all()
    assert c.path_certified(path)
    # Statistics: the keys of the trajectory JSON, plausible values.
    doc = json.loads(p.to_json())
    assert set(p.stats) == set(doc["stats"])
    assert p.stats["certified"] == "spheres"
    assert p.stats["path_length"] <= p.stats["path_length_raw"] + 1e-12
    assert p.stats["iterations"] > 0 and p.stats["validity_checks"] > 0
    assert p.termination == "exact" and p.planner == "rrt-connect" and p.seed == 1
    assert doc["joint_names"] == scene.robot.joint_names


def test_trajectory(scene):
    q = scene.queries[1]
    p = armplan.plan(scene.checker, q.start, q.goal)
    tr = p.trajectory
    assert tr.t.shape == (len(tr),) and tr.q.shape == (len(tr), 7) == tr.qd.shape
    assert tr.t[0] == 0.0 and np.all(np.diff(tr.t) >= 0)
    assert tr.duration == pytest.approx(tr.t[-1])
    np.testing.assert_allclose(tr.q[0], q.start)
    np.testing.assert_allclose(tr.q[-1], q.goal)
    np.testing.assert_allclose(tr.qd[[0, -1]], 0.0, atol=1e-12)
    vmax = scene.robot.velocity_limits
    assert np.all(np.abs(tr.qd) <= vmax * (1 + 1e-9))


def test_same_seed_same_path(scene):
    q = scene.queries[0]
    a = armplan.plan(scene.checker, q.start, q.goal, seed=3)
    b = armplan.plan(scene.checker, q.start, q.goal, seed=3)
    np.testing.assert_array_equal(a.path, b.path)


@pytest.mark.parametrize("planner", armplan.PLANNERS)
def test_every_planner(scene, planner):
    q = scene.queries[0]
    p = armplan.plan(scene.checker, q.start, q.goal, planner=planner, time_limit=5.0)
    assert p.planner == planner
    assert scene.checker.is_valid_many(densify(p.path, 0.005)).all()


def test_solve_then_postprocess(scene):
    q = scene.queries[0]
    s = armplan.solve(scene.checker, q.start, q.goal, seed=2)
    assert s.success and s.termination == "exact"
    assert set(s.stats) == {"time_s", "iterations", "nodes", "validity_checks", "motion_checks"}
    raw = s.path
    out = armplan.postprocess(scene.checker, raw, shortcuts=100, seed=2)
    assert scene.checker.path_certified(out)
    np.testing.assert_array_equal(out[[0, -1]], raw[[0, -1]])
    miss = armplan.solve(scene.checker, q.start, q.goal, time_limit=1e-6)
    assert not miss.success and miss.path is None and miss.termination == "timeout"


def test_world_from_python_equals_the_scene(scene, panda, rng):
    # The bundled scene rebuilt obstacle by obstacle: the same verdicts.
    w = armplan.World()
    w.add_box("table", [1.0, 1.4, 0.04], pose=[0.55, 0.0, -0.08])
    w.add_box("box", [0.12, 0.12, 0.4], pose=np.array([0.5, 0.0, 0.2, 0.0, 0.0, 0.0]))
    t = np.eye(4)
    t[:3, 3] = [0.45, 0.35, 0.1]
    w.add_cylinder("can", 0.04, 0.2, pose=t)
    c = armplan.Checker(panda, w, srdf=ROOT / "robots/panda/panda.srdf", padding=0.002)
    q = uniform(panda, 3000, rng)
    expected = scene.checker.is_valid_many(q)
    assert 0 < expected.sum() < len(q)
    np.testing.assert_array_equal(c.is_valid_many(q), expected)
    np.testing.assert_array_equal([c.is_valid(x) for x in q[:200]], expected[:200])


def test_is_valid_many_agrees_with_is_valid(scene, rng):
    c = scene.checker
    q = uniform(scene.robot, 10_000, rng)  # above PARALLEL_MIN: the rayon path
    assert len(q) >= armplan._armplan.PARALLEL_MIN
    par = c.is_valid_many(q)
    one = c.is_valid_many(q, parallel=False)
    np.testing.assert_array_equal(par, one)
    idx = rng.choice(len(q), 300, replace=False)
    np.testing.assert_array_equal([c.is_valid(q[i]) for i in idx], par[idx])
    # Outside the limits is invalid too.
    out = q[:5].copy()
    out[:, 0] = 10.0
    assert not c.is_valid_many(out).any()


def test_other_shapes_collide():
    # With its SRDF: the pairs it disables (link5-link7, link6-hand touch
    # at the ready pose) are not checked.
    panda = armplan.Robot.from_urdf(ROOT / "robots/panda/panda.urdf", srdf=ROOT / "robots/panda/panda.srdf")
    bare = armplan.Robot.from_urdf(ROOT / "robots/panda/panda.urdf")
    q = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    hand = panda.fk(q)["panda_hand"][:3, 3]
    for add in (
        lambda w: w.add_sphere("o", 0.05, pose=hand),
        lambda w: w.add_capsule("o", 0.03, 0.1, pose=hand),
        lambda w: w.add_point_cloud("o", hand[None, :] + np.zeros((10, 3)), 0.02),
        lambda w: w.add_mesh(
            "o",
            vertices=hand + 0.05 * np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]]) - 0.02,
            faces=[[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]],
        ),
    ):
        w = armplan.World()
        add(w)
        c = armplan.Checker(panda, w)
        assert not c.is_valid(q)
        assert ("panda_hand", "o") in c.contacts(q) or any(o == "o" for _, o in c.contacts(q))
    assert armplan.Checker(panda).is_valid(q)
    assert armplan.Checker(bare).contacts(q) == [("panda_link5", "panda_link7"), ("panda_link6", "panda_hand")]


def test_roadmap(scene, tmp_path):
    c = scene.checker
    r = armplan.Roadmap.build(c, nodes=400, seed=1)
    assert len(r) == 400 and r.dof == 7 and r.edge_count > 0 and not r.lazy
    assert c.is_valid_many(r.nodes).all()
    q = scene.queries[0]
    p = r.query(q.start, q.goal)
    assert p is not None
    np.testing.assert_array_equal(p[0], q.start)
    np.testing.assert_array_equal(p[-1], q.goal)
    assert all(c.motion_valid(a, b) for a, b in zip(p[:-1], p[1:]))
    f = tmp_path / "roadmap.json"
    r.save(f)
    r2 = armplan.Roadmap.load(f, c)
    assert len(r2) == len(r) and r2.edge_count == r.edge_count
    np.testing.assert_array_equal(r2.query(q.start, q.goal), p)
    lazy = armplan.Roadmap.build(c, nodes=300, lazy=True, connection="star")
    assert lazy.lazy
    with pytest.raises(ValueError, match="roadmap query start"):
        r.query(np.array([0.0, 1.2, 0.0, -0.5, 0.0, 1.5, 0.785]), q.goal)


def test_moveit_scene_with_request():
    from conftest import shared

    mbm = shared("benchmarks/mbm/panda")
    d = mbm / "problems" / "table_pick_panda"
    s = armplan.Scene.load(
        d / "scene0001.yaml",
        request=d / "request0001.yaml",
        robot=mbm / "panda_spherized.urdf",
        srdf=mbm / "panda.srdf",
        group="panda_arm",
    )
    assert s.robot.dof == 7 and s.robot.group == "panda_arm"
    assert s.request is not None and s.queries[-1].name == s.request.name
    q = s.query()
    p = armplan.plan(s.checker, q.start, q.goal, time_limit=10.0)
    assert s.checker.path_certified(p.path)
