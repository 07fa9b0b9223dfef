"""Adapters of rockgis:simulaterockfall: QGIS inputs -> rockfall arrays, results -> outputs.

Reading (every error a QgsProcessingException naming the layer, field, feature or class):

* :func:`read_dem` - the DEM as a RasterGrid, checked: projected CRS in metres, north-up,
  not all nodata;
* :func:`read_sources` - release points transformed to the DEM's CRS, with their optional
  fields (``n_blocks``, ``volume``, ``height``, ``vx``, ``vy``, ``vz``, matched by name without
  regard to case) type-checked value by value;
* :func:`read_ibsd` - the block volumes of an IBSD table or layer; :func:`read_ibsd_file`
  those of a one-column text file (which QGIS cannot load as a layer);
* :func:`prepare_coverage` - the coverage raster resampled onto the DEM grid (nearest), the
  share of DEM cells it leaves uncovered, and the class check against the table.

Writing: :func:`stop_fields`, :func:`stop_features`, :func:`trajectory_fields`,
:func:`trajectory_features`. The rasters of several runs are combined by
``rockfall.accumulate.RunRasters``; the kernels are loaded through ``rockfall.warmup`` (the
model's public entry point of its numba cache).
"""
import os

import numpy as np
from qgis.core import (
    QgsFeature,
    QgsFeatureRequest,
    QgsFields,
    QgsGeometry,
    QgsLineString,
    QgsPoint,
    QgsProcessingException,
    QgsProcessingFeatureSourceDefinition,
    QgsWkbTypes,
)

from ..rockfall import STATUS_NAMES
from .compat import REQUEST_NO_GEOMETRY, make_field
from .attributes import attribute_number, check_numeric_field, match_fields
from .crs_scale import require_metric_crs
from .raster_io import read_raster

#: Optional fields of the release points: name -> (kind, description for messages).
SOURCE_FIELDS = {
    "n_blocks": ("int", "number of blocks"),
    "volume": ("float", "block volume (m3)"),
    "height": ("float", "release height above ground (m)"),
    "vx": ("float", "initial velocity east (m/s)"),
    "vy": ("float", "initial velocity north (m/s)"),
    "vz": ("float", "initial velocity up (m/s)"),
}

#: The optional integer field of the release points that numbers them in the outputs.
SOURCE_ID_FIELD = "source_id"


def _list_ids(ids, limit=10):
    ids = [str(i) for i in ids]
    text = ", ".join(ids[:limit])
    return text + (" and {} more".format(len(ids) - limit) if len(ids) > limit else "")


# --- DEM ------------------------------------------------------------------------------------

def check_dem_crs(crs, name="DEM", extent=None):
    """Raise unless ``crs`` passes the CRS rule of RockGIS (crs_scale.require_metric_crs)."""
    require_metric_crs(crs, name, extent, "DEM")


def read_dem(layer, name="DEM"):
    """The DEM layer as a RasterGrid after the checks of the simulation.

    Raises QgsProcessingException for no or a geographic CRS, a rotated or not north-up grid
    (from read_raster), a grid smaller than 2 x 2 cells, or a DEM without any data.
    """
    check_dem_crs(layer.crs(), name, layer.extent())
    grid = read_raster(layer, band=1, name=name)
    if grid.width < 2 or grid.height < 2:
        raise QgsProcessingException("{} has {} x {} cells; at least 2 x 2 are needed.".format(
            name, grid.width, grid.height))
    if grid.nodata_mask.all():
        raise QgsProcessingException(
            "{}: every cell is nodata; there is no terrain to simulate on.".format(name))
    if not grid.crs_wkt:
        grid.crs_wkt = layer.crs().toWkt()
    return grid


# --- release points ---------------------------------------------------------------------------

def _value(raw, kind, layer_name, field, fid):
    """A number from an attribute value, or None for NULL (attributes.attribute_number)."""
    return attribute_number(raw, layer_name, field, fid, kind=kind, allow_null=True)


