"""RockGIS: rockfall simulation with fragmentation as a QGIS Processing plugin.

QGIS calls :func:`classFactory` when it loads the plugin. The import of the plugin class is
done inside it, so that importing this package (as the tests and ``qgis_process`` do) stays
cheap and never pulls in numba or the model.
"""


def classFactory(iface):
    """Return the RockGIS plugin instance for the QGIS interface ``iface``."""
    from .rockgis_plugin.plugin import RockGISPlugin

    return RockGISPlugin(iface)
