"""Point features written into a GeoPackage in bulk: one SQL transaction instead of a
QgsFeature and an OGR feature per point.

A GeoPackage is an SQLite database (OGC 12-128r18). The layer itself (its table, fields,
CRS, spatial index, triggers, metadata) is created empty by QGIS's own feature sink, so that
it is exactly the layer the sink writes; this module then only adds the rows, the way GDAL
would: the same geometry blobs (GeoPackage header without envelope, then ISO WKB Point Z),
the same feature ids (1, 2, ... in order), the spatial index entries (the R*Tree of the
``gpkg_rtree_index`` extension: the rows its trigger would insert, packed node by node by
:func:`load_rtree` in a quarter of the time of inserting them), the feature count
(``gpkg_ogr_contents``) and the layer extent (``gpkg_contents``). Writing 38,439 stop
points this way takes a fraction of the sink's time, which builds and converts each feature
in Python and C++ (about 25 us a feature).

Only a GeoPackage that QGIS has just created with the expected columns is written here
(:func:`open_points`, else :class:`NotBulkWritable`); any other destination goes through the
feature sink as before.
"""
import os
import sqlite3

import numpy as np

#: GeoPackage geometry blob of a point with Z (GeoPackage 1.2, 2.1.3; what GDAL writes for a
#: point: magic "GP", version 0, flags 1 (little-endian, no envelope), srs_id; then ISO WKB:
#: byte order 1, type 1001 (Point Z), x, y, z).
_POINT_Z_BLOB = np.dtype([("magic", "S2"), ("version", "u1"), ("flags", "u1"),
                          ("srs_id", "<i4"), ("order", "u1"), ("type", "<u4"),
                          ("x", "<f8"), ("y", "<f8"), ("z", "<f8")])


class NotBulkWritable(Exception):
    """The destination is not a GeoPackage layer this module writes (say why)."""


def geopackage_path(destination):
    """The file of a destination that is a plain GeoPackage file path (``/x/out.gpkg``,
    also with ``|layername=...``), else None (memory layers, provider URIs, other formats)."""
    from .outputs import file_path

    path = file_path(destination)
    if path is None or not path.lower().endswith(".gpkg") or not os.path.isfile(path):
        return None
    return path


def point_z_blobs(x, y, z, srs_id):
    """The GeoPackage geometry blobs (bytes, one per point) of Point Z (x, y, z)."""
    n = len(x)
    rec = np.empty(n, dtype=_POINT_Z_BLOB)
    rec["magic"] = b"GP"
    rec["version"] = 0
    rec["flags"] = 1
    rec["srs_id"] = srs_id
    rec["order"] = 1
    rec["type"] = 1001
    rec["x"], rec["y"], rec["z"] = x, y, z
    raw = rec.tobytes()
    size = _POINT_Z_BLOB.itemsize
    return [raw[i:i + size] for i in range(0, n * size, size)]


def _quoted(name):
    return '"{}"'.format(name.replace('"', '""'))


