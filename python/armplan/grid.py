"""2D occupancy grids and their planners (the mobile base).

Cells are ``(x, y)``: column x, row y, row 0 at the top, so
``occupancy[y, x]`` is True where a cell is blocked. Lengths are in cells
(straight moves 1, diagonal moves sqrt(2)).

>>> import numpy as np
>>> from armplan import grid
>>> occ = np.zeros((10, 10), bool); occ[2:8, 5] = True
>>> path, length = grid.plan(occ, (0, 5), (9, 5))
>>> path[0].tolist(), path[-1].tolist()
([0, 5], [9, 5])
"""

from __future__ import annotations

import os
from typing import Any, Dict, List, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._armplan import Grid, grid_algorithms, load_scenarios as _load_scenarios

#: Names accepted by ``algo=``: astar, dijkstra, bfs, jps, theta, lazy-theta, dt, dstar-lite.
ALGORITHMS: List[str] = list(grid_algorithms())

PathLike = Union[str, "os.PathLike[str]"]


def plan(
    occupancy: npt.ArrayLike,
    start: Tuple[int, int],
    goal: Tuple[int, int],
    algo: str = "astar",
    connectivity: int = 8,
    corner_cutting: bool = False,
    weight: float = 1.0,
) -> Tuple[npt.NDArray[np.int64], float]:
    """Plans on an ``(H, W)`` occupancy array (True = blocked).

    Returns ``(path, length)``: ``path`` an ``(K, 2)`` int array of cells
    ``(x, y)`` from ``start`` to ``goal`` (any-angle planners give the
    turning points only), ``length`` in cells. ``algo`` is one of
    :data:`ALGORITHMS`; ``connectivity`` 4 or 8; ``corner_cutting`` lets a
    diagonal move pass one blocked orthogonal neighbour; ``weight >= 1``
    weights A*'s heuristic. Raises :class:`armplan.PlanningError` when no
    path exists and ``ValueError`` for a start or goal outside the grid or
    blocked. For many queries on one grid, build a :class:`Grid` once.
    """
    return Grid(occupancy).plan(start, goal, algo, connectivity, corner_cutting, weight)


def load_map(path: PathLike) -> npt.NDArray[np.bool_]:
    """Reads a map (Moving AI ``.map``, ROS ``.yaml``, ``.pgm``/``.png``, or
    ASCII) as an ``(H, W)`` bool array, True where blocked or unknown."""
    return Grid.load(path).occupancy


def load_scenarios(path: PathLike) -> List[Dict[str, Any]]:
    """Reads a Moving AI ``.scen`` file: one dict per row with ``bucket``,
    ``map``, ``width``, ``height``, ``start`` and ``goal`` (``(x, y)``) and
    ``optimal_length`` (cells; 0 between distinct cells means no path)."""
    return list(_load_scenarios(path))


__all__ = ["ALGORITHMS", "Grid", "load_map", "load_scenarios", "plan"]
