"""STOP_POINTS written in bulk into a GeoPackage (rockgis_plugin.gpkg_writer) against the
feature sink: the same file, row for row, index entry for index entry (issue 22)."""

import os
import sqlite3

import numpy as np
import pytest
from osgeo import ogr
from qgis.core import QgsProcessing

from rockgis_dev import simulate_data as data

#: Breaks blocks (as test_simulate_algorithm.FRAGMENTING) and repeats the run: pieces of
#: several generations and two runs in one layer.
PARAMS = dict(FRAGMENTATION=True, ENERGY_THRESHOLD=1.0, SURVIVAL_PROBABILITY=0.0,
              BLOCK_VOLUME=3.0, N_BLOCKS=5, MAX_FRAGMENTS=30, SEED=3, REPETITIONS=2)


def run(run_alg, folder, **extra):
    os.makedirs(folder, exist_ok=True)
    params = dict(DEM=data.write_dem(folder), SOURCES=data.write_points(folder))
    params.update(PARAMS)
    params.update(data.outputs(folder, "out"))
    params.update(extra)
    return run_alg("simulaterockfall", params)


def tables(path):
    """Everything of a GeoPackage that a reader sees: schema (with the layer's name made
    neutral), rows of every table (the feature table with its geometry blobs, the spatial
    index, the metadata tables but their time stamps)."""
    con = sqlite3.connect(path)
    try:
        layer = con.execute("SELECT table_name FROM gpkg_contents").fetchone()[0]

        def neutral(text):
            return None if text is None else text.replace(layer, "LAYER")

        schema = sorted((kind, neutral(name), neutral(sql)) for kind, name, sql in con.execute(
            "SELECT type, name, sql FROM sqlite_master"))
        rows = {}
        for _kind, name, _sql in schema:
            if _kind != "table" or name.startswith("rtree_LAYER_geom_"):
                continue   # the R*Tree's own node tables: compared through its rows
            real = name.replace("LAYER", layer)
            cols = [c[1] for c in con.execute('PRAGMA table_info("{}")'.format(real))]
            keep = [c for c in cols if c != "last_change"]
            rows[name] = sorted(
                (tuple(neutral(v) if isinstance(v, str) else v for v in row) for row in
                 con.execute('SELECT {} FROM "{}"'.format(
                     ", ".join('"{}"'.format(c) for c in keep), real))),
                key=repr)
        check = con.execute("SELECT rtreecheck('rtree_{}_geom')".format(layer)).fetchone()[0]
        return schema, rows, check
    finally:
        con.close()


def test_bulk_geopackage_equals_the_sink(run_alg, tmp_path, monkeypatch):
    from rockgis.rockgis_plugin import gpkg_writer

    bulk = run(run_alg, str(tmp_path / "bulk"))
    monkeypatch.setattr(gpkg_writer, "geopackage_path", lambda destination: None)
    sink = run(run_alg, str(tmp_path / "sink"))
    assert bulk["FINAL_BLOCKS"] == sink["FINAL_BLOCKS"] > 2 * 15
    schema_b, rows_b, check_b = tables(bulk["STOP_POINTS"].split("|")[0])
    schema_s, rows_s, check_s = tables(sink["STOP_POINTS"].split("|")[0])
    assert schema_b == schema_s
    assert rows_b.keys() == rows_s.keys()
    for name in rows_s:
        assert rows_b[name] == rows_s[name], name
    assert check_b == check_s == "ok"
    # and as OGR reads it: the same features (ids, geometry, attributes), extent and count
    names_b, feats_b = data.read_features(bulk["STOP_POINTS"])
    names_s, feats_s = data.read_features(sink["STOP_POINTS"])
    assert names_b == names_s and feats_b == feats_s
    extents = []
    for res in (bulk, sink):
        ds = ogr.Open(res["STOP_POINTS"].split("|")[0])
        extents.append(ds.GetLayer(0).GetExtent(force=0))  # gpkg_contents, as QGIS reads it
        ds = None
    assert extents[0] == extents[1]
    runs = {attrs["run"] for _fid, _wkt, attrs in feats_b}
    assert runs == {1, 2}


