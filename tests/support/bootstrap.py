"""Register the repository as package ``rockgis`` and ``tests/support`` as ``rockgis_dev``.

The plugin uses relative imports only: QGIS imports it under its folder name, which is not
fixed (a clone may be called anything). Development scripts and the tests import it under the
fixed name ``rockgis`` instead; this is the one place that does it. A script outside the
package loads this file by path, once, and then imports everything else by name::

    import runpy
    runpy.run_path(str(REPO_ROOT / "tests" / "support" / "bootstrap.py"))["register"]()
    from rockgis.rockfall import simulate           # the plugin's packages
    from rockgis_dev.qgis_process_runner import QgisProcess   # the development code

Registering twice returns the package registered first.
"""
import importlib.util
import pathlib
import sys

#: The repository root (this file is tests/support/bootstrap.py).
REPO_ROOT = pathlib.Path(__file__).resolve().parent.parent.parent

PACKAGE_NAME = "rockgis"
DEV_PACKAGE_NAME = "rockgis_dev"


def _load(name, folder):
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(
        name, folder / "__init__.py", submodule_search_locations=[str(folder)])
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def register(root=None):
    """Import the repository at ``root`` (default: this one) as package ``rockgis``, and its
    ``tests/support`` as ``rockgis_dev``; returns the ``rockgis`` module."""
    root = pathlib.Path(root).resolve() if root is not None else REPO_ROOT
    package = _load(PACKAGE_NAME, root)
    _load(DEV_PACKAGE_NAME, root / "tests" / "support")
    return package
