"""Output destinations of the algorithms: checked before any work, removed after a cancel.

:func:`check_destinations` is called at the start of processAlgorithm, so that an output path
that cannot be written (a folder that is a file, a folder without write permission, a
read-only file system, ``/proc``) is refused with a message naming the output before the
simulation or analysis runs, and before any other output is created. The check creates and
removes a hidden probe file in the destination folder: permissions alone do not tell (root may
write anywhere the file system allows, and some file systems refuse everyone). A raster
destination is also refused if its format cannot hold the raster (an unknown extension, three
bands as .asc).

:func:`remove_outputs` deletes what a cancelled run had already written, so that a cancelled
run leaves no output at all (outputs are written whole or not at all), side files included.
"""

import math
import numbers
import os
import re
import tempfile

from osgeo import gdal
from qgis.core import QgsProcessing, QgsProcessingException, QgsProcessingOutputLayerDefinition

#: Destinations that are not plain files (provider URIs, memory layers) are not probed.
_URI_PREFIX = re.compile(r"^[A-Za-z][A-Za-z0-9_+-]+:(?![\\/])")


def file_path(destination):
    """The file path of a destination string, or None for memory layers and provider URIs.

    ``/path/out.gpkg|layername=stops`` gives ``/path/out.gpkg``.
    """
    if not destination:
        return None
    text = str(destination)
    if _URI_PREFIX.match(text):
        return None
    return text.split("|", 1)[0]


def check_destination(destination, key, creates_folders=False):
    """Raise QgsProcessingException naming ``key`` unless a file can be created at
    ``destination``. ``creates_folders``: the writer creates missing folders itself (raster
    and report writers do; vector sinks do not)."""
    path = file_path(destination)
    if path is None:
        return
    path = os.path.abspath(path)
    hint = "choose another output path for {}".format(key)
    if os.path.isdir(path):
        raise QgsProcessingException("{}: '{}' is a folder, not a file name; {}.".format(
            key, path, hint))
    folder = os.path.dirname(path)
    existing = folder
    while not os.path.exists(existing):
        parent = os.path.dirname(existing)
        if parent == existing:
            break
        existing = parent
    if not os.path.isdir(existing):
        raise QgsProcessingException(
            "{}: cannot write '{}': '{}' is a file, not a folder; {}.".format(
                key, path, existing, hint))
    if existing != folder and not creates_folders:
        raise QgsProcessingException(
            "{}: cannot write '{}': the folder '{}' does not exist; create it or {}.".format(
                key, path, folder, hint))
    try:
        handle, probe = tempfile.mkstemp(prefix=".rockgis-write-test-", dir=existing)
    except OSError as exc:
        raise QgsProcessingException(
            "{}: cannot write '{}': the folder '{}' is not writable ({}); {}.".format(
                key, path, existing, exc.strerror or exc, hint)) from exc
    os.close(handle)
    os.remove(probe)


def given_destination(parameters, key, context):
    """The destination as the user gave it, without resolving it.

    parameterAsOutputLayer must not be called for the check: for a temporary output it
    makes up a new file name each time and registers it for loading, so the dialog would
    wait for layers that are never written."""
    value = parameters.get(key)
    if isinstance(value, QgsProcessingOutputLayerDefinition):
        value = value.sink.valueAsString(context.expressionContext(), "")[0]
    if value is None:
        return None
    text = str(value)
    if not text or text == QgsProcessing.TEMPORARY_OUTPUT or text.startswith("memory:"):
        return None  # a temporary output: Processing's own temporary folder
    return text


def check_destinations(alg, parameters, context, keys, file_keys=(), rasters=None):
    """check_destination for the sink / raster destination parameters ``keys`` and the file
    destination parameters ``file_keys`` of ``alg`` that are set to a file.

    Raster destinations are also checked for their format (raster_io.check_raster_format): an
    extension no GDAL driver writes, or a format that cannot hold the output, is refused.
    ``rasters`` maps a raster destination key to (band count, GDAL data type, nodata) of what
    will be written there; keys not in it are taken as one band of 32-bit reals."""
    rasters = rasters or {}
    for key in keys:
        destination = given_destination(parameters, key, context)
        if destination is None:
            continue
        definition = alg.parameterDefinition(key)
        is_raster = definition is not None and definition.type() == "rasterDestination"
        check_destination(destination, key, is_raster)
        path = file_path(destination)
        if is_raster and path is not None:
            from .raster_io import check_raster_format
            n_bands, dtype, nodata = rasters.get(key, (1, gdal.GDT_Float32, None))
            check_raster_format(path, key, n_bands, dtype, nodata)
    for key in file_keys:
        destination = given_destination(parameters, key, context)
        if destination is not None:
            check_destination(destination, key, True)


def missing_as_null(values):
    """Attribute values for a feature sink with NaN (a missing value: no fit, no stopped
    block in a group) as None, that is NULL: an empty cell in a CSV (OGR would write "nan"),
    NULL in a GeoPackage."""
    return [None if isinstance(v, numbers.Real) and not isinstance(v, numbers.Integral)
            and math.isnan(v) else v for v in values]


def remove_outputs(destinations, context=None):
    """Delete the outputs of a cancelled run: files (with GeoPackage / SQLite side files)
    and temporary layers. Entries that are gone already are skipped."""
    for dest in destinations:
        if not dest:
            continue
        if context is not None:
            store = context.temporaryLayerStore()
            if store.mapLayer(dest) is not None:
                store.removeMapLayer(dest)
            loads = context.layersToLoadOnCompletion()
            if dest in loads:
                del loads[dest]
                context.setLayersToLoadOnCompletion(loads)
        path = file_path(dest)
        if path is None:
            continue
        names = [path, path + "-wal", path + "-shm", path + "-journal", path + ".aux.xml"]
        names += _side_files(path)
        for name in names:
            if os.path.isfile(name):
                os.remove(name)


def _side_files(path):
    """The files GDAL counts as part of the dataset ``path`` (a .prj, .sgrd, .hdr, the .dbf
    of a shapefile), or [] if GDAL cannot open it."""
    if not os.path.isfile(path):
        return []
    # A file GDAL cannot open is no error here, whether GDAL raises (exceptions on) or
    # returns None; the process-wide exception setting is left alone (switching it inside a
    # caller's gdal.ExceptionMgr context raises in GDAL >= 3.6).
    gdal.PushErrorHandler("CPLQuietErrorHandler")
    try:
        ds = gdal.OpenEx(path, gdal.OF_RASTER | gdal.OF_VECTOR)
    except RuntimeError:
        ds = None
    finally:
        gdal.PopErrorHandler()
    files = list(ds.GetFileList() or []) if ds is not None else []
    ds = None
    return files
