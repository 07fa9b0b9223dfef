"""Adapters of the barriers and evaluation lines: QGIS line layers -> rockfall.barriers.Barriers,
crossing records -> point features, summary rows -> a table, design curves -> an HTML report.

Reading (:func:`read_lines`; every error a QgsProcessingException naming the parameter key,
the feature id and, where one is at fault, the field):

* barriers: a line layer with the numeric fields ``capacity_kj`` (energy the barrier absorbs,
  kJ, > 0) and ``height_m`` (effective height above the ground, m, > 0), optional ``name``;
* evaluation lines: a line layer, optional ``name``; they stop nothing, every crossing is
  recorded (to size a barrier where there is none yet).

Fields are matched without regard to case, as the release points' are. Geometries are
transformed to the DEM's CRS; a multi-line is one line of several parts; curved geometries
are segmentized. Line ids (the crossings' ``line``) are the barriers in feature order, then
the evaluation lines in feature order.

Writing: :func:`crossing_fields`, :func:`crossing_columns`, :func:`crossing_features` (PointZ
at the crossing, one feature per crossing of one run); :func:`summary_fields`,
:func:`summary_features` (a table without geometry, one row per line and run from
``rockfall.barriers.summary_rows``); :func:`write_design_report` (exceedance curves of the
energy and passing height at every line, with rockgis_plugin.report.HtmlReport).
"""
import numpy as np
from qgis.core import (
    QgsCoordinateTransform,
    QgsCsException,
    QgsFeature,
    QgsGeometry,
    QgsPoint,
    QgsProcessingException,
    QgsProcessingParameterFeatureSource,
    QgsWkbTypes,
)
from qgis.PyQt.QtCore import QCoreApplication

from ..rockfall.barriers import (CROSSING_FIELDS, KIND_BARRIER, KIND_EVALUATION, KIND_NAMES,
                                 OUTCOME_NAMES, Barriers, design_curves, exceedance)
from .attributes import attribute_number, check_numeric_field, is_null, match_fields
from .compat import KIND_LINE, KIND_NONE, KIND_POINT, KIND_POLYGON, SOURCE_LINE, make_fields

#: Parameter keys the simulation uses for the two layers (read_lines takes them as arguments).
BARRIERS = "BARRIERS"
EVALUATION_LINES = "EVALUATION_LINES"

#: The fields of a barrier layer: name -> (required, description for messages).
BARRIER_FIELDS = {
    "capacity_kj": (True, "energy the barrier absorbs, kJ"),
    "height_m": (True, "effective height above the ground, m"),
    "name": (False, "name of the line"),
}
#: The fields of an evaluation-line layer.
EVALUATION_FIELDS = {"name": (False, "name of the line")}

#: Fields of the crossing-point layer (public API, in this order): name -> kind
#: (compat.make_field), following the stop points' conventions.
CROSSING_POINT_FIELDS = (
    ("line_id", "int"), ("line_name", "string"), ("line_kind", "string"), ("run", "int"),
    ("block_id", "int64"), ("root_id", "int64"), ("parent_id", "int64"),
    ("generation", "int"), ("source_id", "int64"), ("volume_m3", "double"),
    ("mass_kg", "double"), ("energy_kj", "double"), ("residual_energy_kj", "double"),
    ("passing_height_m", "double"), ("speed_m_s", "double"), ("angle_deg", "double"),
    ("outcome", "string"), ("direction", "int"), ("time_s", "double"),
)

#: Fields of the summary table (public API, in this order); the key of summary_rows' dicts
#: each comes from where it differs from the field name.
SUMMARY_FIELDS = (
    ("line_id", "int"), ("line_name", "string"), ("kind", "string"), ("run", "int"),
    ("capacity_kj", "double"), ("height_m", "double"), ("reaching", "int"),
    ("stopped", "int"), ("broke_through", "int"), ("passed_over", "int"), ("crossed", "int"),
    ("fragments", "int"),
    ("energy_p50", "double"), ("energy_p95", "double"), ("energy_p99", "double"),
    ("energy_max", "double"),
    ("height_p50", "double"), ("height_p95", "double"), ("height_p99", "double"),
    ("height_max", "double"),
)
_SUMMARY_KEYS = {"line_id": "line", "line_name": "name"}

