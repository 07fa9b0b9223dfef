"""Private numba kernels: arrays and scalars in, arrays out. Imported only from rockfall's
entry points (numba is imported lazily, never when QGIS loads the plugin).

numba's on-disk cache records the name of the module the code was compiled under; loading it
under another name fails (ModuleNotFoundError while typing). This package is imported as
``<plugin folder>.rockfall`` inside QGIS (the folder name is not fixed), as ``rockgis.rockfall``
by the tests and as plain ``rockfall`` on Dask workers, so each package name gets a cache
folder of its own: the kernels are imported here, once, with numba's CACHE_DIR pointing at
``__pycache__/pkg-<package>`` (under NUMBA_CACHE_DIR when the user set one).
"""
import importlib
import os
import sys

_MODULES = ("rng", "terrain", "rasters", "propagate")


def cache_dir():
    """The numba cache folder of the kernels under the current package name."""
    from numba.core import config as numba_config
    package = __name__.rsplit(".", 1)[0].replace(".", "_")
    base = numba_config.CACHE_DIR or os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "__pycache__")
    return os.path.join(base, "pkg-" + package)


def cache_is_cold():
    """True when the main kernel has no compiled code cached for these very source files
    (the next run compiles). numba keeps one cache folder per source path; its index is
    looked up there."""
    from . import propagate
    cache = getattr(propagate.run_pieces, "_cache", None)
    folder = getattr(cache, "_cache_path", None) or cache_dir()
    try:
        names = os.listdir(folder)
    except OSError:
        return True
    return not any(f.startswith("propagate.run_pieces") and f.endswith(".nbi") for f in names)


def _import_kernels():
    from numba.core import config as numba_config
    names = [f"{__name__}.{m}" for m in _MODULES]
    if all(n in sys.modules for n in names):
        return
    folder = cache_dir()
    old = numba_config.CACHE_DIR
    # numba picks a function's cache folder when the decorator runs (at module import), so
    # the setting is needed for these imports only
    numba_config.CACHE_DIR = folder
    try:
        for n in names:
            importlib.import_module(n)
    finally:
        numba_config.CACHE_DIR = old


_import_kernels()
