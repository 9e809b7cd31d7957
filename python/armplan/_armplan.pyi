"""Types of the native module ``armplan._armplan`` (re-exported by ``armplan``).

Units: metres, radians (metres for prismatic joints), seconds. Arrays are
numpy float64 unless said otherwise; ``dof`` is the number of planned joints.
"""

import os
import pathlib
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

_PathLike = Union[str, "os.PathLike[str]"]
_ArrayF = npt.NDArray[np.float64]
#: A pose: a (4, 4) homogeneous matrix, a position (3,), position + roll-pitch-yaw (6,)
#: or position + quaternion x y z w (7,); None is the identity.
_PoseLike = Optional[npt.ArrayLike]

__all__ = [
    "Checker",
    "DEFAULT_SCENE",
    "Grid",
    "PARALLEL_MIN",
    "PLANNERS",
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
    "_time_plan_rust",
    "_time_valid_batch_rust",
    "bench_run",
    "grid_algorithms",
    "load_scenarios",
    "plan",
    "postprocess_path",
    "solve",
]

__version__: str
#: Planner names accepted by ``plan(planner=...)``.
PLANNERS: List[str]
#: The repository's bundled scene (the Panda on a table), as built.
DEFAULT_SCENE: pathlib.Path
#: Batches of at least this many configurations are checked on the rayon pool.
PARALLEL_MIN: int

class PlanningError(Exception):
    """The start or goal is in collision or outside the joint limits, or no
    path was found before the time limit (the message says which)."""

@final
class Robot:
    """A robot from a URDF: planned joints (default chain, base/tip chain or
    SRDF group), limits, forward kinematics, Jacobians."""

    @staticmethod
    def from_urdf(
        path: _PathLike,
        srdf: Optional[_PathLike] = None,
        group: Optional[str] = None,
        base_link: Optional[str] = None,
        tip_link: Optional[str] = None,
    ) -> "Robot":
        """Loads a URDF; ``group`` (needs ``srdf``) plans that SRDF group's
        joints, ``base_link``/``tip_link`` the chain between them.
        FileNotFoundError for a missing file, ValueError for a malformed one."""
    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int:
        """Number of planned joints."""
    @property
    def joint_names(self) -> List[str]:
        """Planned joints, in the order of a configuration."""
    @property
    def link_names(self) -> List[str]: ...
    @property
    def limits(self) -> _ArrayF:
        """Position limits, shape (dof, 2): lower, upper (rad or m)."""
    @property
    def velocity_limits(self) -> _ArrayF:
        """Velocity limits, shape (dof,) (rad/s or m/s)."""
    @property
    def group(self) -> Optional[str]: ...
    @property
    def tip_link(self) -> str:
        """The planned chain's tip (end effector)."""
    @property
    def base_link(self) -> str: ...
    @property
    def srdf(self) -> Optional[str]: ...
    def named_state(self, name: str) -> _ArrayF:
        """SRDF group_state ``name`` over the planned joints, shape (dof,)."""
    def fk(self, q: npt.ArrayLike) -> Dict[str, _ArrayF]:
        """World pose of every link at ``q`` (dof,): {link: (4, 4)} (m)."""
    def fk_many(self, q: npt.ArrayLike) -> Dict[str, _ArrayF]:
        """Poses for a batch ``Q`` (N, dof): {link: (N, 4, 4)} (m)."""
    def link_pose(self, q: npt.ArrayLike, link: Optional[str] = None) -> _ArrayF:
        """One link's (4, 4) world pose (default: the tip)."""
    def jacobian(self, q: npt.ArrayLike, link: Optional[str] = None) -> _ArrayF:
        """Geometric Jacobian (6, dof) of ``link``'s origin (default: the tip)
        in the world frame: rows 0-2 linear (m/s), 3-5 angular (rad/s)."""

@final
class World:
    """Named obstacles; sizes in metres; cylinders and capsules along z."""

    def __new__(cls) -> "World": ...
    def add_box(self, name: str, size: npt.ArrayLike, pose: _PoseLike = None) -> None:
        """A box with full edge lengths ``size`` (3,) (m)."""
    def add_sphere(self, name: str, radius: float, pose: _PoseLike = None) -> None: ...
    def add_cylinder(self, name: str, radius: float, length: float, pose: _PoseLike = None) -> None:
        """A solid cylinder along z, full ``length`` (m)."""
    def add_capsule(self, name: str, radius: float, length: float, pose: _PoseLike = None) -> None:
        """A capsule along z; ``length`` of its cylindrical part (m)."""
    def add_mesh(
        self,
        name: str,
        path: Optional[_PathLike] = None,
        vertices: Optional[npt.ArrayLike] = None,
        faces: Optional[npt.ArrayLike] = None,
        scale: Union[float, npt.ArrayLike, None] = None,
        pose: _PoseLike = None,
    ) -> None:
        """A mesh file (STL/OBJ/COLLADA) or ``vertices`` (N, 3) + ``faces`` (M, 3)."""
    def add_point_cloud(
        self, name: str, points: npt.ArrayLike, radius: float, pose: _PoseLike = None
    ) -> None:
        """Points (N, 3) (m), each a ball of ``radius`` (m)."""
    @property
    def names(self) -> List[str]: ...
    def pose(self, name: str) -> _ArrayF:
        """Obstacle ``name``'s (4, 4) pose."""
    def __len__(self) -> int: ...
    def __contains__(self, name: str, /) -> bool: ...