def read_sources(source, context, dem_crs, defaults, layer_name="SOURCES", feedback=None):
    """Release points of ``source`` in ``dem_crs``, with their optional fields.

    ``defaults``: {"n_blocks": int, "volume": m3, "height": m} used where a field is absent
    or NULL (vx, vy, vz default to 0). A multipoint with a single point is read as that point;
    one with several points is an error naming the feature (each point would need its own
    attributes). Returns a dict of arrays: x, y, fid, source_id, n_blocks, volume, height,
    vx, vy, vz; and the names of the fields used.
    Z values of the points are ignored (with a warning on ``feedback``): blocks start at the
    height above the DEM's ground given by the height field or default.
    Raises QgsProcessingException for an empty layer, features without geometry, multipoints,
    values that are not numbers, volumes <= 0, heights < 0 and n_blocks < 1.
    """
    fields = source.fields()
    # the optional fields present, matched without regard to case
    present = match_fields(fields, set(SOURCE_FIELDS) | {SOURCE_ID_FIELD}, layer_name)
    for low, name in present.items():
        check_numeric_field(fields, name, layer_name,
                            SOURCE_FIELDS.get(low, ("", "an integer id"))[1])
    request = QgsFeatureRequest()
    if source.sourceCrs().isValid():
        request.setDestinationCrs(dem_crs, context.transformContext())
    elif feedback is not None:
        feedback.pushWarning("{} has no CRS; its coordinates are taken to be in the DEM's CRS."
                             .format(layer_name))
    out = {k: [] for k in ("x", "y", "fid", "source_id", "n_blocks", "volume", "height", "vx",
                           "vy", "vz")}
    no_geometry, multi = [], []
    has_z = QgsWkbTypes.hasZ(source.wkbType())
    fill = dict(defaults)
    fill.update(vx=0.0, vy=0.0, vz=0.0)
    for feature in source.getFeatures(request):
        fid = feature.id()
        geom = feature.geometry()
        if geom is None or geom.isNull() or geom.isEmpty():
            no_geometry.append(fid)
            continue
        has_z = has_z or QgsWkbTypes.hasZ(geom.wkbType())
        if QgsWkbTypes.isMultiType(geom.wkbType()):
            points = geom.asMultiPoint()
            if len(points) != 1:
                multi.append(fid)
                continue
            point = points[0]
        else:
            point = geom.asPoint()
        out["x"].append(point.x())
        out["y"].append(point.y())
        out["fid"].append(fid)
        sid = fid
        if SOURCE_ID_FIELD in present:
            value = _value(feature[present[SOURCE_ID_FIELD]], "int", layer_name,
                           present[SOURCE_ID_FIELD], fid)
            sid = fid if value is None else int(value)
        out["source_id"].append(sid)
        for key, (kind, _text) in SOURCE_FIELDS.items():
            value = None
            if key in present:
                value = _value(feature[present[key]], kind, layer_name, present[key], fid)
            out[key].append(fill[key] if value is None else value)
    if no_geometry:
        raise QgsProcessingException("{}: feature(s) {} have no geometry; give every release "
                                     "point a location or remove it.".format(
                                         layer_name, _list_ids(no_geometry)))
    if multi:
        raise QgsProcessingException(
            "{}: feature(s) {} are multipoints with several points; split them into single "
            "points (Vector geometry > Multipart to singleparts), each with its own attributes."
            .format(layer_name, _list_ids(multi)))
    if not out["x"]:
        raise QgsProcessingException("{} holds no release points.".format(layer_name))
    if has_z and feedback is not None:
        # The model starts a block at a height above the ground under it (the DEM's), so an
        # absolute elevation in Z has no place; said once, so that no one expects it used.
        height = ("its field '{}' (RELEASE_HEIGHT where it is empty)".format(present["height"])
                  if "height" in present else
                  "RELEASE_HEIGHT ({:g} m)".format(fill["height"]))
        feedback.pushWarning(
            "{}: the points have Z values; Z is ignored. Blocks start at the height above the "
            "DEM's ground given by {}.".format(layer_name, height))
    arrays = {k: np.asarray(v, dtype=np.int64 if k in ("fid", "source_id", "n_blocks")
                            else np.float64) for k, v in out.items()}
    fid = arrays["fid"]
    for key, test, rule in (("volume", arrays["volume"] <= 0, "must be > 0 m3"),
                            ("height", arrays["height"] < 0, "must be >= 0 m"),
                            ("n_blocks", arrays["n_blocks"] < 1, "must be at least 1")):
        if test.any():
            origin = ("field '{}'".format(present[key]) if key in present
                      else "the default {}".format(key))
            raise QgsProcessingException("{}: {} {} ({}); feature(s) {} have {:g}.".format(
                layer_name, origin, rule, SOURCE_FIELDS[key][1], _list_ids(fid[test]),
                float(arrays[key][test][0])))
    return arrays, sorted(present.values())


