"""Run ``qgis_process.bin`` against the plugin, as a user of the command line does.

Shared by the test suite (the qgis_process fixture of tests/support/qgis_fixtures.py), the demo
(``resources/demo/run_demo.py``) and the validation script: one piece of code sets up the
private environment. Development code: it lives in ``tests/support`` (package ``rockgis_dev``,
see ``bootstrap.py``), outside the plugin zip.
It imports nothing from QGIS (it only starts ``qgis_process.bin`` as a subprocess).

A :class:`QgisProcess` owns a working folder with a plugin path (holding the plugin under the
name ``rockgis``), a home folder and a QGIS profile, so runs never touch the real user's
settings. Usage::

    qp = QgisProcess(tmp_path, plugin_source=repo_root)   # links plugins/rockgis -> repo_root
    qp.enable()                                           # qgis_process.bin plugins enable
    out = qp.run("simulaterockfall", DEM="/x/dem.tif", OUTPUT="/x/out.gpkg")
    out["results"]["OUTPUT"]
    res = qp.run_raw("simulaterockfall", DEM="/missing.tif")   # no exception
    assert res.returncode != 0 and "DEM" in res.stderr

qgis_process 3.22 prints warnings (Qt, Python deprecations) on stderr and occasionally on
stdout; :func:`parse_json` finds the JSON document in stdout whatever surrounds it.
"""

import hashlib
import json
import os
import shutil
import subprocess
import tempfile
from collections import namedtuple

QGIS_PROCESS = shutil.which("qgis_process.bin") or "/usr/bin/qgis_process.bin"
PROVIDER = "rockgis"

#: What a qgis_process.bin call gave: exit code, captured stdout and stderr (text).
Result = namedtuple("Result", "returncode stdout stderr")


class QgisProcessError(RuntimeError):
    """A qgis_process run failed; carries its exit code, stdout and stderr."""

    def __init__(self, args, result):
        self.args_ = list(args)
        self.returncode = result.returncode
        self.stdout = result.stdout
        self.stderr = result.stderr
        super().__init__(
            "qgis_process.bin {} exited with {}\n--- stdout ---\n{}\n--- stderr ---\n{}".format(
                " ".join(self.args_), self.returncode, self.stdout, self.stderr))


def stable_plugins_dir(repo_root, fallback):
    """A plugin folder that is the same for every run from this clone of the repository.

    numba keys its cache on the full path of the kernel's source files (the plugin link
    included): with the same folder every time, the kernel compiled by the first run is found
    again by the next qgis_process runs, tests and demo alike. A folder of the system's
    temporary directory named after the clone; ``fallback`` if that is not a plain folder of
    ours."""
    digest = hashlib.sha1(os.fspath(repo_root).encode("utf-8")).hexdigest()[:16]
    folder = os.path.join(tempfile.gettempdir(), "rockgis-plugins-" + digest)
    try:
        os.makedirs(folder, mode=0o700, exist_ok=True)
        info = os.lstat(folder)
    except OSError:
        return os.fspath(fallback)
    if os.path.islink(folder) or not os.path.isdir(folder) or info.st_uid != os.getuid():
        return os.fspath(fallback)
    return folder


def parse_json(text):
    """The first JSON object in ``text`` (stdout of ``qgis_process.bin --json``).

    Raises ValueError if there is none.
    """
    decoder = json.JSONDecoder()
    stripped = text.strip()
    if stripped.startswith("{"):
        try:
            return decoder.raw_decode(stripped)[0]
        except ValueError:
            pass
    # Lines before the document (warnings): try each line that opens an object.
    offset = 0
    for line in text.splitlines(keepends=True):
        if line.lstrip().startswith("{"):
            start = offset + len(line) - len(line.lstrip())
            try:
                return decoder.raw_decode(text[start:])[0]
            except ValueError:
                pass
        offset += len(line)
    raise ValueError("no JSON object in qgis_process output:\n" + text[:2000])