#: Exceedance probabilities (%) of the design table of the report.
DESIGN_PROBABILITIES = (50.0, 20.0, 10.0, 5.0, 1.0)


def tr(text):
    return QCoreApplication.translate("RockGIS", text)


def _list_ids(ids, limit=10):
    ids = [str(i) for i in ids]
    text = ", ".join(ids[:limit])
    return text + (" and {} more".format(len(ids) - limit) if len(ids) > limit else "")


# --- parameters ---------------------------------------------------------------------------------

def line_parameters(barriers_key=BARRIERS, evaluation_key=EVALUATION_LINES):
    """The two optional line-layer parameters, help set: (barriers, evaluation lines)."""
    barriers = QgsProcessingParameterFeatureSource(
        barriers_key, tr("Barriers (rockfall nets, dams, walls)"), [SOURCE_LINE],
        optional=True)
    barriers.setHelp(tr(
        "Optional line layer of protection barriers, in any CRS (transformed to the DEM's). "
        "Fields, matched without regard to case: capacity_kj (the energy the barrier "
        "absorbs, kJ, > 0, such as a net's maximum energy level), height_m (its effective "
        "height above the ground, m, > 0), optional name. A piece crossing a barrier below "
        "its height stops there if its kinetic energy is at most the capacity, otherwise it "
        "breaks through with part of the energy above the capacity; a piece passing higher "
        "passes over it. A multi-line is one barrier of several parts; a line must not cross "
        "itself and must lie on the DEM. The first run with barriers or evaluation lines on a "
        "computer compiles the simulation kernel's variant for them (about a minute with numba"
        " 0.56, several with numba 0.61); later runs load it from the cache."))
    evaluation = QgsProcessingParameterFeatureSource(
        evaluation_key, tr("Evaluation lines"), [SOURCE_LINE], optional=True)
    evaluation.setHelp(tr(
        "Optional line layer of evaluation lines, in any CRS (transformed to the DEM's), "
        "optional field name. They stop nothing: every crossing is recorded with its "
        "energy, passing height, speed and angle, to size a barrier where there is none yet. "
        "A multi-line is one line of several parts; a line must not cross itself and must "
        "lie on the DEM."))
    return barriers, evaluation


# --- reading ------------------------------------------------------------------------------------

def _field_map(fields, wanted, layer_name):
    """lower-case name -> actual name of the fields of ``wanted`` present in ``fields``."""
    present = match_fields(fields, wanted, layer_name)
    missing = [name for name, (required, _text) in wanted.items()
               if required and name not in present]
    if missing:
        raise QgsProcessingException(
            "{} has no field {} ({}). Its fields are: {}.".format(
                layer_name, " and no field ".join("'{}'".format(m) for m in missing),
                "; ".join("{}: {}".format(m, wanted[m][1]) for m in missing),
                ", ".join(fields.names()) or "none"))
    for low, name in present.items():
        if low != "name":
            check_numeric_field(fields, name, layer_name, wanted[low][1])
    return present


def _require_lines(source, layer_name):
    kind = QgsWkbTypes.geometryType(source.wkbType())
    what = {KIND_NONE: "a table without geometry", KIND_POINT: "a point layer",
            KIND_POLYGON: "a polygon layer"}
    for known, text in what.items():
        if kind == known:
            hint = (" (Vector geometry > Polygons to lines turns outlines into lines)"
                    if known == KIND_POLYGON else "")
            raise QgsProcessingException(
                "{} is {}; a line layer is needed{}.".format(layer_name, text, hint))


def _transform(source, dem_crs, context, layer_name, feedback):
    """The QgsCoordinateTransform of ``source`` to ``dem_crs``, or None (same CRS, or the
    source has none: its coordinates are taken to be in the DEM's CRS)."""
    crs = source.sourceCrs()
    if not crs.isValid():
        if feedback is not None:
            feedback.pushWarning("{} has no CRS; its coordinates are taken to be in the "
                                 "DEM's CRS.".format(layer_name))
        return None
    if dem_crs is None or not dem_crs.isValid() or crs == dem_crs:
        return None
    return QgsCoordinateTransform(crs, dem_crs, context.transformContext())