def prepare_terrain(grid, points, feedback, times=None):
    """The rockfall.Terrain of a DEM RasterGrid, with the kernels loaded (saying when the
    first run compiles them) and the release points checked to lie on it.

    ``times``: a dict that gets the seconds of its parts (numba import, kernel load,
    terrain), for the algorithm's "Time by phase" line."""
    import time

    t_start = time.perf_counter()
    # numba and the kernel cache are imported here, where a simulation is about to run, not
    # when the plugin loads (rockfall.warmup reads numba's version from its metadata)
    import numba  # noqa: F401  (timed apart from the kernels' own load)

    from ..rockfall.terrain import Terrain
    from ..rockfall.warmup import COMPILE_TIME, kernel_cache_is_cold, load_kernels
    from .kernel_warmup import wait_for_warmup

    t_numba = time.perf_counter()
    # QGIS desktop may be compiling the kernels in the background (kernel_warmup.py): wait
    # for it rather than compile them a second time in parallel
    wait_for_warmup(feedback)
    cold = kernel_cache_is_cold()
    load_kernels()
    if cold:
        feedback.pushInfo("Compiling the simulation kernel, once (first run on this computer; "
                          "{}).".format(COMPILE_TIME))
    t_kernel = time.perf_counter()
    try:
        terrain = Terrain.from_geotransform(grid.array, grid.geotransform, grid.nodata_mask)
    except ValueError as err:
        raise QgsProcessingException("DEM: {}".format(err)) from err
    check_inside(terrain, points["x"], points["y"], points["fid"])
    report_holes(terrain, feedback)
    if times is not None:
        times.update({"numba import": t_numba - t_start, "kernel load": t_kernel - t_numba,
                      "terrain": time.perf_counter() - t_kernel})
    return terrain


def report_holes(terrain, feedback, name="DEM"):
    """Warn about nodata holes inside the DEM (nodata not connected to its border): how many
    cells, their share, their extent and the centres of the largest patches. Pieces that
    reach them end with status nodata. Returns the report of Terrain.holes (None: no holes)."""
    holes = terrain.holes()
    if holes is None:
        return None
    x_a, y_a, x_b, y_b = holes["bbox"]
    feedback.pushWarning(
        "{}: {} nodata cell(s) ({:.2g} % of the DEM) in {} hole(s) inside the DEM, within "
        "x {:.1f}..{:.1f}, y {:.1f}..{:.1f}; largest at {}. Pieces that reach a hole end "
        "there with status nodata (not left_dem, which is kept for the DEM's edge and "
        "outline). If these are gaps in the data, fill them first (Raster > Analysis > Fill "
        "nodata).".format(name, holes["cells"], 100.0 * holes["share"], holes["patches"],
                          x_a, x_b, y_a, y_b,
                          ", ".join("({:.1f}, {:.1f})".format(x, y)
                                    for x, y in holes["centres"])))
    return holes


def check_inside(terrain, x, y, fid, layer_name="SOURCES"):
    """Raise naming the features whose release point is outside the DEM or on nodata."""
    ground = np.atleast_1d(np.asarray(terrain.height(x, y), dtype=np.float64))
    bad = ~np.isfinite(ground)
    if bad.any():
        raise QgsProcessingException(
            "{}: release point(s) of feature(s) {} lie outside the DEM or on its nodata cells "
            "(the usable area ends half a cell inside the DEM's edge).".format(
                layer_name, _list_ids(np.asarray(fid)[bad])))


# --- IBSD -------------------------------------------------------------------------------------

