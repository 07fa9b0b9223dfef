"""RockGIS model: lumped-mass rockfall propagation with fragmentation (Matas et al. 2017).

QGIS-free (numpy, scipy, numba). numba is imported only when a simulation runs.

    from rockfall import Terrain, CoverageTable, Releases, Params, simulate
    result = simulate(Terrain(dem, x_min, y_max, 1.0, 1.0), Releases(x, y, 20.0, 1.0),
                      Params(), seed=1)
"""
from .coverage import CoverageTable
from .params import Params
from .releases import Releases
from .simulate import STATUS_NAMES, Cancelled, SimulationResult, simulate
from .terrain import Terrain

__all__ = ["CoverageTable", "Params", "Releases", "STATUS_NAMES", "Cancelled",
           "SimulationResult", "simulate", "Terrain"]
