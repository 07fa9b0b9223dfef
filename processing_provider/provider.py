"""The Processing provider ``rockgis``: it lists the RockGIS algorithms."""

import os

from qgis.core import QgsProcessingProvider
from qgis.PyQt.QtGui import QIcon

from ..algorithms import ALGORITHMS

PROVIDER_ID = "rockgis"

ICON_PATH = os.path.join(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "resources", "icons",
    "rockgis.svg")


class RockGISProvider(QgsProcessingProvider):
    """Provider of the RockGIS algorithms (id ``rockgis``)."""

    def id(self):
        return PROVIDER_ID

    def name(self):
        return "RockGIS"

    def longName(self):
        return "RockGIS - rockfall simulation with fragmentation"

    def icon(self):
        return QIcon(ICON_PATH)

    def svgIconPath(self):
        return ICON_PATH

    def loadAlgorithms(self):
        for alg_class in ALGORITHMS:
            self.addAlgorithm(alg_class())
