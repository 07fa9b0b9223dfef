"""rockgis:simulaterockfall with BARRIERS and EVALUATION_LINES (issue 18): the crossing
points, the summary table, the design report and the held pieces, through the registry and
qgis_process.bin."""

import os

import numpy as np
import pytest
from osgeo import ogr
from qgis.core import QgsProcessingException

from rockgis_dev import simulate_data as data

#: a net across the slope 40 m below the top, an evaluation line 30 m below it
NET_Y = data.Y0 - 40.0
EVAL_Y = data.Y0 - 70.0
LEFT, RIGHT = data.X0 + 4.0, data.X0 + 196.0


def write_lines(folder, name, lines, fields, epsg=data.EPSG):
    """A GeoPackage line layer: lines as lists of (x, y), fields {name: (type, values)}."""
    wkt = ["LINESTRING ({})".format(", ".join("{!r} {!r}".format(x, y) for x, y in ln))
           for ln in lines]
    return data.write_points(folder, name, fields=fields, epsg=epsg,
                             geometry_type=ogr.wkbLineString, geometries=wkt)


def net(folder, capacity=30.0, height=2.0, name="net.gpkg", epsg=data.EPSG, line=None):
    return write_lines(folder, name, [line or [(LEFT, NET_Y), (RIGHT, NET_Y)]], {
        "capacity_kJ": (ogr.OFTReal, [capacity]), "height_m": (ogr.OFTReal, [height]),
        "name": (ogr.OFTString, ["proposed net"])}, epsg=epsg)


def params(folder, prefix, **extra):
    p = data.sim_params(folder, n_blocks=20, SEED=3, BLOCK_VOLUME=0.5, RELEASE_HEIGHT=5.0)
    p.update(data.outputs(folder, prefix))
    p.update(BARRIER_CROSSINGS=os.path.join(str(folder), prefix + "_crossings.gpkg"),
             BARRIER_SUMMARY=os.path.join(str(folder), prefix + "_summary.gpkg"),
             BARRIER_REPORT=os.path.join(str(folder), prefix + "_barriers.html"))
    p.update(extra)
    return p


def test_a_net_and_an_evaluation_line(run_alg, tmp_path, feedback):
    p = params(tmp_path, "net", BARRIERS=net(tmp_path), FRAGMENTATION=True,
               ENERGY_THRESHOLD=1.0, SURVIVAL_PROBABILITY=0.3, MAX_FRAGMENTS=20,
               EVALUATION_LINES=write_lines(tmp_path, "eval.gpkg",
                                            [[(LEFT, EVAL_Y), (RIGHT, EVAL_Y)]], {}))
    res = run_alg("simulaterockfall", p)
    _n, stops = data.read_features(res["STOP_POINTS"])
    _n, crossings = data.read_features(res["BARRIER_CROSSINGS"])
    _n, summary = data.read_features(res["BARRIER_SUMMARY"])
    held = [r for r in stops if r[2]["status"] == "barrier"]
    assert held, "the net held nothing"
    outcomes = {r[2]["outcome"] for r in crossings}
    assert outcomes <= {"stopped", "broke_through", "passed_over", "crossed"}
    assert "crossed" in outcomes and "stopped" in outcomes
    stopped = [r for r in crossings if r[2]["outcome"] == "stopped"]
    assert sorted(r[2]["block_id"] for r in stopped) == sorted(r[2]["block_id"] for r in held)
    # every crossing lies on its line, with the line's id, name and kind
    for r in crossings:
        y = float(r[1].split("(")[1].split()[1])
        assert y == pytest.approx(NET_Y if r[2]["line_id"] == 0 else EVAL_Y, abs=1e-6)
        assert r[2]["line_kind"] == ("barrier" if r[2]["line_id"] == 0 else "evaluation")
    assert {r[2]["line_name"] for r in crossings if r[2]["line_id"] == 0} == {"proposed net"}
    # fragments are counted at the lines
    assert any(r[2]["generation"] > 0 for r in crossings)
    # mass balance, the held volume as a number
    volume = sum(r[2]["volume_m3"] for r in stops)
    assert volume == pytest.approx(float(res["RELEASED_VOLUME"]), rel=1e-9)
    assert float(res["BARRIER_VOLUME"]) == pytest.approx(sum(r[2]["volume_m3"] for r in held))
    rows = {r[2]["line_id"]: r[2] for r in summary}
    assert rows[0]["stopped"] == len(held)
    assert rows[0]["reaching"] == sum(1 for r in crossings if r[2]["line_id"] == 0)
    assert rows[1]["crossed"] == rows[1]["reaching"] > 0
    assert os.path.isfile(res["BARRIER_REPORT"])
    assert "Barrier 0 ('proposed net')" in feedback.text()
    # nothing passes the cells just below the net but what broke through or flew over it
    through = [r for r in crossings if r[2]["line_id"] == 0 and r[2]["outcome"] != "stopped"]
    free = run_alg("simulaterockfall", params(tmp_path, "free", FRAGMENTATION=True,
                                              ENERGY_THRESHOLD=1.0, SURVIVAL_PROBABILITY=0.3,
                                              MAX_FRAGMENTS=20))
    passage, _b, gt = data.read_bands(res["PASSAGE_FREQUENCY"])
    free_passage, _b, _gt = data.read_bands(free["PASSAGE_FREQUENCY"])
    row = int((data.Y0 - NET_Y) / data.CELL) + 2
    assert passage[0][row].max() <= len(through)
    assert passage[0][row].sum() < free_passage[0][row].sum()
    assert "BARRIER_CROSSINGS" not in free or not free["BARRIER_CROSSINGS"]


