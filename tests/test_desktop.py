"""RockGIS as most users meet it: installed from the zip into QGIS desktop, on a virtual screen.

One QGIS desktop session per module (``xvfb-run qgis --code tests/desktop_session.py``): a
fresh profile holding the plugin unpacked from the ``make package`` zip (committed files
only, so this tests what is committed), enabled through the profile's QGIS3.ini. The profile
is made anew each run in a folder named after the clone, and numba's cache is kept beside it
(NUMBA_CACHE_DIR), so only the first run of a clone, or one after a kernel change, compiles
the kernel (in the plugin's warm-up process, as for a user). The session
script clicks through the plugin inside QGIS and writes what it saw to ``session.json``; the
tests below judge it. The screenshots (dialog, dialog while running, dialog log, toolbox, map,
whole window) go to ``$ROCKGIS_DESKTOP_SCREENSHOTS`` if set, else to ``screenshots/`` in this
module's pytest temporary folder; the folder is printed at the end of the run.
``docs/images/dialog.png`` and ``docs/images/result.png`` (README) are copies of
``dialog.png`` and ``result.png``.

Beside RockGIS the profile holds ``desktop_canary``, a plugin that logs a critical message when
it starts: finding it in the Log Messages panel shows that the panel is read, so "no RockGIS
error there" means something. (A canary that fails to load would not do: QGIS 3.22 then opens
a modal error window before the session script runs.)
"""

import configparser
import hashlib
import json
import os
import pathlib
import shutil
import subprocess
import tempfile
import zipfile

import pytest

REPO_ROOT = pathlib.Path(__file__).resolve().parent.parent
SESSION_SCRIPT = pathlib.Path(__file__).resolve().parent / "desktop_session.py"
SITE = REPO_ROOT / "resources" / "example" / "vilanova_like"
PROFILE = "test"
CANARY = "desktop_canary"
#: The whole QGIS session (start, numba compilation, run, screenshots, exit) must end in this.
SESSION_TIMEOUT_S = 1200  # a hang guard: the first run compiles the kernel for the installed copy
# (numba 0.61 on Debian 13 took several minutes for it on a loaded 2-core machine)
#: Dialog parameters beyond the site's layers: enough blocks for several progress steps.
RUN_PARAMS = {"N_BLOCKS": 30, "SEED": 7}

STOP_FIELDS = ["block_id", "root_id", "parent_id", "generation", "source_id", "run",
               "volume_m3", "mass_kg", "runout_m", "max_energy_kj", "impacts", "status"]

pytestmark = [pytest.mark.desktop, pytest.mark.slow]

CANARY_METADATA = """[general]
name=Desktop canary
qgisMinimumVersion=3.0
description=Logs a critical message on purpose (RockGIS desktop test).
about=Logs a critical message on purpose, so that the test sees that it reads the message log.
version=1.0
author=RockGIS tests
email=rockgis@example.org
repository=https://example.org
"""

CANARY_INIT = '''from qgis.core import Qgis, QgsMessageLog


class Canary:
    def __init__(self, iface):
        self.iface = iface

    def initGui(self):
        QgsMessageLog.logMessage("desktop_canary: a critical message, on purpose", "Plugins",
                                 Qgis.Critical)

    def unload(self):
        pass


def classFactory(iface):
    return Canary(iface)
'''


def _version():
    meta = configparser.ConfigParser(interpolation=None)
    meta.read(REPO_ROOT / "metadata.txt", encoding="utf-8")
    return meta["general"]["version"]


def _stable_folder(name, fallback):
    """A folder of the system's temporary directory that is the same for every run from this
    clone (named after it), or ``fallback`` if that is not a plain folder of ours.

    numba keys its cache on the full path of the kernel's source files and on their time
    stamps: a plugin unpacked into a new folder each run (and the cache kept inside it) made
    every desktop test compile the kernel again."""
    digest = hashlib.sha1(str(REPO_ROOT).encode("utf-8")).hexdigest()[:16]
    folder = pathlib.Path(tempfile.gettempdir()) / "rockgis-{}-{}".format(name, digest)
    try:
        folder.mkdir(mode=0o700, exist_ok=True)
        info = os.lstat(folder)
    except OSError:
        return fallback
    if folder.is_symlink() or not folder.is_dir() or info.st_uid != os.getuid():
        return fallback
    return folder