def _parts(feature, transform, layer_name):
    """The parts of a feature's line geometry in the DEM's CRS: a list of (n, 2) arrays."""
    fid = feature.id()
    geom = feature.geometry()
    if geom is None or geom.isNull() or geom.isEmpty():
        raise QgsProcessingException(
            "{}: feature {} has no geometry; draw the line or remove the feature."
            .format(layer_name, fid))
    if geom.type() != KIND_LINE:
        raise QgsProcessingException(
            "{}: feature {} is not a line ({}); give lines only.".format(
                layer_name, fid, QgsWkbTypes.displayString(geom.wkbType())))
    geom = QgsGeometry(geom)
    if QgsWkbTypes.isCurvedType(geom.wkbType()):
        # arcs as straight segments (QGIS's default tolerance): the kernel intersects segments
        geom = QgsGeometry(geom.constGet().segmentize())
    if transform is not None:
        try:
            geom.transform(transform)
        except QgsCsException as exc:
            raise QgsProcessingException(
                "{}: feature {} cannot be transformed to the DEM's CRS ({}); check the "
                "layer's CRS.".format(layer_name, fid, exc)) from None
    if QgsWkbTypes.isMultiType(geom.wkbType()):
        polylines = geom.asMultiPolyline()
    else:
        polylines = [geom.asPolyline()]
    parts = []
    for k, line in enumerate(polylines):
        if len(line) < 2:
            where = " part {}".format(k + 1) if len(polylines) > 1 else ""
            raise QgsProcessingException(
                "{}: feature {}{} has {} vertex; a line needs at least two (an invalid "
                "geometry: fix it with Vector geometry > Fix geometries or redraw it)."
                .format(layer_name, fid, where, len(line)))
        xy = np.array([(p.x(), p.y()) for p in line], dtype=np.float64)
        if not np.all(np.isfinite(xy)):
            raise QgsProcessingException(
                "{}: feature {} has a vertex that is not a number (an invalid geometry, or "
                "one the transformation to the DEM's CRS failed on).".format(layer_name, fid))
        parts.append(xy)
    if not parts:
        raise QgsProcessingException(
            "{}: feature {} has no vertices; draw the line or remove the feature."
            .format(layer_name, fid))
    return parts


def _number(feature, field, layer_name, what):
    """The number in ``field`` of ``feature``; NULL is refused naming the feature."""
    raw = feature[field]
    if is_null(raw):
        raise QgsProcessingException(
            "{}: field '{}' of feature {} is empty (NULL); every barrier needs its {}."
            .format(layer_name, field, feature.id(), what))
    return attribute_number(raw, layer_name, field, feature.id())


def _name(feature, present):
    if "name" not in present:
        return None
    raw = feature[present["name"]]
    if is_null(raw):
        return None
    return str(raw).strip()


def _read_layer(source, context, dem_crs, layer_name, barriers, kind, feedback):
    wanted = BARRIER_FIELDS if kind == KIND_BARRIER else EVALUATION_FIELDS
    _require_lines(source, layer_name)
    present = _field_map(source.fields(), wanted, layer_name)
    transform = _transform(source, dem_crs, context, layer_name, feedback)
    count = 0
    for feature in source.getFeatures():
        parts = _parts(feature, transform, layer_name)
        name = _name(feature, present)
        try:
            if kind == KIND_BARRIER:
                capacity = _number(feature, present["capacity_kj"], layer_name,
                                   "capacity (kJ)")
                height = _number(feature, present["height_m"], layer_name,
                                 "height above the ground (m)")
                barriers.add_barrier(parts, capacity, height, name=name, fid=feature.id(),
                                     layer=layer_name)
            else:
                barriers.add_evaluation_line(parts, name=name, fid=feature.id(),
                                             layer=layer_name)
        except ValueError as err:
            raise QgsProcessingException(str(err)) from err
        count += 1
    if count == 0:
        raise QgsProcessingException(
            "{} holds no lines; draw at least one or leave {} empty.".format(
                layer_name, layer_name))
    return count


