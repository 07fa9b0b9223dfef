"""The QGIS side of RockGIS: the plugin class and the QGIS/GDAL <-> numpy adapters."""
from .phase_times import mark

# QGIS imports this package first when it loads the plugin (classFactory imports the plugin
# class from it): the moment the plugin's own load time starts, for the process clock that
# ``make bench`` reads (phase_times.MARKS).
mark("plugin load")