class PointLayer:
    """The one point Z layer of a GeoPackage that QGIS has just created empty; rows are
    appended in one transaction: ``append`` for each batch, then ``commit`` (or
    ``rollback``). Raises NotBulkWritable when the file is not such a layer."""

    def __init__(self, path, field_names):
        self.path = path
        self.field_names = list(field_names)
        try:
            self.con = sqlite3.connect(path, isolation_level=None)
        except sqlite3.Error as err:
            raise NotBulkWritable("cannot open {}: {}".format(path, err)) from None
        try:
            self._inspect()
        except (sqlite3.Error, NotBulkWritable):
            self.con.close()
            raise
        self.con.execute("BEGIN IMMEDIATE")
        # the layer's own triggers (spatial index, feature count) call functions only GDAL
        # defines: dropped for the transaction, their work done in bulk, then put back as
        # they were (their SQL text as GDAL wrote it)
        for name, _sql in self.triggers:
            self.con.execute("DROP TRIGGER {}".format(_quoted(name)))
        self.next_fid = 1
        self.count = 0
        self.extent = None
        self.rtree_rows = []

    def _inspect(self):
        con = self.con
        layers = con.execute("SELECT table_name FROM gpkg_contents WHERE data_type = "
                             "'features'").fetchall()
        if len(layers) != 1:
            raise NotBulkWritable("{} feature tables".format(len(layers)))
        self.table = layers[0][0]
        geom = con.execute("SELECT column_name, geometry_type_name, srs_id, z, m FROM "
                           "gpkg_geometry_columns WHERE table_name = ?",
                           (self.table,)).fetchall()
        if len(geom) != 1 or geom[0][1].upper() != "POINT" or geom[0][3] != 1 or geom[0][4]:
            raise NotBulkWritable("not a Point Z layer: {}".format(geom))
        self.geom_column, self.srs_id = geom[0][0], int(geom[0][2])
        columns = [row[1] for row in con.execute(
            "PRAGMA table_info({})".format(_quoted(self.table)))]
        if columns != ["fid", self.geom_column] + self.field_names:
            raise NotBulkWritable("columns {}".format(columns))
        if con.execute("SELECT COUNT(*) FROM {}".format(_quoted(self.table))).fetchone()[0]:
            raise NotBulkWritable("the layer is not empty")
        self.rtree = "rtree_{}_{}".format(self.table, self.geom_column)
        has_rtree = con.execute(
            "SELECT COUNT(*) FROM gpkg_extensions WHERE table_name = ? AND column_name = ? "
            "AND extension_name = 'gpkg_rtree_index'",
            (self.table, self.geom_column)).fetchone()[0]
        if has_rtree and not con.execute("SELECT COUNT(*) FROM sqlite_master WHERE name = ?",
                                         (self.rtree,)).fetchone()[0]:
            raise NotBulkWritable("no table {}".format(self.rtree))
        if not has_rtree:
            self.rtree = None
        self.triggers = con.execute(
            "SELECT name, sql FROM sqlite_master WHERE type = 'trigger' AND tbl_name = ? "
            "ORDER BY rowid", (self.table,)).fetchall()
        self.has_count = bool(con.execute(
            "SELECT COUNT(*) FROM sqlite_master WHERE name = 'gpkg_ogr_contents'").fetchone()[0])

    def append(self, x, y, z, columns):
        """Add points (x, y, z: float arrays) with their attributes, ``columns``: one
        sequence per field, in the layer's field order."""
        n = len(x)
        if not n:
            return
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        fids = range(self.next_fid, self.next_fid + n)
        names = ", ".join(_quoted(c) for c in ["fid", self.geom_column] + self.field_names)
        marks = ", ".join("?" * (2 + len(self.field_names)))
        self.con.executemany(
            "INSERT INTO {} ({}) VALUES ({})".format(_quoted(self.table), names, marks),
            zip(fids, point_z_blobs(x, y, z, self.srs_id), *columns))
        if self.rtree is not None:
            self.rtree_rows.append((np.arange(self.next_fid, self.next_fid + n), x.copy(),
                                    y.copy()))
        box = (float(x.min()), float(y.min()), float(x.max()), float(y.max()))
        if self.extent is None:
            self.extent = box
        else:
            self.extent = (min(self.extent[0], box[0]), min(self.extent[1], box[1]),
                           max(self.extent[2], box[2]), max(self.extent[3], box[3]))
        self.next_fid += n
        self.count += n

    def commit(self):
        """Fill the spatial index, the feature count and the extent, put the triggers back
        and commit."""
        con = self.con
        try:
            if self.rtree is not None and self.rtree_rows:
                fids, xs, ys = (np.concatenate(part) for part in zip(*self.rtree_rows))
                if not load_rtree(con, self.rtree, fids, xs, ys):
                    con.executemany("INSERT INTO {} VALUES (?, ?, ?, ?, ?)".format(
                        _quoted(self.rtree)), zip(fids.tolist(), xs.tolist(), xs.tolist(),
                                                  ys.tolist(), ys.tolist()))
            if self.has_count:
                con.execute("UPDATE gpkg_ogr_contents SET feature_count = ? WHERE "
                            "lower(table_name) = lower(?)", (self.count, self.table))
            if self.extent is not None:
                # as GDAL writes it: the text of SQLite's printf('%.18g') (which gives at
                # most 16 significant digits), read back as a number
                con.execute(
                    "UPDATE gpkg_contents SET "
                    + ", ".join("{} = CAST(printf('%.18g', ?) AS REAL)".format(c)
                                for c in ("min_x", "min_y", "max_x", "max_y"))
                    + ", last_change = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE "
                    "table_name = ?", self.extent + (self.table,))
            for _name, sql in self.triggers:
                con.execute(sql)
            con.execute("COMMIT")
        except BaseException:
            self.rollback()
            raise
        self.con.close()

    def rollback(self):
        try:
            self.con.execute("ROLLBACK")
        except sqlite3.Error:
            pass
        self.con.close()