def test_temporary_and_other_destinations_take_the_sink(run_alg, tmp_path, monkeypatch):
    from rockgis.rockgis_plugin import gpkg_writer

    opened = []
    real = gpkg_writer.open_points
    monkeypatch.setattr(gpkg_writer, "open_points",
                        lambda *a: opened.append(a[0]) or real(*a))
    run(run_alg, str(tmp_path / "a"), STOP_POINTS=QgsProcessing.TEMPORARY_OUTPUT)
    run(run_alg, str(tmp_path / "b"), STOP_POINTS=str(tmp_path / "b" / "stops.shp"))
    assert opened == []
    res = run(run_alg, str(tmp_path / "c"))
    assert opened == [res["STOP_POINTS"].split("|")[0]]


def test_point_blobs_are_what_gdal_writes(tmp_path):
    from rockgis.rockgis_plugin.gpkg_writer import point_z_blobs

    path = str(tmp_path / "p.gpkg")
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(path)
    srs = ogr.osr.SpatialReference()
    srs.ImportFromEPSG(25831)
    layer = ds.CreateLayer("p", srs, ogr.wkbPoint25D)
    xyz = [(374973.3125690753, 4690093.895575605, 1234.5), (-1.0, 0.0, -0.0)]
    for x, y, z in xyz:
        feature = ogr.Feature(layer.GetLayerDefn())
        feature.SetGeometry(ogr.CreateGeometryFromWkt("POINT Z ({!r} {!r} {!r})".format(x, y, z)))
        layer.CreateFeature(feature)
    ds = None
    con = sqlite3.connect(path)
    blobs = [row[0] for row in con.execute("SELECT geom FROM p ORDER BY fid")]
    con.close()
    x, y, z = (np.array(v) for v in zip(*xyz))
    assert point_z_blobs(x, y, z, 25831) == blobs


@pytest.mark.parametrize("bad", ["two layers", "not empty", "other columns"])
def test_unexpected_layers_are_refused(tmp_path, bad):
    from rockgis.rockgis_plugin.gpkg_writer import NotBulkWritable, open_points

    path = str(tmp_path / "p.gpkg")
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(path)
    layer = ds.CreateLayer("p", None, ogr.wkbPoint25D)
    layer.CreateField(ogr.FieldDefn("a", ogr.OFTReal))
    if bad == "two layers":
        ds.CreateLayer("q", None, ogr.wkbPoint25D)
    if bad == "not empty":
        feature = ogr.Feature(layer.GetLayerDefn())
        feature.SetGeometry(ogr.CreateGeometryFromWkt("POINT Z (1 2 3)"))
        layer.CreateFeature(feature)
    ds = None
    with pytest.raises(NotBulkWritable):
        open_points(path, ["b"] if bad == "other columns" else ["a"])


