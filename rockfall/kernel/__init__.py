"""Private numba kernels: arrays and scalars in, arrays out. Import only from rockfall's
entry points (numba is imported lazily, never when QGIS loads the plugin)."""
import importlib
import sys

_MODULES = ("rng", "terrain", "propagate", "rasters")


def flush_stale_caches():
    """Drop the on-disk numba caches of the kernels.

    numba's cache records the module name the code was compiled under; when the same files
    are later imported under another package name (the plugin folder's name is not fixed),
    loading that cache fails with ModuleNotFoundError. Flushing makes numba compile afresh
    under the current name. Returns True when something was flushed.
    """
    from numba.core.registry import CPUDispatcher
    flushed = False
    for name in _MODULES:
        mod = sys.modules.get(f"{__name__}.{name}") or importlib.import_module(
            f".{name}", __name__)
        for obj in vars(mod).values():
            cache = getattr(obj, "_cache", None) if isinstance(obj, CPUDispatcher) else None
            if cache is not None:
                cache.flush()
                flushed = True
    return flushed


def call_with_cache_recovery(fn, *args, **kwargs):
    """Call fn; if a stale kernel cache from another import name breaks it, flush and retry."""
    from numba.core.errors import TypingError
    try:
        return fn(*args, **kwargs)
    except (ModuleNotFoundError, TypingError) as exc:
        # loading a callee's stale cache during typing surfaces as a TypingError
        if "No module named" not in str(exc) or not flush_stale_caches():
            raise
        return fn(*args, **kwargs)
