"""The first line of a styled raster's legend, named.

QGIS puts the band's display name first in the legend of a pseudocolour raster ("Band 1 (Gray)",
or "Band 1: <description> (Gray)" when the band has a description), above the colour ramp.
These helpers replace that line by a name a reader understands, or hide it where the layer's own
name already says what the raster holds. Both work on the layer's node in a layer tree (the
settings are the node's custom properties, saved with the project), so they apply once the
layer is in a project.
"""

from qgis.core import QgsLayerTreeModel, QgsMapLayerLegendUtils


def label_band_line(node, label):
    """Show ``label`` instead of the band line, the first legend entry of the layer tree layer
    ``node``."""
    QgsMapLayerLegendUtils.setLegendNodeUserLabel(node, 0, label)
    _refresh(node)


def hide_band_line(root, node):
    """Leave the band line out of the legend of ``node`` (a layer under the tree ``root``)."""
    model = QgsLayerTreeModel(root)
    count = len(model.layerOriginalLegendNodes(node))
    if count > 1:
        QgsMapLayerLegendUtils.setLegendNodeOrder(node, list(range(1, count)))
        _refresh(node)


def _refresh(node):
    """Have the layer tree models that show ``node`` (the Layers panel) rebuild its legend: a
    layer tree model does not watch these node properties, only the layer's legendChanged."""
    layer = node.layer()
    if layer is not None:
        layer.legendChanged.emit()