def read_ibsd(source, field, layer_name="IBSD", parameter_name="IBSD_FIELD"):
    """Block volumes (m3) of the IBSD table or layer; errors name the feature at fault."""
    fields = source.fields()
    idx = fields.lookupField(field) if field else -1
    if idx < 0:
        # the default name matched without regard to case, as for SOURCES
        lowered = [f.name().lower() for f in fields]
        if field and field.lower() in lowered:
            idx = lowered.index(field.lower())
    if idx < 0:
        raise QgsProcessingException("{} has no field '{}' (set {}). Its fields are: {}.".format(
            layer_name, field, parameter_name, ", ".join(fields.names()) or "none"))
    name = fields.at(idx).name()
    request = QgsFeatureRequest().setFlags(REQUEST_NO_GEOMETRY)
    request.setSubsetOfAttributes([idx])
    volumes, bad_fids, nulls = [], [], []
    for feature in source.getFeatures(request):
        value = _value(feature[idx], "float", layer_name, name, feature.id())
        if value is None:
            nulls.append(feature.id())
            continue
        if value <= 0:
            bad_fids.append((feature.id(), value))
        volumes.append(value)
    if nulls:
        raise QgsProcessingException("{}: field '{}' is empty (NULL) for feature(s) {}; every "
                                     "block needs a volume.".format(layer_name, name,
                                                                    _list_ids(nulls)))
    if bad_fids:
        raise QgsProcessingException(
            "{}: block volumes must be > 0 m3; field '{}' of feature(s) {} holds {:g}.".format(
                layer_name, name, _list_ids([f for f, _v in bad_fids]), bad_fids[0][1]))
    if not volumes:
        raise QgsProcessingException("{} holds no blocks: the block size distribution is "
                                     "empty.".format(layer_name))
    return np.asarray(volumes, dtype=np.float64)


#: Extensions of IBSD files read here as plain text when they hold one column: GDAL's CSV
#: reader needs two columns, so QGIS cannot load the simplest file a user has.
IBSD_TEXT_EXTENSIONS = (".csv", ".txt")


def ibsd_text_file(value):
    """The path of an IBSD parameter value that is a one-column text file (.csv or .txt whose
    first line holds no comma, semicolon or tab), else None. read_ibsd_file reads those."""
    if isinstance(value, QgsProcessingFeatureSourceDefinition):
        value = value.source.staticValue()
    if not isinstance(value, str) or not value:
        return None
    path = value.split("|", 1)[0]
    if os.path.splitext(path)[1].lower() not in IBSD_TEXT_EXTENSIONS or not os.path.isfile(path):
        return None
    try:
        with open(path, encoding="utf-8-sig", errors="replace") as handle:
            for line in handle:
                if line.strip():
                    return None if any(sep in line for sep in ",;\t") else path
    except OSError:
        return path  # read_ibsd_file says why it cannot be read
    return path  # empty: read_ibsd_file says it holds no blocks


def _ibsd_number(text):
    """float of one IBSD value; a decimal comma ("1,5") is read too (the file has one column,
    so a comma cannot separate columns). ValueError if it is not a number."""
    if text.count(",") == 1 and "." not in text:
        text = text.replace(",", ".")
    return float(text)


def read_ibsd_file(path, layer_name="IBSD"):
    """Block volumes (m3) of a one-column text file: an optional header line naming the column
    (any text that is not a number), then one volume per line; blank lines are skipped.

    Returns (volumes as a float64 array, the header or None). Raises QgsProcessingException
    naming the line at fault for a value that is not a finite number or not > 0, and for a
    file without volumes, as read_ibsd does for a layer.
    """
    where = "{} file {}".format(layer_name, path)
    volumes, bad, header = [], [], None
    try:
        with open(path, encoding="utf-8-sig", newline="") as handle:
            for number, raw in enumerate(handle, start=1):
                text = raw.strip().strip("\"'").strip()
                if not text:
                    continue
                try:
                    value = _ibsd_number(text)
                except ValueError:
                    if header is None and not volumes and not bad:
                        header = text
                        continue
                    raise QgsProcessingException(
                        "{}, line {}: '{}' is not a number; give one block volume (m3) per "
                        "line.".format(where, number, text)) from None
                if not np.isfinite(value):
                    raise QgsProcessingException("{}, line {}: '{}' is not a finite number."
                                                 .format(where, number, text))
                if value <= 0:
                    bad.append((number, value))
                volumes.append(value)
    except OSError as exc:
        raise QgsProcessingException("{}: cannot be read ({}).".format(
            where, exc.strerror or exc)) from exc
    except UnicodeDecodeError:
        raise QgsProcessingException("{}: not a text file (UTF-8); give a CSV or text file "
                                     "with one block volume (m3) per line.".format(where)) from None
    if bad:
        raise QgsProcessingException(
            "{}: block volumes must be > 0 m3; line(s) {} hold {:g}.".format(
                where, _list_ids([n for n, _v in bad]), bad[0][1]))
    if not volumes:
        raise QgsProcessingException("{} holds no blocks: the block size distribution is "
                                     "empty.".format(where))
    return np.asarray(volumes, dtype=np.float64), header


