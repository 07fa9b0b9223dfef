"""Runs INSIDE QGIS desktop (``qgis --code tests/desktop_session.py``) and uses RockGIS as a user
does: the plugin as QGIS loaded it from the profile, its menu and toolbar button, the
Processing dialog, a run on a site, the layers it adds, the Processing toolbox, unloading.

It asserts nothing itself: it records what it saw in ``<ROCKGIS_DESKTOP_OUT>/session.json``
and saves screenshots there; ``tests/test_desktop.py`` starts QGIS and judges the record. The
script is driven by a timer (QGIS runs its event loop only after this file has run), one step
of a generator per tick, so the dialogs, the canvas and the Processing task live in QGIS's
own event loop, as they do for a user.

Environment (set by the test):
    ROCKGIS_DESKTOP_OUT      folder for session.json and the screenshots
    ROCKGIS_DESKTOP_SITE     folder of the site: dem.tif, coverage.tif, coverage_table.csv,
                             release_points.gpkg
    ROCKGIS_DESKTOP_PARAMS   JSON object of extra dialog parameters (for example N_BLOCKS)
    ROCKGIS_DESKTOP_TIMEOUT  seconds the algorithm run may take before the session gives up
"""

import json
import os
import sys
import time
import traceback
import xml.etree.ElementTree as ElementTree

import qgis.utils
from qgis.core import (
    QgsApplication,
    QgsBilinearRasterResampler,
    QgsHillshadeRenderer,
    QgsMapLayer,
    QgsProject,
    QgsRasterLayer,
    QgsRectangle,
    QgsVectorLayer,
)
from qgis.gui import QgsProcessingAlgorithmDialogBase
from qgis.PyQt.QtCore import QSize, Qt, QTimer
from qgis.PyQt.QtGui import QIcon
from qgis.PyQt.QtWidgets import (
    QApplication,
    QDialogButtonBox,
    QDockWidget,
    QProgressBar,
    QTabWidget,
    QTextBrowser,
    QTextEdit,
    QWidget,
)

PLUGIN = "rockgis"
MAIN_ALG = "rockgis:simulaterockfall"
MENU_TITLE = "&RockGIS"
OUT_DIR = os.environ["ROCKGIS_DESKTOP_OUT"]
SITE = os.environ["ROCKGIS_DESKTOP_SITE"]
EXTRA_PARAMS = json.loads(os.environ.get("ROCKGIS_DESKTOP_PARAMS") or "{}")
RUN_TIMEOUT_S = float(os.environ.get("ROCKGIS_DESKTOP_TIMEOUT") or 150)

#: Output parameter -> QML file the algorithm applies to it.
OUTPUT_STYLES = {
    "STOP_POINTS": "stop_points.qml",
    "PASSAGE_FREQUENCY": "passage_frequency.qml",
    "DENSITY_POLYGONS": "density_polygons.qml",
    "KINETIC_ENERGY": "kinetic_energy.qml",
    "PASSING_HEIGHT": "passing_height.qml",
    "REACH_PROBABILITY": "reach_probability.qml",
}

#: Outputs left visible in the result screenshot (the rest stay loaded, hidden).
SHOWN_IN_RESULT = ("STOP_POINTS", "DENSITY_POLYGONS", "KINETIC_ENERGY")

record = {"steps": [], "errors": []}


def save():
    with open(os.path.join(OUT_DIR, "session.json.part"), "w", encoding="utf-8") as f:
        json.dump(record, f, indent=1, sort_keys=True, default=str)
    os.replace(os.path.join(OUT_DIR, "session.json.part"),
               os.path.join(OUT_DIR, "session.json"))


def shot(widget, name):
    path = os.path.join(OUT_DIR, name)
    # PNG quality 0 is zlib's strongest compression (lossless): small images for the README.
    ok = widget.grab().save(path, "PNG", 0)
    record.setdefault("screenshots", {})[name] = path if ok else None


def main_window():
    return qgis.utils.iface.mainWindow()


def rockgis_menu():
    """The Plugins > RockGIS submenu, or None."""
    for action in qgis.utils.iface.pluginMenu().actions():
        if action.menu() is not None and action.text() == MENU_TITLE:
            return action.menu()
    return None


