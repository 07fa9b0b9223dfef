"""Test set-up shared by both tiers: the plugin as package ``rockgis``, tests/support as
``rockgis_dev``, and the plugin tier's QGIS fixtures when the QGIS bindings are there.

Two tiers:
    tests/model   the model package ``rockfall/`` (kernel, fragmentation, rasters,
                  statistics): numpy, scipy, numba, pytest and hypothesis, no QGIS and no
                  GDAL. ``make test`` runs it with both imports blocked
                  (tests/support/without_qgis.py), so it cannot come to need them unseen.
    tests/*.py    the plugin tier: the algorithms in QGIS, qgis_process, the desktop, the
                  demo; its fixtures are in tests/support/qgis_fixtures.py.

Run with ``/usr/bin/python3 -m pytest --import-mode=importlib`` (``make test`` does): that
interpreter has the QGIS bindings.

Fixtures here: repo_root (session) pathlib.Path of the repository root; the QGIS ones are
listed in tests/support/qgis_fixtures.py.
"""

import os
import pathlib
import runpy
import sys

# numba before QGIS: the order a test run can rely on (see ARCHITECTURE.md, qgis/QGIS#63594);
# one test checks the other order in a subprocess.
import numba
import numpy
import pytest
import scipy

REPO_ROOT = pathlib.Path(__file__).resolve().parent.parent
TESTS_DIR = REPO_ROOT / "tests"

# The repository as package ``rockgis`` whatever its folder is called (CI clones into any
# folder), and tests/support as ``rockgis_dev``: tests/support/bootstrap.py, the one place
# that does it, before any test imports either.
runpy.run_path(str(TESTS_DIR / "support" / "bootstrap.py"))["register"]()

try:
    import qgis.core  # noqa: F401
except ImportError:  # the model tier alone (or a machine without QGIS)
    HAVE_QGIS = False
else:
    HAVE_QGIS = True
    from rockgis_dev.qgis_fixtures import *  # noqa: F401,F403 (the plugin tier's fixtures)


def pytest_report_header(config):
    if HAVE_QGIS:
        from osgeo import gdal
        from qgis.core import Qgis
        versions = "QGIS {} | GDAL {}".format(Qgis.QGIS_VERSION, gdal.__version__)
    else:
        versions = "no QGIS (model tier)"
    return [
        "RockGIS test environment: {} | numpy {} | numba {} | scipy {} | Python {}".format(
            versions, numpy.__version__, numba.__version__, scipy.__version__,
            sys.version.split()[0]),
        "repository root: {}".format(REPO_ROOT),
    ]


@pytest.fixture(scope="session")
def repo_root():
    return REPO_ROOT


_EXIT_STATUS = {}


def pytest_sessionfinish(session, exitstatus):
    _EXIT_STATUS["status"] = int(exitstatus)


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    """End the process with pytest's own exit status once everything is reported, before
    Qt and QGIS objects are destroyed in an order that can crash the interpreter."""
    if "status" in _EXIT_STATUS and "qgis.core" in sys.modules:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(_EXIT_STATUS["status"])
