"""The one table of parameters (rockfall.params) and what derives from it: Params and its
validation, the declarations of simulaterockfall and calibrate, the calibrated parameter file,
the demo's values; and the shared readers of the adapters (percentages, CRS rule, numbers)."""

import math
import runpy

import numpy as np
import pytest
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsProcessingContext,
    QgsProcessingException,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterNumber,
    QgsRectangle,
)

from rockgis.rockfall import params as P
from rockgis.rockfall.params import MODEL_KEYS, PARAMETERS, ParameterError, Params

ADVANCED = QgsProcessingParameterDefinition.Flag.FlagAdvanced


def _outside(spec):
    """A value the model refuses for ``spec`` (below its minimum or above its maximum)."""
    if spec.minimum is not None:
        return spec.minimum if spec.open_min else spec.minimum - 1
    return spec.maximum if spec.open_max else spec.maximum + 1


def test_params_defaults_are_the_table_defaults():
    params = Params()
    for spec in P.MODEL_PARAMETERS:
        assert getattr(params, spec.field) == spec.default, spec.key
    assert params.validate() is params


@pytest.mark.parametrize("spec", [s for s in P.MODEL_PARAMETERS if s.kind != "bool"
                                  and (s.minimum is not None or s.maximum is not None)],
                         ids=lambda s: s.key)
def test_validation_error_carries_field_and_key(spec):
    with pytest.raises(ParameterError) as info:
        Params(**{spec.field: _outside(spec)}).validate()
    assert info.value.field == spec.field
    assert info.value.key == spec.key
    assert isinstance(info.value, ValueError)
    assert spec.field in str(info.value)


def test_only_the_threshold_may_be_infinite():
    assert Params(energy_threshold_kj=math.inf).validate()
    with pytest.raises(ParameterError) as info:
        Params(max_path_m=math.inf).validate()
    assert info.value.key == "MAX_PATH"
    with pytest.raises(ParameterError, match="NaN"):
        Params(cone_angle_deg=float("nan")).validate()


def test_open_bounds_have_a_dialog_bound_inside_them():
    for spec in PARAMETERS:
        low, high = spec.dialog_bounds()
        if spec.open_min:
            assert low is not None and low > spec.minimum, spec.key
            spec.check(float(low) if spec.kind == "float" else low)
        if spec.open_max:
            assert high is not None and high < spec.maximum, spec.key
            spec.check(high)
        assert spec.help.strip() and spec.title.strip(), spec.key


@pytest.mark.parametrize("alg_id", ["simulaterockfall", "calibrate"])
def test_declarations_come_from_the_table(registry, alg_id):
    alg = registry.createAlgorithmById("rockgis:" + alg_id)
    for spec in PARAMETERS:
        param = alg.parameterDefinition(spec.key)
        assert param is not None, (alg_id, spec.key)
        if not (alg_id == "calibrate" and spec.key == "REPETITIONS"):
            assert param.defaultValue() == spec.default, spec.key
            assert param.help() == spec.help, spec.key
        assert param.description() == spec.title, spec.key
        assert bool(param.flags() & ADVANCED) == spec.advanced, spec.key
        if spec.kind == "bool":
            continue
        kind = (QgsProcessingParameterNumber.Type.Integer if spec.integer
                else QgsProcessingParameterNumber.Type.Double)
        assert param.dataType() == kind, spec.key
        low, high = spec.dialog_bounds()
        if low is not None:
            assert param.minimum() == low, spec.key
        if high is not None:
            assert param.maximum() == high, spec.key


def test_calibrate_offers_the_simulation_inputs_of_simulaterockfall(registry):
    sim = registry.createAlgorithmById("rockgis:simulaterockfall")
    cal = registry.createAlgorithmById("rockgis:calibrate")
    shared = [p.name() for p in sim.parameterDefinitions()
              if not p.isDestination() and cal.parameterDefinition(p.name()) is not None]
    for key in ("DEM", "COVERAGE", "COVERAGE_TABLE", "SOURCES", "IBSD", "IBSD_FIELD"):
        assert key in shared
    for key in shared:
        a, b = sim.parameterDefinition(key), cal.parameterDefinition(key)
        assert (a.type(), a.description()) == (b.type(), b.description()), key
    assert cal.parameterDefinition("REPETITIONS").defaultValue() == 5


def test_model_value_refused_by_the_model_names_the_key(registry):
    """ROCK_DENSITY 0 is refused by the model (> 0), and the message starts with the key,
    taken from the error's ``key``, not from its text."""
    from rockgis.rockgis_plugin.simulation_inputs import read_params

    alg = registry.createAlgorithmById("rockgis:simulaterockfall")
    with pytest.raises(QgsProcessingException) as info:
        read_params(alg, {"ROCK_DENSITY": 0.0}, QgsProcessingContext())
    assert str(info.value).startswith("ROCK_DENSITY: parameter rock_density = 0.0: must be > ")


def test_parameter_file_keys_and_types():
    from rockgis.rockgis_plugin.calibration_io import simulation_parameters

    values = simulation_parameters(Params(cone_angle_deg=20.0), 3, 2, 1)
    assert set(values) == set(MODEL_KEYS) | {"DEFAULT_CLASS", "SEED", "REPETITIONS"}
    assert values["CONE_ANGLE"] == 20.0
    for spec in P.MODEL_PARAMETERS:
        expected = bool if spec.kind == "bool" else int if spec.integer else float
        assert type(values[spec.key]) is expected, spec.key
    assert (values["SEED"], values["REPETITIONS"], values["DEFAULT_CLASS"]) == (3, 2, 1)


