"""The RockGIS plugin class: registers the Processing provider and the menu/toolbar entry."""

from qgis.core import Qgis, QgsApplication
from qgis.PyQt.QtCore import QCoreApplication
from qgis.PyQt.QtGui import QIcon
from qgis.PyQt.QtWidgets import QAction

from ..processing_provider.provider import ICON_PATH, PROVIDER_ID, RockGISProvider
from .compat import missing_dependencies, dependency_message
from .phase_times import mark

#: The algorithm the menu entry and the toolbar button open.
MAIN_ALGORITHM_ID = "{}:simulaterockfall".format(PROVIDER_ID)

MENU_NAME = "&RockGIS"


def tr(text):
    return QCoreApplication.translate("RockGIS", text)


class RockGISPlugin:
    """QGIS plugin object returned by ``classFactory``.

    ``initProcessing`` is what ``qgis_process`` calls (there is no GUI there); QGIS desktop
    calls ``initGui``, which calls ``initProcessing`` too, so the provider is registered in
    both cases, and only once.
    """

    def __init__(self, iface):
        self.iface = iface
        self.provider = None
        self.action = None
        self.warmup = None

    def initProcessing(self):
        if self.provider is None:
            self.provider = RockGISProvider()
            QgsApplication.processingRegistry().addProvider(self.provider)
            mark("provider registered")

    def initGui(self):
        self.initProcessing()
        if self.iface is None:
            return
        self.action = QAction(QIcon(ICON_PATH), tr("Simulate rockfall..."),
                              self.iface.mainWindow())
        self.action.setObjectName("rockgisSimulateRockfall")
        self.action.setToolTip(tr("RockGIS: open the rockfall simulation dialog"))
        self.action.triggered.connect(self.open_main_dialog)
        self.iface.addPluginToMenu(MENU_NAME, self.action)
        self.iface.addToolBarIcon(self.action)
        missing = missing_dependencies()
        if missing:
            # Loading works without numba/scipy; running does not. Say so up front.
            self.iface.messageBar().pushMessage(
                "RockGIS", dependency_message(missing), level=Qgis.Warning, duration=0)
        else:
            self.start_kernel_warmup()

    def start_kernel_warmup(self):
        """Compile the kernels in a separate process if numba's cache is cold (the first run
        on this computer), with a message bar; nothing happens when it is warm."""
        from .kernel_warmup import KernelWarmup

        warmup = KernelWarmup(self.iface.messageBar())
        if warmup.start():
            self.warmup = warmup

    def unload(self):
        if self.warmup is not None:
            self.warmup.cancel()  # kills the process if it still compiles
            self.warmup = None
        if self.action is not None:
            if self.iface is not None:
                self.iface.removePluginMenu(MENU_NAME, self.action)
                self.iface.removeToolBarIcon(self.action)
            self.action.deleteLater()
            self.action = None
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None

    def open_main_dialog(self):
        """Open the Processing dialog of the main algorithm, if it is registered."""
        if QgsApplication.processingRegistry().algorithmById(MAIN_ALGORITHM_ID) is None:
            self.iface.messageBar().pushMessage(
                "RockGIS",
                tr("The algorithm {} is not available in this version of RockGIS.").format(
                    MAIN_ALGORITHM_ID),
                level=Qgis.Warning)
            return
        # Imported here: the processing plugin is loaded by then, and not needed before.
        import processing

        processing.execAlgorithmDialog(MAIN_ALGORITHM_ID, {})