def read_lines(alg, parameters, context, dem_crs, barriers_key=BARRIERS,
               evaluation_key=EVALUATION_LINES, feedback=None):
    """The barriers and evaluation lines of ``parameters`` in ``dem_crs``: a
    rockfall.barriers.Barriers (barriers first, then evaluation lines, each in feature order:
    the crossings' line ids), or None when neither layer is given.

    Raises QgsProcessingException naming the parameter key and the feature at fault: a layer
    that is not of lines or holds none, a missing field (listing the layer's fields), a
    geometry that is missing, empty, invalid or crossing itself, a NULL or non-positive
    capacity or height. ``feedback`` (optional) is warned about a layer without CRS."""
    barriers = Barriers()
    given = False
    for key, kind in ((barriers_key, KIND_BARRIER), (evaluation_key, KIND_EVALUATION)):
        if key is None or is_null(parameters.get(key)):
            continue
        source = alg.parameterAsSource(parameters, key, context)
        if source is None:
            # given, but not a layer QGIS can load: say so rather than run without it
            raise QgsProcessingException(alg.invalidSourceError(parameters, key))
        given = True
        _read_layer(source, context, dem_crs, key, barriers, kind, feedback)
    return barriers if given else None


# --- crossing points ----------------------------------------------------------------------------

def crossing_fields():
    """QgsFields of the crossing-point layer (CROSSING_POINT_FIELDS); geometry PointZ."""
    return make_fields(CROSSING_POINT_FIELDS)


def _crossing_count(crossings):
    if not crossings or "line" not in crossings:
        return 0
    return int(np.asarray(crossings["line"]).size)


def crossing_columns(crossings, barriers, run):
    """The attributes of one run's crossings (result.crossings, keyed by CROSSING_FIELDS),
    one Python list per field of CROSSING_POINT_FIELDS, in that order (Python ints, floats
    and texts). ``run``: the run number of them all, or None to take the crossings' own
    ``run`` array (crossings of several runs together)."""
    n = _crossing_count(crossings)
    if n == 0:
        return [[] for _ in CROSSING_POINT_FIELDS]
    lines = barriers.lines
    line = np.asarray(crossings["line"], np.int64).tolist()
    columns = {key: np.asarray(crossings[key]).tolist() for key in (
        "block_id", "root_id", "parent_id", "generation", "source_id", "volume_m3", "mass_kg",
        "energy_kj", "residual_energy_kj", "passing_height_m", "speed_m_s", "angle_deg",
        "time_s")}
    columns["direction"] = np.asarray(crossings["direction"], np.int64).tolist()
    columns["line_id"] = line
    columns["line_name"] = [lines[k].name or "" for k in line]
    columns["line_kind"] = [KIND_NAMES[lines[k].kind] for k in line]
    columns["run"] = (np.asarray(crossings["run"], np.int64).tolist() if run is None
                      else [int(run)] * n)
    columns["outcome"] = [OUTCOME_NAMES[o]
                          for o in np.asarray(crossings["outcome"], np.int64).tolist()]
    return [columns[name] for name, _kind in CROSSING_POINT_FIELDS]


def crossing_features(crossings, barriers, run, fields=None):
    """QgsFeatures (PointZ at the crossing: x, y, z of the piece) of one run's crossings
    (crossing_columns: ``run`` None takes the crossings' ``run`` array); a generator."""
    fields = crossing_fields() if fields is None else fields
    if _crossing_count(crossings) == 0:
        return
    xyz = zip(*(np.asarray(crossings[k], np.float64).tolist() for k in ("x", "y", "z")))
    for (x, y, z), attributes in zip(xyz, zip(*crossing_columns(crossings, barriers, run))):
        feature = QgsFeature(fields)
        feature.setGeometry(QgsGeometry(QgsPoint(x, y, z)))
        feature.setAttributes(list(attributes))
        yield feature


# --- summary table ------------------------------------------------------------------------------

def summary_fields():
    """QgsFields of the summary table (SUMMARY_FIELDS); no geometry."""
    return make_fields(SUMMARY_FIELDS)