@pytest.mark.parametrize("n", [1, 51, 52, 2602, 20000])
def test_a_packed_spatial_index_is_the_one_sqlite_builds(tmp_path, n):
    """load_rtree writes the R*Tree's nodes directly: the same rows (32-bit boxes) as SQLite's
    own inserts, a tree rtreecheck accepts at one, two and three levels, the same answers to
    window queries, and a tree that later edits (deletes, inserts) keep sound."""
    from rockgis.rockgis_plugin.gpkg_writer import load_rtree

    rng = np.random.default_rng(n)
    x = rng.normal(374000.0, 80.0, n)
    y = rng.normal(4690000.0, 150.0, n)
    x[: n // 3] = np.round(x[: n // 3])   # float32 ties and exact values too
    x[-1:] = -x[-1:]                      # a negative coordinate (rounded the other way)
    fids = np.arange(1, n + 1)
    answers = []
    for bulk in (True, False):
        con = sqlite3.connect(str(tmp_path / "{}.sqlite".format(bulk)), isolation_level=None)
        con.execute("CREATE VIRTUAL TABLE rt USING rtree(id, minx, maxx, miny, maxy)")
        con.execute("BEGIN")
        if bulk:
            assert load_rtree(con, "rt", fids, x, y)
        else:
            con.executemany("INSERT INTO rt VALUES (?, ?, ?, ?, ?)",
                            zip(fids.tolist(), x.tolist(), x.tolist(), y.tolist(), y.tolist()))
        con.execute("COMMIT")
        checks = [con.execute("SELECT rtreecheck('rt')").fetchone()[0]]
        rows = sorted(con.execute("SELECT * FROM rt").fetchall())
        hits = [sorted(r[0] for r in con.execute(
            "SELECT id FROM rt WHERE minx <= ? AND maxx >= ? AND miny <= ? AND maxy >= ?",
            (374000.0 + 7 * k - 50, 374000.0 + 7 * k - 90, 4690000.0 + 15 * k - 130,
             4690000.0 + 15 * k - 170))) for k in range(20)]
        con.execute("BEGIN")
        con.execute("DELETE FROM rt WHERE id % 3 = 0")
        con.execute("INSERT INTO rt VALUES (?, ?, ?, ?, ?)", (10 ** 7, 1.0, 2.0, 3.0, 4.0))
        con.execute("COMMIT")
        checks.append(con.execute("SELECT rtreecheck('rt')").fetchone()[0])
        after = con.execute("SELECT COUNT(*) FROM rt").fetchone()[0]
        con.close()
        answers.append((rows, hits, checks, after))
    assert answers[0] == answers[1]
    assert answers[0][2] == ["ok", "ok"]
    if n > 100:
        assert sum(map(len, answers[0][1])) > n // 10   # the windows do find points


def test_a_spatial_index_not_empty_is_left_to_sqlite(tmp_path):
    from rockgis.rockgis_plugin.gpkg_writer import load_rtree

    con = sqlite3.connect(str(tmp_path / "r.sqlite"), isolation_level=None)
    con.execute("CREATE VIRTUAL TABLE rt USING rtree(id, minx, maxx, miny, maxy)")
    con.execute("INSERT INTO rt VALUES (1, 0, 0, 0, 0)")
    assert not load_rtree(con, "rt", np.array([2]), np.array([1.0]), np.array([1.0]))
    assert con.execute("SELECT COUNT(*) FROM rt").fetchone()[0] == 1
    con.close()


def test_ogr_finds_bulk_written_points_through_the_packed_index(tmp_path):
    """Thousands of points written in bulk into a layer GDAL made (a three-level index):
    OGR's spatial filter, which reads the R*Tree, returns exactly the points inside."""
    from rockgis.rockgis_plugin.gpkg_writer import open_points

    path = str(tmp_path / "p.gpkg")
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(path)
    srs = ogr.osr.SpatialReference()
    srs.ImportFromEPSG(25831)
    layer = ds.CreateLayer("p", srs, ogr.wkbPoint25D)
    layer.CreateField(ogr.FieldDefn("a", ogr.OFTReal))
    ds = None
    rng = np.random.default_rng(11)
    n = 3000
    x = rng.uniform(374000.0, 375000.0, n)
    y = rng.uniform(4690000.0, 4691000.0, n)
    out = open_points(path, ["a"])
    out.append(x[:1000], y[:1000], np.zeros(1000), [list(range(1000))])
    out.append(x[1000:], y[1000:], np.ones(n - 1000), [list(range(1000, n))])
    out.commit()
    con = sqlite3.connect(path)
    depth = con.execute("SELECT hex(substr(data, 1, 2)) FROM rtree_p_geom_node WHERE "
                        "nodeno = 1").fetchone()[0]
    assert con.execute("SELECT rtreecheck('rtree_p_geom')").fetchone()[0] == "ok"
    con.close()
    assert int(depth, 16) == 2   # 3,000 points: leaves, one level of nodes, the root
    ds = ogr.Open(path)
    layer = ds.GetLayer(0)
    assert layer.GetFeatureCount() == n
    for x0, y0, w in ((374100.0, 4690100.0, 50.0), (374500.0, 4690800.0, 300.0),
                      (374940.0, 4690000.0, 60.0)):
        layer.SetSpatialFilterRect(x0, y0, x0 + w, y0 + w)
        found = sorted(f.GetFID() for f in layer)
        inside = np.flatnonzero((x >= x0) & (x <= x0 + w) & (y >= y0) & (y <= y0 + w)) + 1
        assert found == inside.tolist() and len(found) > 0
    ds = None
