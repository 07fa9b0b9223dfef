"""Compatibility helpers: optional Python dependencies and enum spellings across QGIS 3.22..4.x.

numba and scipy are not part of QGIS. The plugin loads without them (nothing imports them at
load time); an algorithm that needs them calls :func:`check_dependencies` first, so the user
gets an install hint instead of a traceback.
"""

import importlib.util

from qgis.core import QgsProcessingException

#: module name -> (Debian/Ubuntu package, pip package)
REQUIREMENTS = {
    "numpy": ("python3-numpy", "numpy"),
    "scipy": ("python3-scipy", "scipy"),
    "numba": ("python3-numba", "numba"),
}


def missing_dependencies(modules=None):
    """Return the names in ``modules`` (default: all of REQUIREMENTS) that cannot be imported.

    Uses ``importlib.util.find_spec``, which locates a module without importing it, so the
    check stays cheap (importing numba takes seconds).
    """
    names = list(REQUIREMENTS) if modules is None else list(modules)
    missing = []
    for name in names:
        try:
            found = importlib.util.find_spec(name) is not None
        except (ImportError, ValueError):
            found = False
        if not found:
            missing.append(name)
    return missing


def dependency_message(missing):
    """A message telling the user how to install the Python packages ``missing``."""
    apt = " ".join(REQUIREMENTS.get(name, ("python3-" + name, name))[0] for name in missing)
    pip = " ".join(REQUIREMENTS.get(name, ("python3-" + name, name))[1] for name in missing)
    return (
        "RockGIS needs the Python package(s) {names}, which are not installed for the Python "
        "that runs QGIS. On Debian/Ubuntu: sudo apt install {apt}. Elsewhere (Windows OSGeo4W "
        "shell, macOS): python3 -m pip install {pip}. Then restart QGIS."
    ).format(names=", ".join(missing), apt=apt, pip=pip)


def check_dependencies(modules=None):
    """Raise QgsProcessingException with an install hint if any of ``modules`` is missing."""
    missing = missing_dependencies(modules)
    if missing:
        raise QgsProcessingException(dependency_message(missing))


def QT_TRANSLATE_NOOP(context, text):  # noqa: N802 (the name Qt's pylupdate looks for)
    """Marks ``text`` for translation in ``context`` where it is written (class attributes,
    tables) and returns it unchanged; it is translated where it is used, with
    ``QCoreApplication.translate(context, text)`` (RockGISAlgorithm.translated). Qt's idiom:
    the translation tools find the literal here."""
    return text


def _enum(*candidates):
    """The first of the dotted names ``candidates`` (under qgis.core) that exists.

    QGIS 3.36 moved many enums to ``Qgis.*``; Qt6 builds (QGIS 4) may drop the old unscoped
    spellings. Trying the names in order keeps one code path for both.
    """
    from qgis import core

    for dotted in candidates:
        obj = core
        try:
            for part in dotted.split("."):
                obj = getattr(obj, part)
        except AttributeError:
            continue
        return obj
    raise AttributeError("none of {} exists in qgis.core".format(", ".join(candidates)))


FLAG_ADVANCED = _enum("QgsProcessingParameterDefinition.Flag.FlagAdvanced",
                      "Qgis.ProcessingParameterFlag.Advanced")
NUMBER_DOUBLE = _enum("QgsProcessingParameterNumber.Type.Double",
                      "Qgis.ProcessingNumberParameterType.Double")
NUMBER_INTEGER = _enum("QgsProcessingParameterNumber.Type.Integer",
                       "Qgis.ProcessingNumberParameterType.Integer")
SOURCE_POINT = _enum("QgsProcessing.SourceType.TypeVectorPoint",
                     "Qgis.ProcessingSourceType.VectorPoint")
SOURCE_POLYGON = _enum("QgsProcessing.SourceType.TypeVectorPolygon",
                       "Qgis.ProcessingSourceType.VectorPolygon")
SOURCE_LINE = _enum("QgsProcessing.SourceType.TypeVectorLine",
                    "Qgis.ProcessingSourceType.VectorLine")
SOURCE_VECTOR = _enum("QgsProcessing.SourceType.TypeVector",
                      "Qgis.ProcessingSourceType.Vector")