def _null(value):
    """None (NULL) for a missing value (None, NaN); numpy scalars as Python numbers."""
    if value is None:
        return None
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def summary_features(rows, fields=None):
    """QgsFeatures without geometry of rockfall.barriers.summary_rows(...): one per line and
    run (run 0: all runs together); missing percentiles and the capacity and height of
    evaluation lines are NULL."""
    fields = summary_fields() if fields is None else fields
    for row in rows:
        feature = QgsFeature(fields)
        feature.setAttributes([_null(row.get(_SUMMARY_KEYS.get(name, name)))
                               for name, _kind in SUMMARY_FIELDS])
        yield feature


# --- design report ------------------------------------------------------------------------------

def exceeded_values(values, probabilities=DESIGN_PROBABILITIES):
    """The values exceeded (reached or passed) with each of ``probabilities`` (%), read off
    the empirical exceedance curve (rockfall.barriers.exceedance): the largest value whose
    P(X >= value) is at least the probability. None where the sample is too small to reach
    it (a probability below 1 / n) or empty."""
    v, p = exceedance(values)
    out = []
    for prob in probabilities:
        q = prob / 100.0
        if v.size == 0 or q < 1.0 / v.size - 1e-12:
            out.append(None)
            continue
        out.append(float(v[np.flatnonzero(p >= q - 1e-12)[-1]]))
    return out


def _empty_crossings():
    return {key: np.empty(0) for key in CROSSING_FIELDS}


def _line_title(k, line):
    text = "Line {}: {}".format(k, line.name or "{} feature {}".format(line.layer, line.fid))
    if line.kind == KIND_BARRIER:
        return text + " (barrier, capacity {:g} kJ, height {:g} m)".format(line.capacity_kj,
                                                                           line.height_m)
    return text + " (evaluation line)"


_CURVES = (("all", "all pieces", "black", "-", 1.8),
           ("blocks", "unbroken blocks (generation 0)", "C0", "-", 1.2),
           ("fragments", "fragments (generation > 0)", "C1", "--", 1.2))


def _draw_curves(curves, line):
    """A figure drawer: exceedance probability against energy and against passing height."""
    def draw(fig):
        panels = (("energy_kj", "Energy at the line (kJ)", line.capacity_kj, "capacity"),
                  ("passing_height_m", "Passing height (m)", line.height_m, "height"))
        for i, (quantity, xlabel, limit, limit_name) in enumerate(panels):
            ax = fig.add_subplot(1, 2, i + 1)
            for key, label, colour, style, width in _CURVES:
                v, p = curves[quantity][key]
                if v.size:
                    # P(X >= x) is p[i] on (v[i-1], v[i]]: the step rises to the left
                    ax.plot(v, p, drawstyle="steps-pre", marker="o", markersize=2.5,
                            color=colour, linestyle=style, linewidth=width,
                            label="{} ({})".format(label, v.size))
            if line.kind == KIND_BARRIER:
                unit = "kJ" if quantity == "energy_kj" else "m"
                ax.axvline(limit, color="red", linestyle=":", linewidth=1.5,
                           label="barrier {} {:g} {}".format(limit_name, limit, unit))
            ax.set_yscale("log")
            ax.set_xlabel(xlabel)
            ax.set_ylabel("Exceedance probability P(X >= x)")
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize="x-small")
    return draw


def _summary_table(report, line_rows):
    header = ["run", "reaching", "stopped", "broke through", "passed over", "crossed",
              "fragments", "energy p50 (kJ)", "p95", "p99", "max",
              "height p50 (m)", "p95", "p99", "max"]
    table = []
    for row in line_rows:
        table.append(["all" if row["run"] == 0 else row["run"]]
                     + [row[k] for k in ("reaching", "stopped", "broke_through", "passed_over",
                                         "crossed", "fragments", "energy_p50", "energy_p95",
                                         "energy_p99", "energy_max", "height_p50",
                                         "height_p95", "height_p99", "height_max")])
    report.table(header, table, caption="Crossings by run (run 'all': every run together)")