def log_tabs():
    """{tab title: text} of the Log Messages panel (holds what was logged since start-up), or
    None if there is no such panel."""
    # By object name: findChild by the Python class does not find QGIS's own viewer.
    viewer = main_window().findChild(QWidget, "QgsMessageLogViewer")
    tabs = viewer.findChild(QTabWidget, "tabWidget") if viewer is not None else None
    if tabs is None:
        return None
    out = {}
    for i in range(tabs.count()):
        widget = tabs.widget(i)
        text = widget.toPlainText() if hasattr(widget, "toPlainText") else ""
        out[tabs.tabText(i)] = text
    return out


def toolbox_rockgis():
    """What the Processing toolbox shows under RockGIS: icon, groups, algorithm ids."""
    dock = main_window().findChild(QDockWidget, "ProcessingToolbox")
    if dock is None:
        return {"found": False}
    tree = dock.algorithmTree
    model = tree.model()
    info = {"found": True, "providers": []}
    for row in range(model.rowCount()):
        index = model.index(row, 0)
        title = model.data(index, Qt.DisplayRole)
        info["providers"].append(title)
        if title != "RockGIS":
            continue
        icon = model.data(index, Qt.DecorationRole)
        reference = QIcon(os.path.join(os.path.dirname(sys.modules[PLUGIN].__file__),
                                       "resources", "icons", "rockgis.svg"))
        info["icon_null"] = icon is None or icon.isNull()
        info["icon_is_provider_icon"] = (
            not info["icon_null"]
            and icon.pixmap(QSize(32, 32)).toImage() == reference.pixmap(
                QSize(32, 32)).toImage())
        info["groups"] = {}
        for g in range(model.rowCount(index)):
            group_index = model.index(g, 0, index)
            algs = []
            for a in range(model.rowCount(group_index)):
                alg = tree.algorithmForIndex(model.index(a, 0, group_index))
                if alg is not None:
                    algs.append(alg.id())
            info["groups"][model.data(group_index, Qt.DisplayRole)] = algs
        dock.show()
        dock.raise_()
        tree.setExpanded(index, True)
        for g in range(model.rowCount(index)):
            tree.setExpanded(model.index(g, 0, index), True)
    return info, dock


def qml_signature(qml_name):
    """Renderer type and the settings that tell this style from QGIS's default one."""
    root = ElementTree.parse(os.path.join(os.path.dirname(sys.modules[PLUGIN].__file__),
                                          "resources", "styles", qml_name)).getroot()
    vector = root.find(".//renderer-v2")
    if vector is not None:
        return {"type": vector.get("type"), "attr": vector.get("attr")}
    raster = root.find(".//rasterrenderer")
    return {"type": raster.get("type"), "opacity": float(raster.get("opacity")),
            "min": float(raster.get("classificationMin")),
            "max": float(raster.get("classificationMax"))}


def layer_signature(layer):
    if layer.type() == QgsMapLayer.VectorLayer:
        renderer = layer.renderer()
        attr = renderer.classAttribute() if hasattr(renderer, "classAttribute") else None
        return {"type": renderer.type(), "attr": attr, "features": layer.featureCount(),
                "fields": layer.fields().names()}
    renderer = layer.renderer()
    sig = {"type": renderer.type(), "opacity": round(renderer.opacity(), 6),
           "bands": layer.bandCount()}
    # the legend as the Layers panel shows it (text lines; the colour ramp has none)
    view = qgis.utils.iface.layerTreeView()
    node = QgsProject.instance().layerTreeRoot().findLayer(layer.id())
    if view is not None and node is not None:
        sig["legend"] = [str(n.data(Qt.DisplayRole)) for n in
                         view.layerTreeModel().layerLegendNodes(node)
                         if n.data(Qt.DisplayRole)]
    if hasattr(renderer, "classificationMin"):
        sig["min"] = renderer.classificationMin()
        sig["max"] = renderer.classificationMax()
    return sig