# --- coverage -----------------------------------------------------------------------------------

def check_default_class(table, default_class):
    """Raise naming DEFAULT_CLASS unless ``table`` has that class (the class of a DEM without
    a ground cover)."""
    try:
        table.index_of(default_class)
    except ValueError as err:
        raise QgsProcessingException("DEFAULT_CLASS: {}".format(err)) from err


def check_uncovered(layer, uncovered, dem_cells, table, default_class, feedback=None,
                    name="COVERAGE"):
    """The DEM cells the ground cover ``layer`` leaves without a class (``uncovered`` of
    ``dem_cells``): none at all is refused (almost surely another site or a wrongly assigned
    CRS); some get DEFAULT_CLASS, which the table must have, with a warning of their share."""
    if not uncovered:
        return
    if uncovered == dem_cells:
        # Almost surely a mistake (another site, or a CRS assigned wrongly), not a choice.
        raise QgsProcessingException(
            "{} does not overlap the DEM (or holds only nodata over it): no DEM cell gets a "
            "class from it. Check its extent and CRS ({}), or leave {} empty to use "
            "DEFAULT_CLASS everywhere.".format(
                name, layer.crs().authid() or layer.crs().description() or "none", name))
    share = 100.0 * uncovered / max(dem_cells, 1)
    try:
        table.index_of(default_class)
    except ValueError as err:
        raise QgsProcessingException(
            "{}: {:.1f} % of the DEM cells lie outside the coverage or on its nodata, and "
            "they would get DEFAULT_CLASS, but {}".format(name, share, err)) from err
    if feedback is not None:
        feedback.pushWarning(
            "{}: {:.2f} % of the DEM cells ({} of {}) lie outside the coverage raster or on "
            "its nodata; they get DEFAULT_CLASS {}.".format(
                name, share, uncovered, dem_cells, default_class))


def connect_dask(scheduler, feedback):
    """(client, things to close) of the Dask scheduler at ``scheduler`` (empty: a local
    cluster started for the run), said on ``feedback``; QgsProcessingException naming
    DASK_SCHEDULER when it cannot be reached."""
    from ..rockfall import distributed as dist
    try:
        client, closers = dist.connect(scheduler or None)
    except (OSError, ValueError) as err:
        raise QgsProcessingException("DASK_SCHEDULER: cannot connect to '{}': {}"
                                     .format(scheduler, err)) from err
    feedback.pushInfo("Dask: {} worker thread(s) at {}.".format(
        sum(client.nthreads().values()), scheduler or "a local cluster"))
    return client, closers


