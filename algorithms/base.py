"""Base class of every RockGIS Processing algorithm.

It carries what all algorithms share: translation, instance creation, group handling, help
string and help URL, the provider icon, and :meth:`RockGISAlgorithm.add_parameter`, which makes
setting the help text of a parameter part of adding it.
"""

import os

from qgis.core import QgsProcessingAlgorithm, QgsProcessingException
from qgis.PyQt.QtCore import QCoreApplication
from qgis.PyQt.QtGui import QIcon

from ..rockgis_plugin.compat import FLAG_ADVANCED, QT_TRANSLATE_NOOP

#: Group id -> display name. Group ids are API (the toolbox and models refer to them).
GROUPS = {
    "simulation": QT_TRANSLATE_NOOP("RockGIS", "Simulation"),
    "analysis": QT_TRANSLATE_NOOP("RockGIS", "Analysis"),
    "calibration": QT_TRANSLATE_NOOP("RockGIS", "Calibration"),
}

#: What a cancelled run says; it is raised as an error, so that qgis_process exits non-zero and
#: a model stops, instead of a cancelled run passing for a finished one with no outputs.
CANCELLED = "Cancelled by the user: nothing was written."

#: No help URL: the project has no public documentation page yet (the one once given did not
#: exist), and the dialog's help panel shows the whole help of every algorithm and parameter.
HELP_BASE_URL = ""

_ICON_PATH = os.path.join(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "resources", "icons",
    "rockgis.svg")


class RockGISAlgorithm(QgsProcessingAlgorithm):
    """Common behaviour of the RockGIS algorithms; subclasses set the class attributes."""

    ALG_ID = ""     # lowercase id without provider prefix, e.g. "simulaterockfall"
    # ALG_NAME, GROUP and HELP are marked QT_TRANSLATE_NOOP("RockGIS", ...) in the subclasses
    ALG_NAME = ""   # display name
    GROUP = ""      # display group name
    GROUP_ID = ""   # lowercase group id, a key of GROUPS
    HELP = ""       # short help (HTML or plain text) shown in the dialog's help panel

    def tr(self, text):
        """Translate the literal ``text`` in the RockGIS context (only ever called with a
        string literal, so that the translation tools find it; a test checks)."""
        return QCoreApplication.translate("RockGIS", text)

    @staticmethod
    def translated(text):
        """Translate ``text``, a string marked QT_TRANSLATE_NOOP("RockGIS", ...) where it was
        written (class attributes, tables of titles)."""
        return QCoreApplication.translate("RockGIS", text)

    def createInstance(self):
        return type(self)()

    def name(self):
        return self.ALG_ID

    def displayName(self):
        return self.translated(self.ALG_NAME)

    def group(self):
        # The display name follows from the group id when a subclass sets only GROUP_ID.
        return self.translated(self.GROUP or GROUPS.get(self.GROUP_ID, ""))

    def groupId(self):
        return self.GROUP_ID

    def shortHelpString(self):
        return self.translated(self.HELP)

    def helpUrl(self):
        """The algorithm's page under HELP_BASE_URL, or "" (QGIS then offers no Help button
        that would open a page that does not exist)."""
        return "{}#{}".format(HELP_BASE_URL, self.ALG_ID) if HELP_BASE_URL else ""

    def icon(self):
        return QIcon(_ICON_PATH)

    @staticmethod
    def cancelled(message=CANCELLED):
        """The exception to raise when the user cancels: ``raise self.cancelled()``.

        A cancelled run removes what it had written; raising (rather than returning no
        results) makes it fail visibly: qgis_process exits with status 1, a graphical model
        stops, and the desktop's log says the run was cancelled.
        """
        return QgsProcessingException(message)

    def add_parameter(self, param, help_text, advanced=False):
        """Set the help text (and the Advanced flag) of ``param``, then add it. ``help_text``
        is translated already: ``self.tr("...")`` at the call.

        Returns the result of ``addParameter`` (False if a parameter of that name exists).
        """
        param.setHelp(help_text)
        if advanced:
            param.setFlags(param.flags() | FLAG_ADVANCED)
        return self.addParameter(param)
