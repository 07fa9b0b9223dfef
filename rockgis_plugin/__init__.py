"""The QGIS side of RockGIS: the plugin class and the QGIS/GDAL <-> numpy adapters."""