#: SQLite's R*Tree (ext/rtree/rtree.c): at most 51 cells a node (RTREE_MAXCELLS), a cell of
#: a 2-D "rtree" table is its 64-bit id and four 32-bit floats, all big-endian; a node is a
#: 16-bit depth (meaningful in the root, node 1: the levels above the leaves), a 16-bit cell
#: count and its cells, zero-padded to the table's node size (the root's length).
_RTREE_MAX_CELLS = 51
_RTREE_CELL = np.dtype([("id", ">i8"), ("minx", ">f4"), ("maxx", ">f4"), ("miny", ">f4"),
                        ("maxy", ">f4")])


def rtree_bounds(values):
    """The 32-bit bounds (lower, upper) SQLite's R*Tree stores for float64 values (its
    rtreeValueDown and rtreeValueUp: the nearest float, moved by a relative 2^-23 when it lies
    on the wrong side), so that a box always holds its point."""
    d = np.asarray(values, dtype=np.float64)
    f = d.astype(np.float32)
    with np.errstate(over="ignore"):
        lo = np.where(f > d, (d * np.where(d < 0, 1.0 + 2.0 ** -23, 1.0 - 2.0 ** -23))
                      .astype(np.float32), f)
        hi = np.where(f < d, (d * np.where(d < 0, 1.0 - 2.0 ** -23, 1.0 + 2.0 ** -23))
                      .astype(np.float32), f)
    return lo, hi


