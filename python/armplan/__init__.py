"""armplan: collision-free motion planning for robot arms, from Python.

Robots from URDF (planned joints: a chain or an SRDF group), forward
kinematics and Jacobians, a sphere-model collision checker (8
configurations at once), sampling planners (RRT-Connect, RRT, RRT*, PRM,
PRM*, lazy PRM, parallel RRT-Connect), certified post-processing and timed
trajectories; PRM roadmaps; 2D grid planners (`armplan.grid`); benchmark
suites (`armplan.bench`). numpy in and out; units are metres, radians and
seconds. Every long call runs without the GIL; planning stops on Ctrl-C.

>>> import armplan
>>> scene = armplan.Scene.load(armplan.DEFAULT_SCENE)
>>> q = scene.queries[0]
>>> p = armplan.plan(scene.checker, q.start, q.goal)
>>> p.path.shape[1]
7
"""

from ._armplan import (
    DEFAULT_SCENE,
    PLANNERS,
    Checker,
    Plan,
    PlanningError,
    Query,
    Roadmap,
    Robot,
    Scene,
    Solution,
    Trajectory,
    World,
    __version__,
    plan,
    postprocess_path as postprocess,
    solve,
)
from . import bench, grid

__all__ = [
    "DEFAULT_SCENE",
    "PLANNERS",
    "Checker",
    "Plan",
    "PlanningError",
    "Query",
    "Roadmap",
    "Robot",
    "Scene",
    "Solution",
    "Trajectory",
    "World",
    "__version__",
    "bench",
    "grid",
    "plan",
    "postprocess",
    "solve",
]