def format_value(value):
    """A parameter value as qgis_process expects it on the command line."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return str(value)


def parameter_args(params):
    """``KEY=VALUE`` arguments; a list or tuple value repeats the key (ordered lists)."""
    args = []
    for key, value in params.items():
        values = value if isinstance(value, (list, tuple)) else [value]
        args.extend("{}={}".format(key, format_value(v)) for v in values)
    return args


class QgisProcess:
    """qgis_process.bin in a private environment with the plugin on its plugin path."""

    def __init__(self, workdir, plugin_source=None, plugin_name=PROVIDER, timeout=900,
                 plugins_dir=None):
        """``workdir``: an empty folder to own. ``plugin_source``: a folder to link as
        ``<plugins_dir>/<plugin_name>`` (None: the caller puts the plugin into
        ``plugins_dir``). ``plugins_dir``: the plugin path, default ``<workdir>/plugins``;
        give a fixed folder to keep the plugin's file paths the same from run to run (numba
        keys its kernel cache on the full path of the source files)."""
        self.workdir = os.fspath(workdir)
        self.plugin_name = plugin_name
        self.timeout = timeout
        self.plugins_dir = (os.fspath(plugins_dir) if plugins_dir is not None
                            else os.path.join(self.workdir, "plugins"))
        self.home = os.path.join(self.workdir, "home")
        self.profile = os.path.join(self.workdir, "profile")
        runtime = os.path.join(self.workdir, "runtime")
        for folder in (self.plugins_dir, self.home, self.profile, runtime):
            os.makedirs(folder, exist_ok=True)
        os.chmod(runtime, 0o700)  # Qt insists on a private XDG_RUNTIME_DIR
        if plugin_source is not None:
            link = os.path.join(self.plugins_dir, plugin_name)
            target = os.fspath(plugin_source)
            if os.path.islink(link) and os.readlink(link) != target:
                os.remove(link)   # a fixed plugin path once linked to another checkout
            if not os.path.lexists(link):
                os.symlink(target, link)
        self.env = dict(os.environ)
        self.env.update(
            QT_QPA_PLATFORM="offscreen",
            HOME=self.home,
            QGIS_CUSTOM_CONFIG_PATH=self.profile,
            QGIS_PLUGINPATH=self.plugins_dir,
            XDG_RUNTIME_DIR=runtime,
            PYTHONDONTWRITEBYTECODE="1",
        )

    def call(self, *args):
        """Run ``qgis_process.bin *args``; return a Result, never raise on failure."""
        proc = subprocess.run([QGIS_PROCESS] + [str(a) for a in args], env=self.env,
                              cwd=self.workdir, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, timeout=self.timeout,
                              check=False)
        return Result(proc.returncode, proc.stdout, proc.stderr)

    def check_call(self, *args):
        """Run ``qgis_process.bin *args``; raise QgisProcessError unless it exits with 0."""
        result = self.call(*args)
        if result.returncode != 0:
            raise QgisProcessError(args, result)
        return result

    def enable(self, plugin=None):
        """``qgis_process.bin plugins enable <plugin>`` (default: the plugin under test)."""
        return self.check_call("plugins", "enable", plugin or self.plugin_name)

    def plugins(self):
        """Result of ``qgis_process.bin plugins`` (loaded providers marked with ``*``)."""
        return self.check_call("plugins")

    def loaded_plugins(self):
        """Names that ``qgis_process.bin plugins`` marks with ``*`` (loaded, with provider)."""
        names = []
        for line in self.plugins().stdout.splitlines():
            stripped = line.strip()
            if stripped.startswith("*") and not stripped.startswith("* indicates"):
                names.append(stripped[1:].strip())
        return names

    def list_algorithms(self, provider=PROVIDER):
        """Ids of the algorithms ``qgis_process.bin --json list`` gives for ``provider``."""
        doc = parse_json(self.check_call("--json", "list").stdout)
        prov = doc.get("providers", {}).get(provider)
        if prov is None:
            return []
        return sorted(prov.get("algorithms", {}))

    def _run_args(self, alg_id, params):
        full_id = alg_id if ":" in alg_id else "{}:{}".format(PROVIDER, alg_id)
        return ["--json", "run", full_id, "--"] + parameter_args(params)

    def run_raw(self, alg_id, **params):
        """Run an algorithm; return Result(returncode, stdout, stderr), never raise."""
        return self.call(*self._run_args(alg_id, params))

    def run(self, alg_id, **params):
        """Run ``rockgis:<alg_id>`` (or a full ``provider:alg`` id) with ``KEY=VALUE`` params.

        Returns the parsed JSON document (its ``results`` holds the outputs). Raises
        QgisProcessError (exit code, stdout, stderr) if the run fails or prints no JSON.
        """
        args = self._run_args(alg_id, params)
        result = self.call(*args)
        if result.returncode != 0:
            raise QgisProcessError(args, result)
        try:
            return parse_json(result.stdout)
        except ValueError as exc:
            raise QgisProcessError(args, result) from exc
