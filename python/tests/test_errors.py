"""Bad shapes, dtypes, NaN, missing files, typed errors → Python exceptions."""

import numpy as np
import pytest

import armplan
from conftest import ROOT


@pytest.mark.parametrize(
    "bad, match",
    [
        (np.zeros(6), r"shape \(7,\).*got shape \(6,\)"),
        (np.zeros((1, 7)), r"shape \(7,\).*got shape \(1, 7\)"),
        ([0.0] * 8, r"shape \(7,\).*got shape \(8,\)"),
        (np.array(["a"] * 7), r"\(7,\) array of real numbers.*dtype <U1"),
        (np.zeros(7, dtype=bool), r"\(7,\) array of real numbers.*dtype bool"),
        (np.zeros(7, dtype=complex), r"\(7,\) array of real numbers.*dtype complex128"),
        (np.array([0, 0, 0, np.nan, 0, 0, 0]), r"q\[3\] is NaN"),
        (np.array([0, 0, 0, -1, 0, np.inf, 0]), r"q\[5\] is inf"),
        ("1234567", r"\(7,\) array"),
    ],
)
def test_bad_configuration(scene, panda, bad, match):
    with pytest.raises(ValueError, match=match):
        scene.checker.is_valid(bad)
    with pytest.raises(ValueError, match=match):
        panda.fk(bad)


def test_other_dtypes_convert(scene):
    q = scene.queries[0].start
    assert scene.checker.is_valid(q.astype(np.float32))
    assert scene.checker.is_valid(list(q))
    assert scene.checker.is_valid(q[::1].copy(order="F"))
    # A strided view is read correctly.
    two = np.stack([q, q], axis=1)
    assert scene.checker.is_valid(two[:, 0])


def test_bad_batches(scene):
    c = scene.checker
    with pytest.raises(ValueError, match=r"shape \(N, 7\).*got shape \(7,\)"):
        c.is_valid_many(np.zeros(7))
    with pytest.raises(ValueError, match=r"shape \(N, 7\).*got shape \(3, 6\)"):
        c.is_valid_many(np.zeros((3, 6)))
    q = np.zeros((4, 7))
    q[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"Q\[2, 1\] is NaN"):
        c.is_valid_many(q)
    assert c.is_valid_many(np.zeros((0, 7))).shape == (0,)
    with pytest.raises(ValueError, match=r"shape \(N, 7\)"):
        scene.robot.fk_many(np.zeros((2, 3)))


def test_bad_plan_arguments(scene):
    q = scene.queries[0]
    c = scene.checker
    with pytest.raises(ValueError, match=r"start must have shape \(7,\)"):
        armplan.plan(c, np.zeros(3), q.goal)
    with pytest.raises(ValueError, match=r"goal\[0\] is NaN"):
        armplan.plan(c, q.start, np.full(7, np.nan))
    with pytest.raises(ValueError, match="unknown planner 'rrt-connekt'"):
        armplan.plan(c, q.start, q.goal, planner="rrt-connekt")
    with pytest.raises(ValueError, match="time_limit"):
        armplan.plan(c, q.start, q.goal, time_limit=0.0)
    with pytest.raises(ValueError, match="max_accel"):
        armplan.plan(c, q.start, q.goal, max_accel=-1.0)


def test_planning_errors(scene):
    q = scene.queries[0]
    c = scene.checker
    # Joint 4 of the Panda must stay bent: 0 is outside its limits.
    with pytest.raises(armplan.PlanningError, match=r"start: joint 'panda_joint4' = 0 is outside its limits"):
        armplan.plan(c, np.zeros(7), q.goal)
    # Leaning forward into the box: in collision, the contacts named.
    down = np.array([0.0, 1.2, 0.0, -0.5, 0.0, 1.5, 0.785])
    assert not c.is_valid(down)
    assert c.contacts(down) == [("panda_link4", "box"), ("panda_link5", "box")]
    with pytest.raises(armplan.PlanningError, match=r"goal is in collision \(panda_link4 <-> box, panda_link5 <-> box\)"):
        armplan.plan(c, q.start, down)
    # Too little time to search (the straight edge is blocked by the box).
    with pytest.raises(armplan.PlanningError, match=r"no path found within 0.000001 s \(timeout"):
        armplan.plan(c, q.start, q.goal, time_limit=1e-6)
    assert issubclass(armplan.PlanningError, Exception)


def test_missing_files():
    with pytest.raises(FileNotFoundError, match="nope.urdf"):
        armplan.Robot.from_urdf("nope.urdf")
    with pytest.raises(FileNotFoundError, match="missing.toml"):
        armplan.Scene.load("missing.toml")
    with pytest.raises(FileNotFoundError):
        armplan.World().add_mesh("m", path="missing.stl")
    with pytest.raises(FileNotFoundError):
        armplan.grid.load_map("missing.map")


def test_malformed_files(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/><joint")
    with pytest.raises(ValueError, match="malformed URDF"):
        armplan.Robot.from_urdf(bad)
    scene = tmp_path / "scene.toml"
    scene.write_text('[robot]\nurdf = "x.urdf"\n[[obstacles]]\nname = "b"\nshape = "cuboid"\nsizes = [1, 1, 1]\n')
    with pytest.raises(ValueError, match="unknown field `sizes`"):
        armplan.Scene.load(scene)


def test_bad_obstacles():
    w = armplan.World()
    with pytest.raises(ValueError, match=r"size must have shape \(3,\)"):
        w.add_box("b", [1.0, 2.0])
    with pytest.raises(ValueError, match="obstacle 'b'"):
        w.add_box("b", [1.0, -2.0, 1.0])
    with pytest.raises(ValueError, match="pose must be a \\(4, 4\\) matrix"):
        w.add_sphere("s", 0.1, pose=np.zeros(5))
    with pytest.raises(ValueError, match="must be a rotation"):
        w.add_sphere("s", 0.1, pose=np.diag([2.0, 1.0, 1.0, 1.0]))
    with pytest.raises(ValueError, match=r"points must have shape \(N, 3\)"):
        w.add_point_cloud("p", np.zeros((4, 2)), 0.01)
    with pytest.raises(ValueError, match=r"faces\[0, 2\] is 3"):
        w.add_mesh("m", vertices=np.eye(3), faces=[[0, 1, 3]])
    w.add_sphere("s", 0.1)
    with pytest.raises(ValueError, match="already has an obstacle"):
        w.add_sphere("s", 0.2)
    assert len(w) == 1 and "s" in w
