"""Private numba kernels: arrays and scalars in, arrays out. Import only from rockfall's
entry points (numba is imported lazily, never when QGIS loads the plugin)."""