@final
class Checker:
    """Sphere-model collision checker: joint limits, robot vs world and itself."""

    def __new__(
        cls,
        robot: Robot,
        world: Optional[World] = None,
        srdf: Optional[_PathLike] = None,
        spheres: Optional[_PathLike] = None,
        padding: float = 0.0,
        strict_acm: bool = False,
        resolution: Optional[float] = None,
    ) -> "Checker":
        """``srdf`` (default: the robot's) disables its link pairs; ``spheres``
        a sphere file (default: the URDF's spheres or NAME.spheres.toml beside
        it); ``padding`` grows every sphere (m); ``resolution`` is the edge
        step (rad, default 0.02)."""
    @property
    def robot(self) -> Robot: ...
    @property
    def world(self) -> World: ...
    @property
    def dof(self) -> int: ...
    @property
    def resolution(self) -> float: ...
    @property
    def sphere_count(self) -> int: ...
    @property
    def validity_checks(self) -> int: ...
    def is_valid(self, q: npt.ArrayLike) -> bool:
        """Within the limits and collision-free at ``q`` (dof,)."""
    def is_valid_many(self, q: npt.ArrayLike, parallel: bool = True) -> npt.NDArray[np.bool_]:
        """Validity of each row of ``Q`` (N, dof): bool (N,); 8 configurations
        at once, no GIL, rayon-parallel when ``parallel`` and N >= 4096."""
    def contacts(self, q: npt.ArrayLike) -> List[Tuple[str, str]]:
        """Every contact at ``q``: (link, obstacle) or (link, link)."""
    def motion_valid(self, a: npt.ArrayLike, b: npt.ArrayLike, certified: bool = False) -> bool:
        """The straight edge a -> b is free (sampled at the resolution, or
        proved free everywhere with ``certified``)."""
    def path_certified(self, path: npt.ArrayLike) -> bool:
        """Every waypoint valid and every segment of ``path`` (K, dof) certified."""

@final
class Query:
    """A start -> goal pair of a scene."""

    @property
    def name(self) -> str: ...
    @property
    def start(self) -> _ArrayF: ...
    @property
    def goal(self) -> _ArrayF: ...

@final
class Scene:
    """A loaded scene: robot, obstacles, checker, queries."""

    @staticmethod
    def load(
        path: _PathLike,
        request: Optional[_PathLike] = None,
        robot: Optional[_PathLike] = None,
        srdf: Optional[_PathLike] = None,
        group: Optional[str] = None,
        spheres: Optional[_PathLike] = None,
        strict_acm: bool = False,
    ) -> "Scene":
        """Our .toml/.json scene, or a MoveIt PlanningScene .yaml (with
        ``robot=`` a URDF and ``request=`` a MotionPlanRequest .yaml)."""
    @property
    def path(self) -> str: ...
    @property
    def robot(self) -> Robot: ...
    @property
    def world(self) -> World: ...
    @property
    def checker(self) -> Checker: ...
    @property
    def queries(self) -> List[Query]:
        """The scene's queries, then the request's."""
    @property
    def request(self) -> Optional[Query]: ...
    @property
    def warnings(self) -> List[str]: ...
    def query(self, name: Optional[str] = None) -> Query: ...
    def read_request(self, path: _PathLike) -> Query:
        """A MotionPlanRequest's start and goal (its other joint values not applied)."""
    def named_state(self, name: str) -> _ArrayF: ...

@final
class Trajectory:
    """Samples of a timed path (trapezoidal profile per segment, rest to rest)."""

    @property
    def t(self) -> _ArrayF:
        """Times (M,) (s)."""
    @property
    def q(self) -> _ArrayF:
        """Positions (M, dof)."""
    @property
    def qd(self) -> _ArrayF:
        """Velocities (M, dof) (rad/s or m/s)."""
    @property
    def duration(self) -> float: ...
    def __len__(self) -> int: ...