def test_a_net_strong_enough_holds_everything_that_reaches_it(run_alg, tmp_path):
    p = params(tmp_path, "strong", BARRIERS=net(tmp_path, capacity=1e9, height=1000.0))
    res = run_alg("simulaterockfall", p)
    _n, stops = data.read_features(res["STOP_POINTS"])
    _n, crossings = data.read_features(res["BARRIER_CROSSINGS"])
    assert crossings and {r[2]["outcome"] for r in crossings} == {"stopped"}
    ys = np.array([float(r[1].split("(")[1].split()[1]) for r in stops])
    # no piece below the net
    assert ys.min() >= NET_Y - 1e-6


def test_lines_in_another_crs_are_transformed(run_alg, tmp_path):
    from osgeo import osr
    to_wgs84 = osr.CoordinateTransformation(data.srs(), data.srs(4326))
    line = [to_wgs84.TransformPoint(x, NET_Y)[:2] for x in (LEFT, RIGHT)]
    p = params(tmp_path, "wgs", BARRIERS=net(tmp_path, name="net4326.gpkg", epsg=4326,
                                             line=line))
    res = run_alg("simulaterockfall", p)
    _n, crossings = data.read_features(res["BARRIER_CROSSINGS"])
    assert crossings
    for r in crossings:
        assert float(r[1].split("(")[1].split()[1]) == pytest.approx(NET_Y, abs=1e-3)


#: a line that crosses itself
ZIGZAG = [(LEFT, NET_Y), (RIGHT, NET_Y), (100.0 + data.X0, NET_Y + 10.0),
          (100.0 + data.X0, NET_Y - 10.0)]


@pytest.mark.parametrize("what, layer, message", [
    ("capacity", lambda f: net(f, capacity=0.0),
     r"BARRIERS feature 1 \('proposed net'\): field capacity_kj is 0"),
    ("outside", lambda f: net(f, line=[(LEFT, NET_Y), (RIGHT + 500.0, NET_Y)]),
     r"BARRIERS feature 1 \('proposed net'\): vertex .* is outside the DEM"),
    ("self-crossing", lambda f: net(f, line=ZIGZAG),
     r"BARRIERS feature 1 \('proposed net'\): crosses itself"),
])
def test_bad_barriers_are_named_before_any_work(run_alg, tmp_path, what, layer, message):
    p = params(tmp_path, "bad", BARRIERS=layer(tmp_path))
    with pytest.raises(QgsProcessingException, match=message):
        run_alg("simulaterockfall", p)
    for key in ("STOP_POINTS", "BARRIER_CROSSINGS", "BARRIER_SUMMARY", "PASSAGE_FREQUENCY"):
        assert not os.path.exists(p[key]), key


def test_barriers_through_qgis_process(qgis_process, run_alg, tmp_path):
    """The same crossings through qgis_process.bin as through the registry."""
    p = params(tmp_path, "qp", BARRIERS=net(tmp_path))
    out = qgis_process.run("simulaterockfall", **p)["results"]
    same = run_alg("simulaterockfall", params(tmp_path, "reg", BARRIERS=p["BARRIERS"]))
    _n, a = data.read_features(out["BARRIER_CROSSINGS"])
    _n, b = data.read_features(same["BARRIER_CROSSINGS"])
    assert a and [r[1:] for r in a] == [r[1:] for r in b]
    assert float(out["BARRIER_VOLUME"]) == float(same["BARRIER_VOLUME"])


def test_repetitions_give_a_summary_row_per_run_and_one_over_all(run_alg, tmp_path):
    p = params(tmp_path, "reps", BARRIERS=net(tmp_path), REPETITIONS=2)
    res = run_alg("simulaterockfall", p)
    _n, crossings = data.read_features(res["BARRIER_CROSSINGS"])
    _n, summary = data.read_features(res["BARRIER_SUMMARY"])
    assert {r[2]["run"] for r in crossings} == {1, 2}
    rows = {r[2]["run"]: r[2] for r in summary}
    assert sorted(rows) == [0, 1, 2]
    assert rows[0]["reaching"] == rows[1]["reaching"] + rows[2]["reaching"] == len(crossings)
    assert rows[0]["stopped"] == rows[1]["stopped"] + rows[2]["stopped"]
    assert rows[0]["energy_max"] == max(rows[1]["energy_max"], rows[2]["energy_max"])
