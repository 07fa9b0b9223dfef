#!/usr/bin/env python3
"""Run pytest with the QGIS bindings, Qt and GDAL's Python out of reach.

    python3 tests/support/without_qgis.py [PYTEST ARGS]     (make test-model)

The model tier (tests/model) must run on a machine with numpy, scipy, numba, pytest and
hypothesis only; ``make test`` runs it this way even where QGIS is installed, so that a model
test (or the model package) that comes to import QGIS or GDAL fails at once, not on the first
machine without them. pytest's exit status is passed on; "no tests collected" (5) is a failure.
"""
import importlib.abc
import sys

#: Top-level packages the model tier must not need.
BLOCKED = ("qgis", "osgeo", "PyQt5", "PyQt6", "processing")


class _Blocked(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        if fullname.split(".")[0] in BLOCKED:
            raise ModuleNotFoundError(
                "{} is blocked: the model tier runs without QGIS and GDAL "
                "(tests/support/without_qgis.py)".format(fullname), name=fullname)
        return None


def main(args):
    sys.meta_path.insert(0, _Blocked())
    import pytest
    status = int(pytest.main(args))
    if status == 5:
        print("without_qgis: no tests collected", file=sys.stderr)
        return 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