def _line_section(report, k, line, crossings, line_rows, n_runs):
    report.heading(_line_title(k, line))
    _summary_table(report, line_rows)
    at = np.asarray(crossings["line"], np.int64) == k
    n = int(at.sum())
    if n == 0:
        report.paragraph("No piece reached this line{}: there are no design curves to "
                         "draw.".format(" in any of the {} runs".format(n_runs)
                                        if n_runs > 1 else ""))
        return
    gen = np.asarray(crossings["generation"])[at]
    energy = np.asarray(crossings["energy_kj"], np.float64)[at]
    height = np.asarray(crossings["passing_height_m"], np.float64)[at]
    fragments = int(np.sum(gen > 0))
    pooled = " (all {} runs pooled)".format(n_runs) if n_runs > 1 else ""
    report.paragraph(
        "{} crossing(s){}; {} of them ({:.1f} %) by fragments (generation > 0), {} by "
        "unbroken blocks.".format(n, pooled, fragments, 100.0 * fragments / n, n - fragments))
    if line.kind == KIND_BARRIER:
        over = int(np.sum(height > line.height_m))
        strong = int(np.sum((energy > line.capacity_kj) & (height <= line.height_m)))
        report.paragraph(
            "{} crossing(s) ({:.1f} %) pass above the barrier's height of {:g} m; {} "
            "({:.1f} %) hit it with more than its capacity of {:g} kJ.".format(
                over, 100.0 * over / n, line.height_m, strong, 100.0 * strong / n,
                line.capacity_kj))
    curves = design_curves(crossings, k)
    rows = []
    columns = [exceeded_values(curves[q][key][0]) for q in ("energy_kj", "passing_height_m")
               for key in ("all", "blocks", "fragments")]
    for i, prob in enumerate(DESIGN_PROBABILITIES):
        rows.append(["{:g} %".format(prob)] + [c[i] for c in columns])
    report.table(
        ["exceeded with probability", "energy, all (kJ)", "energy, blocks (kJ)",
         "energy, fragments (kJ)", "height, all (m)", "height, blocks (m)",
         "height, fragments (m)"], rows,
        caption="Energy and passing height reached or exceeded with each probability "
                "(a dash: no such pieces, or fewer than 1 / probability of them)")
    report.figure(_draw_curves(curves, line),
                  "{}: exceedance probability of the energy and of the passing height".format(
                      _line_title(k, line)), size=(10.0, 4.5))


def write_design_report(path, crossings, barriers, rows, title="RockGIS barrier design curves"):
    """Write the HTML design report ``path`` (and its ``<name>_files/`` PNGs, atomically):
    for every line of ``barriers``, its rows of ``rows`` (rockfall.barriers.summary_rows), a
    table of the energy and passing height exceeded with probability 50/20/10/5/1 %, and the
    exceedance curves (all pieces, unbroken blocks, fragments; the barrier's capacity and
    height as vertical lines). ``crossings``: the CROSSING_FIELDS arrays of all runs together
    (with a ``run`` array when there are several; None or empty: nobody crossed). Lines
    nobody reached are said so, without a figure. Returns the image paths written."""
    from .report import HtmlReport

    if _crossing_count(crossings) == 0:
        crossings = _empty_crossings()
    runs = sorted({r["run"] for r in rows if r["run"] != 0}) or [1]
    report = HtmlReport(title)
    n_lines = len(barriers.lines) if barriers is not None else 0
    kinds = [ln.kind for ln in barriers.lines] if n_lines else []
    report.paragraph(
        "{} barrier(s) and {} evaluation line(s); {} run(s); {} crossing(s) in all. Energies "
        "are the kinetic energy at the line before a barrier acts; passing heights the "
        "clearance of the piece above the ground at the line. Exceedance probabilities are "
        "the empirical share of crossings reaching or exceeding a value.".format(
            kinds.count(KIND_BARRIER), n_lines - kinds.count(KIND_BARRIER), len(runs),
            _crossing_count(crossings)))
    if n_lines == 0:
        report.paragraph("There are no lines to report on.")
    for k in range(n_lines):
        line_rows = [r for r in rows if r["line"] == k]
        _line_section(report, k, barriers.lines[k], crossings, line_rows, len(runs))
    return report.write(path)