def prepare_coverage(layer, grid, table, default_class, feedback=None, name="COVERAGE",
                     indexed=False):
    """Coverage classes on the DEM grid (float array, NaN where uncovered) after the checks;
    with ``indexed``, (classes, their rockfall.CoverageIndex for ``table``): the check's
    mapping, which simulate() takes instead of the classes so that no run maps them again
    (None, None without a layer).

    The raster is resampled onto the DEM grid by nearest neighbour whatever its extent, cell
    size or CRS (warp_to_grid). DEM cells it does not cover get ``default_class``, and a
    warning gives their share. Classes missing from ``table`` raise QgsProcessingException with
    the model's message (which lists them).
    """
    from .raster_io import warp_to_grid

    if layer is None:
        check_default_class(table, default_class)
        return (None, None) if indexed else None
    classes, valid = warp_to_grid(layer, grid, resample="near", name=name)
    dem_cells = ~grid.nodata_mask
    uncovered = dem_cells & ~valid
    check_uncovered(layer, int(uncovered.sum()), int(dem_cells.sum()), table, default_class,
                    feedback, name)
    classes = np.where(valid & dem_cells, classes, np.nan)
    # Under DEM nodata no block ever moves; any known class keeps the model's check quiet.
    classes[grid.nodata_mask] = float(table.codes[0])
    try:
        # the check: the classes of the covered DEM cells (NaN ones get default_class)
        index = table.indexed(classes, default_class=default_class)
    except ValueError as err:
        raise QgsProcessingException("{}: {}".format(name, err)) from err
    return (classes, index) if indexed else classes


# --- outputs ------------------------------------------------------------------------------------

#: Fields of the stop-point layer (public API, in this order): name -> kind (compat.make_field).
#: (rockfall.accumulate.STOP_FIELDS are the raw arrays of the model, not these.)
STOP_POINT_FIELDS = (
    ("block_id", "int64"), ("root_id", "int64"),
    ("parent_id", "int64"), ("generation", "int"),
    ("source_id", "int64"), ("run", "int"), ("volume_m3", "double"),
    ("mass_kg", "double"), ("runout_m", "double"),
    ("max_energy_kj", "double"), ("impacts", "int"),
    ("status", "string"),
)


#: The fields a run with a forest adds to the stop points: the trees the piece met and the
#: energy (kJ) they took from it.
TREE_STOP_FIELDS = (("tree_impacts", "int"), ("tree_energy_kj", "double"))


def stop_fields(trees=False):
    """The stop points' fields (STOP_POINT_FIELDS, and TREE_STOP_FIELDS with a forest)."""
    fields = QgsFields()
    for name, kind in STOP_POINT_FIELDS + (TREE_STOP_FIELDS if trees else ()):
        fields.append(make_field(name, kind))
    return fields


def stop_columns(stops, run):
    """The attributes of one run's stops dict (rockfall result.stops), one Python list per
    field of STOP_POINT_FIELDS, in that order, and of TREE_STOP_FIELDS after them when the
    run had a forest (tolist: Python ints and floats)."""
    status_names = list(STATUS_NAMES)
    columns = {key: stops[key].tolist() for key in (
        "block_id", "root_id", "parent_id", "generation", "source_id", "volume_m3", "mass_kg",
        "runout_m", "max_energy_kj", "impacts")}
    columns["run"] = [int(run)] * len(stops["x"])
    columns["status"] = [status_names[s] for s in stops["status"].tolist()]
    out = [columns[name] for name, _kind in STOP_POINT_FIELDS]
    if "tree_impacts" in stops:
        out += [stops[name].tolist() for name, _kind in TREE_STOP_FIELDS]
    return out


def stop_features(stops, run, fields):
    """QgsFeatures (PointZ at the stop) of one run's stops dict (rockfall result.stops)."""
    for x, y, z, attributes in zip(stops["x"].tolist(), stops["y"].tolist(),
                                   stops["z"].tolist(), zip(*stop_columns(stops, run))):
        feature = QgsFeature(fields)
        feature.setGeometry(QgsGeometry(QgsPoint(x, y, z)))
        feature.setAttributes(list(attributes))
        yield feature


def trajectory_fields():
    fields = QgsFields()
    for name, kind in (("block_id", "int64"), ("root_id", "int64"),
                       ("source_id", "int64"), ("run", "int")):
        fields.append(make_field(name, kind))
    return fields


def trajectory_features(lines, source_ids, run, fields):
    """LineStringZ features of result.trajectories: (release index, block_id, xyz)."""
    for root, block_id, xyz in lines:
        feature = QgsFeature(fields)
        line = QgsLineString([QgsPoint(float(p[0]), float(p[1]), float(p[2])) for p in xyz])
        feature.setGeometry(QgsGeometry(line))
        feature.setAttributes([int(block_id), int(root), int(source_ids[root]), int(run)])
        yield feature
