"""The model tier: tests of the QGIS-free package ``rockfall/`` (kernel physics against closed
forms, fragmentation, raster merge, statistics, density, property-based runs).

Nothing here may need QGIS or GDAL: ``make test`` runs this tier through
tests/support/without_qgis.py, which blocks both. Shared cases are in
``rockgis_dev.kernel_cases`` and the plain-Python oracle in ``rockgis_dev.oracle``
(tests/support). Every test of the tier is marked ``model``, so ``-m model`` selects it from a
run of the whole suite.
"""
import pathlib

import pytest

HERE = pathlib.Path(__file__).resolve().parent


def pytest_collection_modifyitems(config, items):
    for item in items:
        if HERE in pathlib.Path(str(item.fspath)).resolve().parents:
            item.add_marker(pytest.mark.model)
