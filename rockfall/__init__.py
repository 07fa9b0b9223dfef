"""RockGIS model: rockfall simulation with fragmentation, QGIS-free (numpy, scipy, numba)."""
