"""GDAL windowed reads and tiled writes for distributed runs (no QGIS: this module also runs
on Dask workers, shipped there with the model code by ``rockfall.distributed``).

``GdalWindowReader`` is the reader a distributed task uses to read only its window of a
large DEM (and of a coverage raster on the same grid) from a file every worker can open;
``GdalTileWriter`` writes the merged rasters tile by tile into GeoTIFFs, for grids that do
not fit in memory. Only the standard library, numpy and GDAL are imported here.
"""
import os

import numpy as np
from osgeo import gdal


#: The most GDAL may cache per worker process once a reader opens its files (bytes).
CACHE_BYTES = 256 * 1024 * 1024


class GdalWindowReader:
    """Windows of a DEM file (band ``band``) and optionally of a coverage class raster on
    exactly the DEM's grid (same size and geotransform; resample it first otherwise).

    The paths must be readable by every worker (a shared file system or object store path
    GDAL understands, such as /vsis3/...). Datasets are opened lazily on the worker; the
    reader pickles as its paths only.
    """

    REQUIRES = ("osgeo.gdal",)

    def __init__(self, dem_path, coverage_path=None, band=1, coverage_band=1):
        self.dem_path = str(dem_path)
        self.coverage_path = None if coverage_path is None else str(coverage_path)
        self.band = int(band)
        self.coverage_band = int(coverage_band)
        self._ds = None
        self._cov = None

    def remote_kwargs(self):
        return {"dem_path": self.dem_path, "coverage_path": self.coverage_path,
                "band": self.band, "coverage_band": self.coverage_band}

    def __getstate__(self):
        return self.remote_kwargs()

    def __setstate__(self, state):
        self.__init__(**state)

    def _open(self):
        if self._ds is None:
            # a worker reads windows once each: GDAL's block cache (5 % of the RAM by default,
            # per process) would only hold blocks no task reads again
            if gdal.GetCacheMax() > CACHE_BYTES:
                gdal.SetCacheMax(CACHE_BYTES)
            ds = gdal.Open(self.dem_path)
            if ds is None:
                raise ValueError(f"DEM {self.dem_path}: cannot be opened by GDAL")
            x0, cw, rx, y0, ry, ch = ds.GetGeoTransform()
            if rx != 0 or ry != 0 or ch >= 0:
                raise ValueError(f"DEM {self.dem_path}: not a north-up grid; warp it first "
                                 "(e.g. gdalwarp)")
            self._ds = ds
            if self.coverage_path is not None:
                cov = gdal.Open(self.coverage_path)
                if cov is None:
                    raise ValueError(f"coverage {self.coverage_path}: cannot be opened by GDAL")
                same = (cov.RasterXSize == ds.RasterXSize and cov.RasterYSize == ds.RasterYSize
                        and np.allclose(cov.GetGeoTransform(), ds.GetGeoTransform()))
                if not same:
                    raise ValueError(f"coverage {self.coverage_path}: not on the DEM's grid "
                                     "(size and geotransform); resample it onto the DEM first")
                self._cov = cov
        return self._ds

    def grid(self):
        """(rows, cols, x_min, y_max, cell_w, cell_h) of the DEM."""
        ds = self._open()
        x0, cw, _rx, y0, _ry, ch = ds.GetGeoTransform()
        return ds.RasterYSize, ds.RasterXSize, float(x0), float(y0), float(cw), float(-ch)

    def read(self, row0, col0, rows, cols):
        """(dem float64, nodata mask, coverage codes or None, coverage valid mask or None)
        of the window; only the window is read from the file. A window cannot tell a hole
        in the DEM from its outline, so every nodata cell here ends a piece as `left_dem`
        (rockfall.terrain.nodata_codes needs the whole grid; ArrayReader has it)."""
        ds = self._open()
        band = ds.GetRasterBand(self.band)
        dem = band.ReadAsArray(int(col0), int(row0), int(cols), int(rows)).astype(np.float64)
        nodata = ~np.isfinite(dem)
        value = band.GetNoDataValue()
        if value is not None:
            nodata |= dem == value
        if self._cov is None:
            return dem, nodata, None, None
        cband = self._cov.GetRasterBand(self.coverage_band)
        cov = cband.ReadAsArray(int(col0), int(row0), int(cols), int(rows))
        cvalue = cband.GetNoDataValue()
        valid = np.ones(cov.shape, bool) if cvalue is None else cov != cvalue
        return dem, nodata, cov.astype(np.int64), valid


class GdalTileWriter:
    """tile_writer for rockfall.distributed.simulate_distributed: one tiled GeoTIFF per raster
    (``<folder>/<name>.tif``, e.g. passage.tif, energy_p95.tif) on the DEM's grid, filled
    tile by tile as the run finishes them, so the whole grid never sits in memory."""

    NAMES = ("passage", "reach_probability", "energy_max", "energy_mean", "energy_p95",
             "height_max", "height_mean", "height_p95")

    def __init__(self, folder, like_path, names=NAMES):
        self.folder = str(folder)
        self.like_path = str(like_path)
        self.names = tuple(names)
        self._ds = {}

    def _dataset(self, name):
        if name not in self._ds:
            like = gdal.Open(self.like_path)
            os.makedirs(self.folder, exist_ok=True)
            kind = gdal.GDT_Int32 if name == "passage" else gdal.GDT_Float32
            ds = gdal.GetDriverByName("GTiff").Create(
                os.path.join(self.folder, name + ".tif"), like.RasterXSize, like.RasterYSize,
                1, kind, ["TILED=YES", "COMPRESS=DEFLATE", "BIGTIFF=IF_SAFER"])
            ds.SetGeoTransform(like.GetGeoTransform())
            ds.SetProjection(like.GetProjection())
            self._ds[name] = ds
        return self._ds[name]

    def __call__(self, row0, col0, rasters):
        for name in self.names:
            self._dataset(name).GetRasterBand(1).WriteArray(rasters[name], int(col0), int(row0))

    def close(self):
        """Flush and close the files (call once the run has finished)."""
        for ds in self._ds.values():
            ds.FlushCache()
        self._ds = {}
