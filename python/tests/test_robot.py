"""Robot: loading, limits, forward kinematics and Jacobians."""

import numpy as np
import pytest

import armplan
from conftest import ROOT, uniform


def test_version_matches_the_crate():
    text = (ROOT / "python" / "Cargo.toml").read_text()
    version = next(l.split('"')[1] for l in text.splitlines() if l.startswith("version"))
    assert armplan.__version__ == version


def test_panda_model(panda):
    assert panda.name == "panda"
    assert panda.dof == 7
    assert panda.joint_names == [f"panda_joint{i}" for i in range(1, 8)]
    lim = panda.limits
    assert lim.shape == (7, 2) and lim.dtype == np.float64
    # Published Panda limits (rad): joint 4 is always bent.
    assert lim[3, 0] == pytest.approx(-3.0718) and lim[3, 1] == pytest.approx(-0.0698)
    assert np.all(lim[:, 0] < lim[:, 1])
    assert panda.velocity_limits.shape == (7,)
    assert np.all(panda.velocity_limits > 0)


def test_fk_known_answer(panda):
    # The Panda's flange (panda_link8) at q = 0 is at (0.088, 0, 0.926) m,
    # pointing down (its published DH parameters).
    frames = panda.fk(np.zeros(7))
    flange = frames["panda_link8"]
    assert flange.shape == (4, 4)
    np.testing.assert_allclose(flange[:3, 3], [0.088, 0.0, 0.926], atol=1e-9)
    np.testing.assert_allclose(flange[:3, 2], [0.0, 0.0, -1.0], atol=1e-9)
    np.testing.assert_allclose(flange[3], [0, 0, 0, 1])
    np.testing.assert_allclose(frames["panda_link0"], np.eye(4), atol=1e-12)
    assert set(frames) == set(panda.link_names)


def test_fk_many_equals_fk(panda, rng):
    q = uniform(panda, 20, rng)
    many = panda.fk_many(q)
    for link in ("panda_link3", "panda_hand"):
        assert many[link].shape == (20, 4, 4)
        for i in range(20):
            np.testing.assert_allclose(many[link][i], panda.fk(q[i])[link], atol=1e-12)
    np.testing.assert_allclose(panda.link_pose(q[3]), panda.fk(q[3])[panda.tip_link], atol=1e-12)


def test_jacobian_matches_finite_differences(panda, rng):
    q = uniform(panda, 1, rng)[0]
    jac = panda.jacobian(q, "panda_link8")
    assert jac.shape == (6, 7)
    h = 1e-6
    for i in range(7):
        dq = np.zeros(7)
        dq[i] = h
        p1 = panda.link_pose(q + dq, "panda_link8")
        p0 = panda.link_pose(q - dq, "panda_link8")
        np.testing.assert_allclose((p1[:3, 3] - p0[:3, 3]) / (2 * h), jac[:3, i], atol=1e-6)
        # Angular part: the skew part of dR R^T.
        w = (p1[:3, :3] - p0[:3, :3]) / (2 * h) @ p0[:3, :3].T
        np.testing.assert_allclose([w[2, 1], w[0, 2], w[1, 0]], jac[3:, i], atol=1e-5)


def test_group_from_srdf():
    mbm_like = armplan.Robot.from_urdf(
        ROOT / "robots" / "panda" / "panda.urdf",
        srdf=ROOT / "robots" / "panda" / "panda.srdf",
    )
    assert mbm_like.srdf is not None
    with pytest.raises(ValueError, match="no planning group 'nope'"):
        armplan.Robot.from_urdf(
            ROOT / "robots" / "panda" / "panda.urdf",
            srdf=ROOT / "robots" / "panda" / "panda.srdf",
            group="nope",
        )
    with pytest.raises(ValueError, match="needs an SRDF"):
        armplan.Robot.from_urdf(ROOT / "robots" / "panda" / "panda.urdf", group="arm")


def test_unknown_link(panda):
    with pytest.raises(ValueError, match="no link 'wrist'"):
        panda.jacobian(np.zeros(7), "wrist")
