"""Shared fixtures: the repository root, the bundled scene, the shared data.

The shared benchmark data is read from ``ARMPLAN_DATA`` (default
``../shared`` beside the repository), as the Rust tests do; tests that need
it skip with one line when it is absent.
"""

import os
from pathlib import Path

import numpy as np
import pytest

import armplan

ROOT = Path(__file__).resolve().parents[2]


def shared(sub: str) -> Path:
    """``ARMPLAN_DATA/sub``, or skip the test when it is not there."""
    base = Path(os.environ.get("ARMPLAN_DATA", ROOT.parent / "shared"))
    p = base / sub
    if not p.exists():
        pytest.skip(f"skipped: {p} is absent (set ARMPLAN_DATA)")
    return p


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def scene() -> "armplan.Scene":
    return armplan.Scene.load(ROOT / "scenes" / "panda_table.toml")


@pytest.fixture(scope="session")
def panda() -> "armplan.Robot":
    return armplan.Robot.from_urdf(ROOT / "robots" / "panda" / "panda.urdf")


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(7)


def uniform(robot: "armplan.Robot", n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` configurations uniform in the joint limits, shape (n, dof)."""
    lim = robot.limits
    return rng.uniform(lim[:, 0], lim[:, 1], size=(n, robot.dof))


def densify(path: np.ndarray, step: float) -> np.ndarray:
    """The waypoints of ``path`` and states between them so that no joint
    moves more than ``step`` (rad) between consecutive rows."""
    rows = [path[:1]]
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        t = np.arange(1, n + 1)[:, None] / n
        rows.append(a + t * (b - a))
    return np.concatenate(rows)