def _extract_with_checkout_times(package_zip, plugins):
    """Unpack the zip; a file whose bytes equal the checkout's gets the checkout file's time
    stamp (unzipping stamps it now), so that numba's cache index, keyed on the source's path,
    time stamp and size, stays valid from run to run until the source changes."""
    with zipfile.ZipFile(package_zip) as zf:
        zf.extractall(plugins)
        for name in zf.namelist():
            if name.endswith("/"):
                continue
            mine = REPO_ROOT / pathlib.PurePosixPath(name).relative_to("rockgis")
            target = plugins / name
            if mine.is_file() and mine.read_bytes() == target.read_bytes():
                stat = mine.stat()
                os.utime(target, ns=(stat.st_atime_ns, stat.st_mtime_ns))


def _write_profile(profiles, package_zip):
    """<profiles>/profiles/test with rockgis from the zip and the canary, both enabled."""
    profile = profiles / "profiles" / PROFILE
    plugins = profile / "python" / "plugins"
    plugins.mkdir(parents=True)
    _extract_with_checkout_times(package_zip, plugins)
    canary = plugins / CANARY
    canary.mkdir()
    (canary / "metadata.txt").write_text(CANARY_METADATA, encoding="utf-8")
    (canary / "__init__.py").write_text(CANARY_INIT, encoding="utf-8")
    ini = profile / "QGIS" / "QGIS3.ini"
    ini.parent.mkdir(parents=True)
    ini.write_text("[PythonPlugins]\nrockgis=true\n{}=true\n".format(CANARY), encoding="utf-8")
    return profile


@pytest.fixture(scope="module")
def screenshots_dir(tmp_path_factory, request):
    folder = os.environ.get("ROCKGIS_DESKTOP_SCREENSHOTS")
    path = (pathlib.Path(folder) if folder
            else tmp_path_factory.mktemp("desktop") / "screenshots")
    path.mkdir(parents=True, exist_ok=True)
    yield path
    reporter = request.config.pluginmanager.get_plugin("terminalreporter")
    if reporter is not None:
        reporter.write_line("RockGIS desktop screenshots: {}".format(path))