def plugin_state():
    plugin = qgis.utils.plugins.get(PLUGIN)
    action = getattr(plugin, "action", None)
    menu = rockgis_menu()
    toolbar = qgis.utils.iface.pluginToolBar()
    registry = QgsApplication.processingRegistry()
    return {
        "in_plugins": plugin is not None,
        "active": PLUGIN in qgis.utils.active_plugins,
        "menu_actions": [a.text() for a in menu.actions()] if menu is not None else None,
        "toolbar_actions": [a.objectName() for a in toolbar.actions()],
        "action_in_toolbar": action is not None and action in toolbar.actions(),
        "provider": registry.providerById(PLUGIN) is not None,
        "main_algorithm": registry.algorithmById(MAIN_ALG) is not None,
    }


def find_dialog():
    for widget in QApplication.topLevelWidgets():
        if isinstance(widget, QgsProcessingAlgorithmDialogBase) and widget.isVisible():
            return widget
    return None


def load_site():
    """The site's layers, added to the project as a user would before opening the dialog."""
    project = QgsProject.instance()
    dem = QgsRasterLayer(os.path.join(SITE, "dem.tif"), "DEM")
    dem.setRenderer(QgsHillshadeRenderer(dem.dataProvider(), 1, 315.0, 45.0))
    # Smooth shading when zoomed in past the 1 m cells.
    dem.resampleFilter().setZoomedInResampler(QgsBilinearRasterResampler())
    dem.resampleFilter().setZoomedOutResampler(QgsBilinearRasterResampler())
    dem.renderer().setOpacity(0.6)  # a quiet background for the results
    coverage = QgsRasterLayer(os.path.join(SITE, "coverage.tif"), "Ground cover")
    sources = QgsVectorLayer(os.path.join(SITE, "release_points.gpkg"), "Release points", "ogr")
    layers = (dem, coverage, sources)
    record["site_layers_valid"] = [layer.isValid() for layer in layers]
    for layer in layers:
        project.addMapLayer(layer)
    project.layerTreeRoot().findLayer(coverage.id()).setItemVisibilityChecked(False)
    return dem, coverage, sources