@final
class Plan:
    """The result of :func:`plan`."""

    @property
    def path(self) -> _ArrayF:
        """Final path (K, dof), every segment certified collision-free."""
    @property
    def raw_path(self) -> _ArrayF:
        """The planner's own path."""
    @property
    def trajectory(self) -> Trajectory: ...
    @property
    def stats(self) -> Dict[str, Any]:
        """The trajectory JSON's stats: planning_time_s, simplify_time_s,
        iterations, nodes, validity_checks, motion_checks, path_length_raw,
        path_length, certified."""
    @property
    def termination(self) -> str: ...
    @property
    def planner(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def joint_names(self) -> List[str]: ...
    def to_json(self) -> str:
        """The trajectory file ``armplan plan`` writes."""

@final
class Solution:
    """The result of :func:`solve` (the planner alone)."""

    @property
    def path(self) -> Optional[_ArrayF]: ...
    @property
    def termination(self) -> str: ...
    @property
    def success(self) -> bool: ...
    @property
    def stats(self) -> Dict[str, Any]:
        """time_s, iterations, nodes, validity_checks, motion_checks."""

@final
class Roadmap:
    """A PRM roadmap of one checker's free space."""

    @staticmethod
    def build(
        checker: Checker,
        nodes: int = 1000,
        seed: int = 1,
        lazy: bool = False,
        connection: str = "nearest",
        k: Optional[int] = None,
    ) -> "Roadmap": ...
    @staticmethod
    def load(path: _PathLike, checker: Checker) -> "Roadmap": ...
    def save(self, path: _PathLike) -> None: ...
    def query(self, start: npt.ArrayLike, goal: npt.ArrayLike) -> Optional[_ArrayF]:
        """Shortest roadmap path (K, dof) or None when not connected."""
    @property
    def nodes(self) -> _ArrayF: ...
    @property
    def edge_count(self) -> int: ...
    @property
    def dof(self) -> int: ...
    @property
    def lazy(self) -> bool: ...
    def __len__(self) -> int: ...

@final
class Grid:
    """A 2D occupancy grid; cell (x, y) = (column, row); occupancy[y, x] True = blocked."""

    def __new__(cls, occupancy: npt.ArrayLike) -> "Grid": ...
    @staticmethod
    def load(path: _PathLike) -> "Grid": ...
    @property
    def occupancy(self) -> npt.NDArray[np.bool_]: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def resolution(self) -> float: ...
    @property
    def origin(self) -> Tuple[float, float, float]: ...
    def plan(
        self,
        start: Tuple[int, int],
        goal: Tuple[int, int],
        algo: str = "astar",
        connectivity: int = 8,
        corner_cutting: bool = False,
        weight: float = 1.0,
    ) -> Tuple[npt.NDArray[np.int64], float]: ...

def plan(
    checker: Checker,
    start: npt.ArrayLike,
    goal: npt.ArrayLike,
    planner: str = "rrt-connect",
    time_limit: float = 1.0,
    seed: int = 1,
    simplify: bool = True,
    shortcuts: int = 200,
    smooth: int = 0,
    max_accel: float = 2.0,
) -> Plan:
    """Plans start -> goal (dof,), post-processes until every segment is
    certified, and times it (URDF velocity limits, ``max_accel`` rad/s^2).
    PlanningError / ValueError / KeyboardInterrupt; runs without the GIL."""

def solve(
    checker: Checker,
    start: npt.ArrayLike,
    goal: npt.ArrayLike,
    planner: str = "rrt-connect",
    time_limit: float = 1.0,
    seed: int = 1,
) -> Solution:
    """The planner alone."""

def postprocess_path(
    checker: Checker,
    path: npt.ArrayLike,
    shortcuts: int = 100,
    seed: int = 1,
    time_limit: float = 10.0,
) -> _ArrayF:
    """Shortcut, then repair until every segment is certified (``armplan.postprocess``)."""

def grid_algorithms() -> List[str]: ...
def load_scenarios(path: _PathLike) -> List[Dict[str, Any]]: ...
def bench_run(
    suite_path: _PathLike,
    runs: Optional[int] = None,
    threads: Optional[int] = None,
    planners: Optional[Sequence[str]] = None,
    data: Optional[_PathLike] = None,
    group: Optional[str] = None,
    shard: Optional[str] = None,
) -> List[str]: ...
def _time_plan_rust(
    checker: Checker,
    start: npt.ArrayLike,
    goal: npt.ArrayLike,
    planner: str = "rrt-connect",
    time_limit: float = 1.0,
    seed: int = 1,
    simplify: bool = True,
    reps: int = 1000,
) -> float: ...
def _time_valid_batch_rust(checker: Checker, q: npt.ArrayLike, reps: int = 10) -> float: ...