@pytest.fixture(scope="module")
def session(tmp_path_factory, screenshots_dir):
    """Start QGIS desktop once; the dict the session script recorded."""
    for tool in ("xvfb-run", "qgis"):
        if shutil.which(tool) is None:
            pytest.skip("{} is not installed (make deps installs xvfb and qgis)".format(tool))
    if not (REPO_ROOT / ".git").exists() or shutil.which("git") is None:
        pytest.skip("not a git checkout: the plugin zip is `make package` of the committed tree")
    work = tmp_path_factory.mktemp("desktop_qgis")
    proc = subprocess.run(["make", "-s", "-C", str(REPO_ROOT), "package",
                           "DIST=" + str(work / "dist")],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    package_zip = work / "dist" / "rockgis-{}.zip".format(_version())
    # the profile in the same folder every run (made anew), numba's cache beside it (kept)
    profiles = _stable_folder("desktop-profiles", work / "profiles")
    shutil.rmtree(profiles, ignore_errors=True)
    profile = _write_profile(profiles, package_zip)
    numba_cache = _stable_folder("desktop-numba", work / "numba")
    (work / "home").mkdir()

    env = {k: v for k, v in os.environ.items()
           if k not in ("QT_QPA_PLATFORM", "QGIS_CUSTOM_CONFIG_PATH", "QGIS_PLUGINPATH",
                        "NUMBA_DISABLE_JIT", "DISPLAY")}
    env.update({
        "HOME": str(work / "home"),
        "ROCKGIS_DESKTOP_OUT": str(screenshots_dir),
        "ROCKGIS_DESKTOP_SITE": str(SITE),
        "ROCKGIS_DESKTOP_PARAMS": json.dumps(RUN_PARAMS),
        "ROCKGIS_DESKTOP_TIMEOUT": str(SESSION_TIMEOUT_S - 60),
        "NUMBA_CACHE_DIR": str(numba_cache),
    })
    record_path = screenshots_dir / "session.json"
    if record_path.exists():
        record_path.unlink()
    command = ["xvfb-run", "-a", "-s", "-screen 0 1600x1000x24",
               "qgis", "--profiles-path", str(profiles), "--profile", PROFILE,
               "--nologo", "--noversioncheck", "--code", str(SESSION_SCRIPT)]
    with open(screenshots_dir / "qgis_output.txt", "w", encoding="utf-8") as out:
        # start_new_session: on a timeout the whole group (xvfb-run, Xvfb, QGIS) is ended.
        child = subprocess.Popen(command, cwd=str(work), env=env, stdout=out,
                                 stderr=subprocess.STDOUT, start_new_session=True)
        try:
            child.wait(timeout=SESSION_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            os.killpg(child.pid, 9)
            child.wait()
    output = (screenshots_dir / "qgis_output.txt").read_text(encoding="utf-8", errors="replace")
    assert record_path.is_file(), "QGIS desktop wrote no session record; output:\n" + output
    record = json.loads(record_path.read_text(encoding="utf-8"))
    record["_profile"] = str(profile)
    record["_output"] = output
    record["_returncode"] = child.returncode
    return record


def test_session_ran_every_step(session):
    assert session["errors"] == [], session["errors"]
    assert session["steps"] == ["startup", "toolbox", "dialog", "run", "map", "unload"]
    assert session.get("done") is True


def test_plugin_loaded_from_the_zip_through_class_factory(session):
    startup = session["startup"]
    assert startup["in_plugins"] and startup["active"]
    assert startup["plugin_class"] == "RockGISPlugin"
    plugins_dir = pathlib.Path(session["_profile"]) / "python" / "plugins" / "rockgis"
    assert pathlib.Path(startup["module_file"]) == plugins_dir / "__init__.py"
    assert startup["provider"] and startup["main_algorithm"]


def test_no_rockgis_error_in_the_message_log(session):
    tabs = session["startup"]["log_tabs"]
    assert tabs is not None, "no Log Messages panel found"
    everything = "\n".join(tabs.values())
    # The canary's message is there: the panel is read, and it shows plugin messages.
    assert CANARY in everything and "CRITICAL" in everything, tabs
    rockgis_lines = [line for text in tabs.values() for line in text.splitlines()
                     if "rockgis" in line.lower()]
    bad = [line for line in rockgis_lines
           if any(word in line for word in ("WARNING", "CRITICAL", "Traceback", "Error"))]
    assert bad == [], bad
    python_errors = tabs.get("Python error", "")
    assert "rockgis" not in python_errors.lower(), python_errors
    # Loading it again after unloading: nothing logged at warning level or above.
    reload_messages = session["reloaded"]["messages"]
    assert [m for m in reload_messages if m[1] >= 1] == [], reload_messages


def test_menu_and_toolbar_entries(session):
    startup = session["startup"]
    assert startup["menu_actions"] == ["Simulate rockfall..."]
    assert startup["action_in_toolbar"]
    assert "rockgisSimulateRockfall" in startup["toolbar_actions"]
    button = session["toolbar_button"]
    assert button["exists"] and button["visible"]
    assert "RockGIS" in button["tooltip"]


def test_toolbar_button_opens_the_simulation_dialog(session):
    dialog = session["dialog"]
    assert dialog["algorithm"] == "rockgis:simulaterockfall"
    assert dialog["run_button"] == "Run"
    missing = [key for key, w in dialog["widgets"].items()
               if not w["hidden_flag"] and w["widget"] is None]
    assert missing == [], missing
    assert len(dialog["widgets"]) >= 30
    assert all(w["help"] for w in dialog["widgets"].values())
    # The help panel shows the algorithm's help (plain text of its HTML).
    panel = dialog["text_browsers"].get("textShortHelp", "")
    first_sentence = dialog["short_help"].split(":")[0]
    assert first_sentence and first_sentence in panel, panel[:300]
    assert "Simulate rockfall (with fragmentation)" in panel
    # The values set in the dialog are what the run used.
    filled = dialog["filled"]
    assert filled["N_BLOCKS"] == str(RUN_PARAMS["N_BLOCKS"])
    assert filled["COVERAGE_TABLE"].endswith("coverage_table.csv")


def test_run_from_the_dialog_adds_styled_layers(session):
    run = session["run"]
    assert run["finished"] and run["ok"], run["log"]
    outputs = session["outputs"]
    for key, out in outputs.items():
        assert out["loaded"] and out["valid"], (key, out, session["project_layers"])
        # The style QGIS shows is the plugin's QML, not QGIS's default for the layer.
        style, qml = out["style"], out["qml"]
        assert style["type"] == qml["type"], (key, style, qml)
        if "attr" in qml:
            assert style["attr"] == qml["attr"], (key, style, qml)
        else:
            assert style["opacity"] == pytest.approx(qml["opacity"]), (key, style, qml)
            assert style["min"] == pytest.approx(qml["min"]), (key, style, qml)
            assert style["max"] == pytest.approx(qml["max"]), (key, style, qml)
    stops = outputs["STOP_POINTS"]["style"]
    assert stops["fields"] == STOP_FIELDS
    assert stops["features"] == run["results"]["FINAL_BLOCKS"] > 0
    released = 52 * RUN_PARAMS["N_BLOCKS"]
    assert run["results"]["RELEASED_BLOCKS"] == released
    assert outputs["DENSITY_POLYGONS"]["style"]["features"] == 5
    assert outputs["KINETIC_ENERGY"]["style"]["bands"] == 3
    # the legend names what the raster holds, not "Band 1 (Gray)"
    assert outputs["PASSAGE_FREQUENCY"]["style"]["legend"][0] == "Passage frequency (blocks)"
    assert not any("Band" in line for out in outputs.values()
                   for line in out["style"].get("legend", [])), outputs


def test_the_kernel_is_compiled_outside_the_run(session):
    """On a cold numba cache the plugin compiles the kernel in a process of its own when it
    loads (a message bar says so) and the run waits for it; on a warm one nothing starts.
    Either way the run itself compiles nothing."""
    warmup = session["startup"]["kernel_warmup"]
    log = "\n".join(session["run"]["log"].values())
    assert "Compiling the simulation kernel" not in log, log
    if warmup["started"]:
        assert session["run"]["warmup_ok"] is True
        if warmup["running"]:
            assert any(t.startswith("RockGIS: preparing the simulation kernel")
                       for t in warmup["bar_items"]), warmup
    else:
        assert warmup["bar_items"] == [] and "waiting for it" not in log


def test_run_is_a_background_task_with_a_moving_progress_bar(session):
    run = session["run"]
    # The dialog handed the run to the task manager (QgsProcessingAlgRunnerTask) ...
    assert run["active_tasks_seen"] >= 1
    # ... and the GUI thread went on handling events while it ran: its timer kept reading
    # the progress bar, and saw it at several values between 0 and 100.
    values = [value for _t, value in run["progress_samples"]]
    between = [v for v in values if v is not None and 0 < v < 100]
    assert len(between) >= 3, values
    assert len(set(between)) >= 2, values
    rising = values[:values.index(max(values)) + 1]
    assert rising == sorted(rising), values


def test_toolbox_lists_the_algorithms_with_the_provider_icon(session):
    toolbox = session["toolbox"]
    assert toolbox["found"]
    assert "RockGIS" in toolbox["providers"]
    assert not toolbox["icon_null"] and toolbox["icon_is_provider_icon"]
    listed = {alg for algs in toolbox["groups"].values() for alg in algs}
    assert "rockgis:simulaterockfall" in toolbox["groups"]["Simulation"]
    assert listed == set(session["startup"]["provider_algorithms"])


def test_unload_removes_menu_toolbar_and_provider(session):
    unloaded = session["unloaded"]
    assert not unloaded["in_plugins"] and not unloaded["active"]
    assert unloaded["menu_actions"] is None
    assert not unloaded["action_in_toolbar"]
    assert "rockgisSimulateRockfall" not in unloaded["toolbar_actions"]
    assert not unloaded["provider"] and not unloaded["main_algorithm"]
    assert not unloaded["toolbox_has_rockgis"]
    reloaded = session["reloaded"]
    assert reloaded["load"] and reloaded["start"]
    assert reloaded["menu_actions"] == ["Simulate rockfall..."]
    assert reloaded["toolbar_actions"].count("rockgisSimulateRockfall") == 1
    assert reloaded["provider"]


def test_screenshots_saved(session, screenshots_dir):
    from qgis.PyQt.QtGui import QImage

    for name in ("dialog.png", "dialog_running.png", "toolbox.png", "map.png", "result.png"):
        path = screenshots_dir / name
        assert session["screenshots"].get(name) == str(path), name
        image = QImage(str(path))
        assert not image.isNull(), name
        assert image.width() >= 200 and image.height() >= 200, name
        # Not a blank grab: a grid of samples holds many colours.
        colours = {image.pixel(x, y) for x in range(0, image.width(), 23)
                   for y in range(0, image.height(), 23)}
        assert len(colours) > 10, (name, len(colours))
