"""The plugin as qgis_process users meet it: loaded, its provider and algorithms listed."""

import numpy as np
import pytest
from osgeo import gdal

from rockgis_dev import qgis_process_runner
from rockgis_dev.qgis_process_runner import QgisProcessError, parse_json, parameter_args
from rockgis.algorithms import ALGORITHMS


def test_plugin_is_loaded_with_its_provider(qgis_process):
    result = qgis_process.plugins()
    assert "rockgis" in result.stdout
    assert "rockgis" in qgis_process.loaded_plugins()  # marked with '*'


def test_list_shows_the_provider_and_its_algorithms(qgis_process):
    doc = parse_json(qgis_process.check_call("--json", "list").stdout)
    provider = doc["providers"]["rockgis"]
    assert provider["name"] == "RockGIS"
    assert provider["is_active"]
    expected = sorted("rockgis:" + cls.ALG_ID for cls in ALGORITHMS)
    assert sorted(provider["algorithms"]) == expected
    assert qgis_process.list_algorithms() == expected


def test_run_parses_json_and_reports_failures(qgis_process, tmp_path):
    """The harness itself, on a core algorithm (so it is tested before ours exist)."""
    path = str(tmp_path / "ones.tif")
    ds = gdal.GetDriverByName("GTiff").Create(path, 3, 2, 1, gdal.GDT_Float32)
    ds.SetGeoTransform((0.0, 1.0, 0.0, 2.0, 0.0, -1.0))
    ds.GetRasterBand(1).WriteArray(np.arange(6.0).reshape(2, 3))
    ds = None
    doc = qgis_process.run("native:rasterlayerstatistics", INPUT=path, BAND=1)
    assert doc["results"]["SUM"] == pytest.approx(15.0)

    missing = str(tmp_path / "no.tif")
    raw = qgis_process.run_raw("native:rasterlayerstatistics", INPUT=missing, BAND=1)
    assert raw.returncode != 0
    assert "no.tif" in raw.stderr
    with pytest.raises(QgisProcessError) as info:
        qgis_process.run("native:rasterlayerstatistics", INPUT=missing, BAND=1)
    assert info.value.returncode == raw.returncode
    assert "no.tif" in info.value.stderr


def test_parse_json_tolerates_noise():
    assert parse_json('{"a": 1}') == {"a": 1}
    noisy = 'Warning: setapi() is deprecated\n  {"results": {"OUTPUT": "x"}}\ntrailing\n'
    assert parse_json(noisy) == {"results": {"OUTPUT": "x"}}
    assert parse_json('{broken\n{"b": [1, 2]}') == {"b": [1, 2]}
    with pytest.raises(ValueError, match="no JSON"):
        parse_json("ERROR: nothing here")


def test_parameter_args():
    assert parameter_args({"A": 1.5, "FLAG": True, "OFF": False, "L": ["x", "y"]}) == [
        "A=1.5", "FLAG=true", "OFF=false", "L=x", "L=y"]
    assert qgis_process_runner.PROVIDER == "rockgis"
