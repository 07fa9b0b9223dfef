"""Small inputs for the rockgis:simulaterockfall tests, written with GDAL/OGR into a folder.

The site: a 200 m (x) x 120 m (y) slope with 2 m cells in EPSG:25831, falling to the south:
steep (about 67 deg) at the northern edge, flattening exponentially (scale 30 m) to about 5 deg,
with a wavy relief of about 2 m, so that blocks released near the top spread and stop inside
the DEM. Loaded by path from the test modules
(tests/ is not a package).
"""

import os

import numpy as np
from osgeo import gdal, ogr, osr

EPSG = 25831
X0, Y0 = 374000.0, 4690120.0      # north-west corner
CELL = 2.0
COLS, ROWS = 100, 60              # 200 m x 120 m

#: Release points: (x, y) near the top of the slope, inside the DEM.
RELEASES = [(X0 + 90.0, Y0 - 9.0), (X0 + 100.0, Y0 - 9.0), (X0 + 110.0, Y0 - 11.0)]


def srs(epsg=EPSG):
    ref = osr.SpatialReference()
    ref.ImportFromEPSG(epsg)
    ref.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    return ref


def dem_array():
    """Heights (m) on the grid, row 0 in the north."""
    s = (np.arange(ROWS) + 0.5)[:, None] * CELL        # distance from the north edge
    x = (np.arange(COLS) + 0.5)[None, :] * CELL
    z = 200.0 - 70.0 * (1.0 - np.exp(-s / 30.0)) - 0.08 * s
    z = (z + 1.2 * np.sin(x / 7.0 + s / 11.0) + 0.8 * np.cos(x / 5.0 - s / 6.0)
         + 0.001 * (x - 100.0) ** 2)
    return z.astype(np.float32)


def write_raster(path, array, geotransform=None, epsg=EPSG, nodata=None,
                 dtype=gdal.GDT_Float32, wkt=None):
    rows, cols = array.shape
    ds = gdal.GetDriverByName("GTiff").Create(str(path), cols, rows, 1, dtype)
    ds.SetGeoTransform(geotransform or (X0, CELL, 0.0, Y0, 0.0, -CELL))
    if wkt is not None:
        ds.SetProjection(wkt)
    elif epsg is not None:
        ds.SetProjection(srs(epsg).ExportToWkt())
    band = ds.GetRasterBand(1)
    if nodata is not None:
        band.SetNoDataValue(nodata)
    band.WriteArray(array)
    ds = None
    return str(path)


def write_dem(folder, name="dem.tif", **kwargs):
    return write_raster(os.path.join(str(folder), name), dem_array(), **kwargs)


def write_coverage(folder, name="coverage.tif", classes=(3, 2), epsg=EPSG):
    """Coverage on another grid (5 m cells, shifted, not covering the DEM's southern 10 m):
    the first class on the steep part, the second below."""
    cell = 5.0
    cols, rows = 42, 22
    arr = np.full((rows, cols), classes[1], dtype=np.uint8)
    arr[:8, :] = classes[0]
    return write_raster(os.path.join(str(folder), name), arr,
                        geotransform=(X0 - 5.0, cell, 0.0, Y0 + 5.0, 0.0, -cell), epsg=epsg,
                        dtype=gdal.GDT_Byte)


def write_points(folder, name="releases.gpkg", points=None, fields=None, epsg=EPSG,
                 geometry_type=ogr.wkbPoint, geometries=None):
    """A GeoPackage point layer. ``fields``: {name: (ogr type, [value per feature])};
    ``geometries``: WKT per feature (None = no geometry), overriding ``points``."""
    path = os.path.join(str(folder), name)
    if os.path.exists(path):
        os.remove(path)
    drv = ogr.GetDriverByName("GPKG")
    ds = drv.CreateDataSource(path)
    layer = ds.CreateLayer(os.path.splitext(name)[0], srs(epsg) if epsg else None,
                           geometry_type)
    fields = fields or {}
    for fname, (ftype, _values) in fields.items():
        layer.CreateField(ogr.FieldDefn(fname, ftype))
    if geometries is None:
        geometries = ["POINT ({} {})".format(x, y) for x, y in (points or RELEASES)]
    for k, wkt in enumerate(geometries):
        feature = ogr.Feature(layer.GetLayerDefn())
        if wkt is not None:
            feature.SetGeometry(ogr.CreateGeometryFromWkt(wkt))
        for fname, (_ftype, values) in fields.items():
            if values[k] is not None:
                feature.SetField(fname, values[k])
        layer.CreateFeature(feature)
    ds = None
    return path


def write_table(folder, name, field, values, ftype=ogr.OFTReal):
    """A GeoPackage attribute table (no geometry) with one field."""
    path = os.path.join(str(folder), name)
    if os.path.exists(path):
        os.remove(path)
    ds = ogr.GetDriverByName("GPKG").CreateDataSource(path)
    layer = ds.CreateLayer(os.path.splitext(name)[0], None, ogr.wkbNone)
    layer.CreateField(ogr.FieldDefn(field, ftype))
    for v in values:
        feature = ogr.Feature(layer.GetLayerDefn())
        if v is not None:
            feature.SetField(field, v)
        layer.CreateFeature(feature)
    ds = None
    return path


def outputs(folder, prefix="out"):
    """Output paths of every destination of the algorithm in ``folder``."""
    folder = str(folder)
    return {
        "STOP_POINTS": os.path.join(folder, prefix + "_stops.gpkg"),
        "PASSAGE_FREQUENCY": os.path.join(folder, prefix + "_passage.tif"),
        "DENSITY_POLYGONS": os.path.join(folder, prefix + "_density.gpkg"),
        "KINETIC_ENERGY": os.path.join(folder, prefix + "_energy.tif"),
        "PASSING_HEIGHT": os.path.join(folder, prefix + "_height.tif"),
        "REACH_PROBABILITY": os.path.join(folder, prefix + "_reach.tif"),
    }


def sim_params(folder, n_blocks=2, **extra):
    """simulaterockfall parameters on the test DEM and release points, without fragmentation,
    every output into ``folder``; ``extra`` overrides or adds parameters."""
    params = {"DEM": write_dem(folder), "SOURCES": write_points(folder),
              "N_BLOCKS": n_blocks, "FRAGMENTATION": False}
    params.update(outputs(folder))
    params.update(extra)
    return params


def read_features(path):
    """[(fid, geometry WKT, {field: value})] of the first layer of a vector file."""
    ds = ogr.Open(str(path))
    layer = ds.GetLayer(0)
    defn = layer.GetLayerDefn()
    names = [defn.GetFieldDefn(i).GetName() for i in range(defn.GetFieldCount())]
    rows = []
    for feature in layer:
        geom = feature.GetGeometryRef()
        rows.append((feature.GetFID(), geom.ExportToIsoWkt() if geom else None,
                     {n: feature.GetField(n) for n in names}))
    return names, rows


def read_bands(path):
    """(arrays, band descriptions, geotransform) of a raster."""
    ds = gdal.Open(str(path))
    arrays = [ds.GetRasterBand(i + 1).ReadAsArray() for i in range(ds.RasterCount)]
    names = [ds.GetRasterBand(i + 1).GetDescription() for i in range(ds.RasterCount)]
    return arrays, names, ds.GetGeoTransform()
