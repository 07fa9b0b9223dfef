"""Fill numba's on-disk cache of the kernels: a tiny simulation that calls each of them once.

The kernels are compiled lazily, at their first call (importing them compiles nothing), and
numba keeps the machine code in its cache folder (see kernel/__init__.py). Run in a process
of its own (``rockgis_plugin/kernel_warmup.py`` starts one when QGIS loads the plugin and the
cache is cold), the compilation holds no lock of the program that waits for it; that program
then loads the kernels from the cache in a second or two.

The simulation is built by the same public API as a real run (Terrain, Releases, a coverage
raster through CoverageTable.index_raster, simulate), so the kernels are compiled for the
argument types a real run passes them: a run afterwards compiles nothing.
"""
import os
import sys

import numpy as np


def _compile_time():
    """What compiling the kernels from a cold cache takes, for messages and help texts, by the
    numba that will compile them (read from its metadata: importing numba takes seconds).

    Measured on a 2-core machine with compile_kernels: Debian 12, numba 0.56: 34 s of CPU, 66 s
    of wall-clock time while other work shared the cores; Debian 13, numba 0.61: 334 s of CPU,
    388 s of wall-clock time beside a test run (the parallel kernel takes LLVM far longer).
    """
    try:
        from importlib.metadata import version

        major, minor = (int(p) for p in version("numba").split(".")[:2])
    except Exception:  # no metadata (a numba copied by hand): give the range
        return "one to about six minutes on a 2-core machine, by numba version"
    if (major, minor) >= (0, 60):
        return "about six minutes on a 2-core machine with numba {}.{}".format(major, minor)
    return "about a minute on a 2-core machine"


COMPILE_TIME = _compile_time()

#: Printed (stdout) once the cache is filled: the parent reads it as success.
DONE_LINE = "rockgis-kernel-warmup: done"


# The public entry points of the kernel cache: the adapters use these, never rockfall.kernel
# (private). Each imports numba, so call them only where a simulation is about to run.

def load_kernels():
    """Import the numba kernels (each package name has its own numba cache folder: see
    rockfall/kernel/__init__.py); nothing is compiled before a kernel's first call."""
    from . import kernel  # noqa: F401  (importing it loads the kernels)


def kernel_cache_is_cold():
    """True when no compiled kernel of this package name is cached yet (the next run
    compiles, for about COMPILE_TIME)."""
    from . import kernel
    return kernel.cache_is_cold()


def compile_kernels():
    """Run a tiny simulation (a 12 x 12 m slope, two blocks, fragmentation on) so that numba
    compiles and caches every kernel a simulation uses. Returns the SimulationResult."""
    from .coverage import CoverageTable
    from .params import Params
    from .releases import Releases
    from .simulate import simulate
    from .terrain import Terrain

    rows, cols = 12, 12
    # a 35 degree slope facing south (row 0 is the top), onto a flat runout
    dem = np.maximum(0.0, 0.7 * (rows - 4 - np.arange(rows, dtype=np.float64)))
    dem = np.repeat(dem[:, None], cols, axis=1)
    terrain = Terrain(dem, 0.0, float(rows), 1.0, 1.0)
    table = CoverageTable.default()
    coverage = np.full(terrain.shape, int(table.codes[0]), dtype=np.int32)
    releases = Releases([6.0, 6.5], [10.5, 10.5], 2.0, [4.0, 0.5])
    return simulate(terrain, releases, Params(), coverage=coverage, table=table, seed=1,
                    trajectories=True)


def main(argv=None):
    """Command line of the warm-up process: ``[expected major.minor [numba version]]``.

    The parent passes its own Python and numba versions: a cache written by another
    interpreter or another numba would not be read back, so a mismatch is an error (exit 3),
    not a warm-up.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    here = "{}.{}".format(*sys.version_info[:2])
    if argv and argv[0] != here:
        sys.stderr.write("this is Python {} ({}), QGIS runs Python {}\n".format(
            here, sys.executable, argv[0]))
        return 3
    try:
        import numba
    except ImportError as err:
        sys.stderr.write("numba cannot be imported by {}: {}\n".format(sys.executable, err))
        return 3
    if len(argv) > 1 and argv[1] and argv[1] != numba.__version__:
        sys.stderr.write("this Python has numba {}, QGIS has numba {}\n".format(
            numba.__version__, argv[1]))
        return 3
    if hasattr(os, "nice"):
        # the user's QGIS comes first on a machine with few cores
        os.nice(10)
    compile_kernels()
    sys.stdout.write(DONE_LINE + "\n")
    sys.stdout.flush()
    return 0