def _str_order(cx, cy, per_node):
    """Sort-tile-recursive order of boxes with centres (cx, cy) (Leutenegger et al. 1997):
    vertical slices of whole nodes, sorted by x, each sorted by y."""
    n = len(cx)
    nodes = -(-n // per_node)
    slices = int(np.ceil(np.sqrt(nodes)))
    by_x = np.lexsort((cy, cx))
    per_slice = -(-nodes // slices) * per_node
    parts = [by_x[k:k + per_slice] for k in range(0, n, per_slice)]
    return np.concatenate([p[np.lexsort((cx[p], cy[p]))] for p in parts])


def load_rtree(con, rtree, fids, x, y):
    """Fill the empty R*Tree ``rtree`` (a GeoPackage spatial index, five columns) with the
    points (x, y) of features ``fids`` by writing its node tables directly, bottom up in
    sort-tile-recursive order: the same rows as inserting them one by one (the same 32-bit
    boxes), a packed tree, and a fraction of the time (38,574 points: 0.07 s against 0.33 s
    on the bench machine). Returns False, having written nothing, where the tables are not
    what this writes (then insert the rows instead)."""
    try:
        root = con.execute("SELECT length(data), data FROM {} WHERE nodeno = 1".format(
            _quoted(rtree + "_node"))).fetchall()
        rowids = con.execute("SELECT COUNT(*) FROM {}".format(
            _quoted(rtree + "_rowid"))).fetchone()[0]
        rowid_cols = [c[1] for c in con.execute("PRAGMA table_info({})".format(
            _quoted(rtree + "_rowid")))]
    except sqlite3.Error:
        return False
    if (len(root) != 1 or rowids or rowid_cols != ["rowid", "nodeno"]
            or bytes(root[0][1][:4]) != bytes(4)):
        return False
    size = root[0][0]
    per_node = min(_RTREE_MAX_CELLS, (size - 4) // _RTREE_CELL.itemsize)
    if per_node < 2 or len(fids) == 0:
        return False
    cells = np.empty(len(fids), dtype=_RTREE_CELL)
    cells["id"] = fids
    cells["minx"], cells["maxx"] = rtree_bounds(x)
    cells["miny"], cells["maxy"] = rtree_bounds(y)
    # levels of nodes, leaves first; a node's cells: in a leaf, feature ids; above, the
    # index of the child node in the level below (its node number once all are known)
    levels = []
    while True:
        if len(cells) > per_node:
            cx = (cells["minx"].astype(np.float64) + cells["maxx"]) / 2.0
            cy = (cells["miny"].astype(np.float64) + cells["maxy"]) / 2.0
            cells = cells[_str_order(cx, cy, per_node)]
        starts = np.arange(0, len(cells), per_node)
        levels.append(cells)
        if len(starts) == 1:
            break
        up = np.empty(len(starts), dtype=_RTREE_CELL)
        up["id"] = np.arange(len(starts))
        for lo in ("minx", "miny"):
            up[lo] = np.minimum.reduceat(cells[lo], starts)
        for hi in ("maxx", "maxy"):
            up[hi] = np.maximum.reduceat(cells[hi], starts)
        cells = up
    # node numbers: the root 1, then level by level from the top
    depth = len(levels) - 1
    numbers = [None] * len(levels)
    first = 1
    for lv in range(depth, -1, -1):
        count = -(-len(levels[lv]) // per_node)
        numbers[lv] = np.arange(first, first + count)
        first += count
    node_rows, parent_rows = [], []
    for lv in range(depth, -1, -1):
        cells = levels[lv]
        owner = numbers[lv][np.arange(len(cells)) // per_node]  # each cell's node number
        if lv:
            cells["id"] = numbers[lv - 1][cells["id"]]
            parent_rows = list(zip(cells["id"].tolist(), owner.tolist())) + parent_rows
        else:
            rowid_rows = zip(cells["id"].tolist(), owner.tolist())
        raw = cells.tobytes()
        width = _RTREE_CELL.itemsize
        for k, number in enumerate(numbers[lv].tolist()):
            part = raw[k * per_node * width:(k + 1) * per_node * width]
            head = np.array([depth if lv == depth else 0, len(part) // width], dtype=">u2")
            data = head.tobytes() + part
            node_rows.append((number, data + bytes(size - len(data))))
    con.execute("UPDATE {} SET data = ? WHERE nodeno = 1".format(_quoted(rtree + "_node")),
                (node_rows[0][1],))
    con.executemany("INSERT INTO {} (nodeno, data) VALUES (?, ?)".format(
        _quoted(rtree + "_node")), node_rows[1:])
    con.executemany("INSERT INTO {} (nodeno, parentnode) VALUES (?, ?)".format(
        _quoted(rtree + "_parent")), parent_rows)
    con.executemany("INSERT INTO {} (rowid, nodeno) VALUES (?, ?)".format(
        _quoted(rtree + "_rowid")), rowid_rows)
    return True


def open_points(path, field_names):
    """PointLayer of the GeoPackage ``path`` (see PointLayer)."""
    return PointLayer(path, field_names)