def test_demo_uses_the_papers_values(repo_root):
    demo = runpy.run_path(str(repo_root / "resources" / "demo" / "run_demo.py"))
    values = demo["simulation_parameters"]()
    assert values == {"FRAGMENTATION": True, "ENERGY_THRESHOLD": 8000.0,
                      "SURVIVAL_PROBABILITY": 0.7, "POWER_LAW_C": 0.02, "POWER_LAW_B": 1.0,
                      "CONE_ANGLE": 10.0, "RESTITUTION_VARIATION": 0.15, "SEED": 1}


# --- the shared readers of the adapters -----------------------------------------------------

@pytest.mark.parametrize("text, expected", [
    ("50,80,80, 99", [50.0, 80.0, 99.0]), ("99;50", [50.0, 99.0]), ("100", [100.0]),
])
def test_percentages_accepted(text, expected):
    from rockgis.rockgis_plugin.density import parse_percentages

    assert parse_percentages(text, "KEY") == expected


@pytest.mark.parametrize("text, words", [
    ("0,50", ["KEY", "(0, 100]", "0"]), ("100.5", ["KEY", "100.5"]), ("-5", ["KEY", "-5"]),
    ("nan", ["KEY"]), ("", ["KEY", "empty"]), ("5x", ["KEY", "5x"]),
])
def test_percentages_refused(text, words):
    from rockgis.rockgis_plugin.density import parse_percentages

    with pytest.raises(QgsProcessingException) as info:
        parse_percentages(text, "KEY")
    for word in words:
        assert word in str(info.value), (word, str(info.value))


@pytest.mark.parametrize("what", ["DEM", "layer"])
def test_crs_rule_refuses_feet(qgis_app, what):
    """One CRS rule for the DEM and the analysed layers: metres only (EPSG:2277, NAD83 /
    Texas Central in US feet, is projected but not in metres)."""
    from rockgis.rockgis_plugin.crs_scale import require_metric_crs

    crs = QgsCoordinateReferenceSystem("EPSG:2277")
    assert crs.isValid() and not crs.isGeographic()
    with pytest.raises(QgsProcessingException) as info:
        require_metric_crs(crs, "INPUT", QgsRectangle(2.3e6, 1.3e7, 2.31e6, 1.31e7), what)
    assert "not metres" in str(info.value) and "INPUT" in str(info.value)
    require_metric_crs(QgsCoordinateReferenceSystem("EPSG:25831"), "INPUT", None, what)


@pytest.mark.parametrize("raw, kind, allow_null, expected", [
    (2, "int", False, 2.0), ("2.5", "float", False, 2.5), (None, "float", True, None),
    ("  ", "float", True, None),
])
def test_attribute_number(raw, kind, allow_null, expected):
    from rockgis.rockgis_plugin.attributes import attribute_number

    assert attribute_number(raw, "L", "f", 1, kind, allow_null) == expected


@pytest.mark.parametrize("raw, kind, words", [
    ("abc", "float", ["L: field 'f' of feature 7", "not a number", "'abc'"]),
    (None, "float", ["not a number"]), ("inf", "float", ["not a finite number"]),
    (1.5, "int", ["whole number"]),
])
def test_attribute_number_refused(raw, kind, words):
    from rockgis.rockgis_plugin.attributes import attribute_number

    with pytest.raises(QgsProcessingException) as info:
        attribute_number(raw, "L", "f", 7, kind)
    for word in words:
        assert word in str(info.value), (word, str(info.value))


# --- model arithmetic ------------------------------------------------------------------------

def test_weighted_centre_and_deposit_runout():
    from rockgis.rockfall import Releases
    from rockgis.rockfall.statistics import deposit_runout, weighted_centre

    rng = np.random.default_rng(3)
    x, y, w = rng.uniform(0, 100, 50), rng.uniform(0, 100, 50), rng.uniform(0.1, 5, 50)
    cx, cy = weighted_centre(x, y, w)
    assert cx == pytest.approx(np.average(x, weights=w), rel=1e-14)
    assert cy == pytest.approx(np.average(y, weights=w), rel=1e-14)
    stops = {"x": x, "y": y, "mass_kg": w, "status": np.where(np.arange(50) < 40, 0, 1)}
    releases = Releases([0.0, 10.0], [0.0, 0.0], 1.0, [1.0, 3.0])
    sx, sy, dist = deposit_runout(stops, releases)
    assert (sx, sy) == weighted_centre(x[:40], y[:40], w[:40])
    assert dist == pytest.approx(math.hypot(sx - 7.5, sy))
    stops["status"][:] = 1
    assert deposit_runout(stops, releases) is None


def test_run_rasters_of_two_runs():
    from rockgis.rockfall.accumulate import RunRasters

    class Run:
        def __init__(self, k):
            self.passage = np.array([[k, 0]])
            self.reach = np.array([[1, 0]])
            for q in ("energy", "height"):
                setattr(self, q + "_max", np.array([[2.0 * k, 0.0]]))
                setattr(self, q + "_mean", np.array([[1.0 * k, 0.0]]))
                setattr(self, q + "_p95", np.array([[1.5 * k, 0.0]]))

    acc = RunRasters((1, 2))
    acc.add(Run(1), 4)
    acc.add(Run(3), 4)
    assert acc.passage.tolist() == [[4, 0]]
    assert acc.reach_probability().tolist() == [[0.25, 0.0]]
    maximum, mean, p95 = acc.bands("energy")
    assert maximum.tolist() == [[6.0, 0.0]] and p95.tolist() == [[4.5, 0.0]]
    assert mean[0, 0] == pytest.approx((1 * 1 + 3 * 3) / 4.0) and mean[0, 1] == 0.0