def session():
    """The user's session, one step per yield; a yielded callable is waited for."""
    iface = qgis.utils.iface
    window = main_window()
    # A laptop-sized window (the screen is larger, so dialogs fit): a README-sized screenshot.
    window.setGeometry(0, 0, 1280, 800)
    browser = window.findChild(QDockWidget, "Browser")
    if browser is not None:
        browser.hide()
    start = time.monotonic()
    yield lambda: window.isVisible() and time.monotonic() - start > 2.0

    # ---- the plugin as QGIS loaded it at start-up ---------------------------------------
    plugin = qgis.utils.plugins.get(PLUGIN)
    module = sys.modules.get(PLUGIN)
    record["startup"] = plugin_state()
    record["startup"].update({
        "plugin_class": type(plugin).__name__ if plugin is not None else None,
        "module_file": getattr(module, "__file__", None),
        "log_tabs": log_tabs(),
        "provider_algorithms": sorted(
            alg.id() for alg in QgsApplication.processingRegistry().providerById(
                PLUGIN).algorithms()) if record["startup"]["provider"] else [],
    })
    # the kernel warm-up the plugin started at load (only on a cold numba cache)
    warmup = getattr(plugin, "warmup", None)
    record["startup"]["kernel_warmup"] = {
        "started": warmup is not None,
        "running": warmup is not None and warmup.is_running(),
        "bar_items": [item.text() for item in iface.messageBar().items()],
    }
    record["steps"].append("startup")
    save()

    # ---- Processing toolbox -------------------------------------------------------------
    info = toolbox_rockgis()
    if isinstance(info, tuple):
        info, dock = info
        yield None
        shot(dock, "toolbox.png")
    record["toolbox"] = info
    record["steps"].append("toolbox")
    save()

    # ---- the site, then the toolbar button ------------------------------------------------
    dem, coverage, sources = load_site()
    iface.mapCanvas().setExtent(dem.extent())
    action = plugin.action
    button = iface.pluginToolBar().widgetForAction(action)
    record["toolbar_button"] = {"exists": button is not None,
                                "visible": button is not None and button.isVisible(),
                                "tooltip": action.toolTip()}
    # A queued click: the dialog is modal (exec_), so it must not block this step.
    QTimer.singleShot(0, button.click)
    opened = time.monotonic()
    yield lambda: find_dialog() is not None or time.monotonic() - opened > 30
    dialog = find_dialog()
    record["steps"].append("dialog")
    if dialog is None:
        record["errors"].append("the toolbar button opened no Processing dialog")
        return
    alg = dialog.algorithm()
    panel = dialog.mainWidget()
    wrappers = getattr(panel, "wrappers", {})
    widgets = {}
    for param in alg.parameterDefinitions():
        wrapper = wrappers.get(param.name())
        widget = None
        if wrapper is not None:
            widget = (wrapper.wrappedWidget() if hasattr(wrapper, "wrappedWidget")
                      else getattr(wrapper, "widget", None))
        widgets[param.name()] = {
            "widget": type(widget).__name__ if widget is not None else None,
            "hidden_flag": bool(param.flags() & param.FlagHidden),
            "help": param.help(),
        }
    browsers = {b.objectName(): b.toPlainText() for b in dialog.findChildren(QTextBrowser)}
    record["dialog"] = {
        "algorithm": alg.id(),
        "title": dialog.windowTitle(),
        "widgets": widgets,
        "text_browsers": browsers,
        "short_help": alg.shortHelpString(),
    }
    save()

    # ---- fill the dialog ------------------------------------------------------------------
    params = {"DEM": dem.id(), "COVERAGE": coverage.id(), "SOURCES": sources.id(),
              "COVERAGE_TABLE": os.path.join(SITE, "coverage_table.csv")}
    params.update(EXTRA_PARAMS)
    dialog.setParameters(params)
    dialog.resize(1000, 860)
    yield None
    filled = dialog.mainWidget().createProcessingParameters()
    record["dialog"]["filled"] = {k: str(v) for k, v in filled.items()}
    shot(dialog, "dialog.png")

    # ---- run from the dialog: watch the progress bar from the GUI thread ----------------
    finished = {}
    dialog.algorithmFinished.connect(
        lambda ok, results: finished.update(ok=ok, results=dict(results)))
    bar = dialog.findChild(QProgressBar)
    samples = []
    tasks_seen = []

    def probe():
        samples.append([round(time.monotonic() - run_start, 2), bar.value() if bar else None])
        tasks_seen.append(QgsApplication.taskManager().countActiveTasks())
        if bar is not None and 0 < bar.value() < 100 and "dialog_running.png" not in \
                record.get("screenshots", {}) and samples[-1][0] > 1.0:
            shot(dialog, "dialog_running.png")

    probe_timer = QTimer()
    probe_timer.timeout.connect(probe)
    run_button = next((b for b in dialog.buttonBox().buttons()
                       if dialog.buttonBox().buttonRole(b) == QDialogButtonBox.AcceptRole), None)
    record["dialog"]["run_button"] = run_button.text() if run_button is not None else None
    run_start = time.monotonic()
    probe_timer.start(100)
    QTimer.singleShot(0, run_button.click if run_button is not None else dialog.runAlgorithm)
    yield lambda: bool(finished) or time.monotonic() - run_start > RUN_TIMEOUT_S
    probe_timer.stop()
    record["run"] = {
        "warmup_ok": warmup.ok if warmup is not None else None,
        "finished": bool(finished),
        "ok": finished.get("ok"),
        "results": finished.get("results"),
        "seconds": round(time.monotonic() - run_start, 1),
        "progress_samples": samples,
        "active_tasks_seen": max(tasks_seen) if tasks_seen else 0,
        "log": {b.objectName(): b.toPlainText() for b in dialog.findChildren(QTextEdit)
                if not isinstance(b, QTextBrowser)},
    }
    record["steps"].append("run")
    save()
    if not finished:
        record["errors"].append("the run did not finish within {} s".format(RUN_TIMEOUT_S))
        return
    shot(dialog, "dialog_log.png")
    dialog.close()
    yield lambda: find_dialog() is None

    # ---- the layers the run added ---------------------------------------------------------
    results = finished["results"]
    project = QgsProject.instance()
    outputs = {}
    for key, qml in OUTPUT_STYLES.items():
        value = results.get(key)
        layer = None
        for candidate in project.mapLayers().values():
            if value and (candidate.id() == value or candidate.source() == value
                          or candidate.source().split("|")[0] == value):
                layer = candidate
        outputs[key] = {
            "value": value,
            "loaded": layer is not None,
            "name": layer.name() if layer is not None else None,
            "valid": layer is not None and layer.isValid(),
            "style": layer_signature(layer) if layer is not None else None,
            "qml": qml_signature(qml),
        }
        if layer is not None:
            node = project.layerTreeRoot().findLayer(layer.id())
            node.setItemVisibilityChecked(key in SHOWN_IN_RESULT)
            node.setExpanded(key in SHOWN_IN_RESULT)
            # The view keeps its own expansion state for nodes it already shows.
            view = iface.layerTreeView()
            view.setExpanded(view.node2index(node), key in SHOWN_IN_RESULT)
    record["outputs"] = outputs
    record["project_layers"] = [layer.name() for layer in project.mapLayers().values()]
    save()

    # ---- the map with the outputs ---------------------------------------------------------
    canvas = iface.mapCanvas()
    extent = QgsRectangle()
    # From the release points down to the deposit.
    extent.combineExtentWith(sources.extent())
    for key in ("STOP_POINTS", "DENSITY_POLYGONS"):
        for candidate in project.mapLayers().values():
            if outputs[key]["loaded"] and candidate.name() == outputs[key]["name"]:
                extent.combineExtentWith(candidate.extent())
    if extent.isEmpty():
        extent = dem.extent()
    extent.scale(1.25)
    iface.messageBar().clearWidgets()
    rendered = []
    canvas.mapCanvasRefreshed.connect(lambda: rendered.append(True))
    canvas.setExtent(extent)
    canvas.refresh()
    drawn = time.monotonic()
    yield lambda: (rendered and not canvas.isDrawing()) or time.monotonic() - drawn > 30
    yield lambda: time.monotonic() - drawn > 1.0
    shot(window, "result.png")
    shot(canvas, "map.png")
    record["steps"].append("map")
    save()

    # ---- unloading and loading again ------------------------------------------------------
    qgis.utils.unloadPlugin(PLUGIN)
    yield None
    record["unloaded"] = plugin_state()
    after = toolbox_rockgis()
    record["unloaded"]["toolbox_has_rockgis"] = (
        "RockGIS" in after[0]["providers"] if isinstance(after, tuple)
        else "RockGIS" in after.get("providers", []))
    messages = []
    QgsApplication.messageLog().messageReceived.connect(
        lambda message, tag, level: messages.append([tag, int(level), message]))
    loaded = qgis.utils.loadPlugin(PLUGIN)
    started = qgis.utils.startPlugin(PLUGIN)
    yield None
    record["reloaded"] = plugin_state()
    record["reloaded"].update({"load": loaded, "start": started, "messages": messages})
    record["steps"].append("unload")
    save()


def run_session():
    steps = session()
    waiting = [None]
    deadline = time.monotonic() + RUN_TIMEOUT_S + 120

    def finish():
        timer.stop()
        record["done"] = True
        save()
        # Leave without a "save the project?" question.
        QgsProject.instance().setDirty(False)
        QTimer.singleShot(200, QgsApplication.exit)

    def tick():
        if time.monotonic() > deadline:
            record["errors"].append("session deadline passed at step {}".format(
                record["steps"][-1:] or "start"))
            finish()
            return
        if waiting[0] is not None and not waiting[0]():
            return
        try:
            waiting[0] = next(steps)
        except StopIteration:
            finish()
        except Exception:  # noqa: B902 - a broken step ends the session with its traceback
            record["errors"].append(traceback.format_exc())
            finish()

    timer = QTimer()
    timer.timeout.connect(tick)
    timer.start(50)
    return timer


# Kept referenced: QGIS runs this file with exec and would otherwise let the timer go.
_SESSION_TIMER = run_session()