FIELD_NUMERIC = _enum("QgsProcessingParameterField.DataType.Numeric",
                      "Qgis.ProcessingFieldParameterDataType.Numeric")
#: Geometry types of the output layers (QgsWkbTypes.Type became Qgis.WkbType in 3.30).
GEOMETRY_POINT_Z = _enum("QgsWkbTypes.Type.PointZ", "Qgis.WkbType.PointZ")
GEOMETRY_LINESTRING_Z = _enum("QgsWkbTypes.Type.LineStringZ", "Qgis.WkbType.LineStringZ")
GEOMETRY_MULTIPOLYGON = _enum("QgsWkbTypes.Type.MultiPolygon", "Qgis.WkbType.MultiPolygon")
GEOMETRY_NONE = _enum("QgsWkbTypes.Type.NoGeometry", "Qgis.WkbType.NoGeometry")
GEOMETRY_POINT = _enum("QgsWkbTypes.Type.Point", "Qgis.WkbType.Point")
#: Geometry kinds of input layers (QgsWkbTypes.GeometryType became Qgis.GeometryType in 3.30).
KIND_POINT = _enum("QgsWkbTypes.GeometryType.PointGeometry", "Qgis.GeometryType.Point")
KIND_LINE = _enum("QgsWkbTypes.GeometryType.LineGeometry", "Qgis.GeometryType.Line")
KIND_POLYGON = _enum("QgsWkbTypes.GeometryType.PolygonGeometry", "Qgis.GeometryType.Polygon")
KIND_NONE = _enum("QgsWkbTypes.GeometryType.NullGeometry", "Qgis.GeometryType.Null")
#: Feature requests without geometry (QgsFeatureRequest.Flag became Qgis.FeatureRequestFlag).
REQUEST_NO_GEOMETRY = _enum("QgsFeatureRequest.Flag.NoGeometry",
                            "Qgis.FeatureRequestFlag.NoGeometry")
#: Distance units (QgsUnitTypes.DistanceUnit became Qgis.DistanceUnit in 3.30).
UNIT_METRES = _enum("QgsUnitTypes.DistanceUnit.DistanceMeters", "Qgis.DistanceUnit.Meters")
UNIT_DEGREES = _enum("QgsUnitTypes.DistanceUnit.DistanceDegrees", "Qgis.DistanceUnit.Degrees")
UNIT_UNKNOWN = _enum("QgsUnitTypes.DistanceUnit.DistanceUnknownUnit",
                     "Qgis.DistanceUnit.Unknown")


#: Field kinds of the outputs -> the names of their Qt type (QMetaType and QVariant agree).
_FIELD_KINDS = {"int": "Int", "int64": "LongLong", "double": "Double", "string": "String"}


def _field_type(kind):
    """The type a QgsField is built with for ``kind`` (a key of _FIELD_KINDS).

    QGIS 3.38 builds fields from ``QMetaType.Type`` and deprecates the ``QVariant.Type``
    constructor (it warns on every call); 3.22-3.36 know only ``QVariant.Type``.
    """
    from qgis.core import Qgis

    name = _FIELD_KINDS[kind]
    if Qgis.QGIS_VERSION_INT >= 33800:
        from qgis.PyQt.QtCore import QMetaType

        return getattr(QMetaType.Type, "QString" if name == "String" else name)
    from qgis.PyQt.QtCore import QVariant

    return getattr(QVariant, name)


def make_field(name, kind):
    """A QgsField ``name`` of ``kind`` ("int", "int64", "double" or "string"), built without
    deprecation warnings on every supported QGIS."""
    from qgis.core import QgsField

    return QgsField(name, _field_type(kind))


def make_fields(spec):
    """QgsFields from ``[(name, kind), ...]`` (kinds as for :func:`make_field`)."""
    from qgis.core import QgsFields

    fields = QgsFields()
    for name, kind in spec:
        fields.append(make_field(name, kind))
    return fields


def is_text_field(field):
    """True for a text (string) field, on every supported QGIS (``QgsField.metaType`` from
    3.38, ``QgsField.type`` as a ``QVariant.Type`` before)."""
    if hasattr(field, "metaType"):
        from qgis.PyQt.QtCore import QMetaType

        return field.metaType() == QMetaType.Type.QString
    from qgis.PyQt.QtCore import QVariant

    return field.type() == QVariant.String
