"""The first run in QGIS desktop: the kernels are compiled in a process of their own when the
plugin loads on a cold cache (rockgis_plugin/kernel_warmup.py, rockfall/warmup.py).

The scenarios that need a GUI QgsApplication and a message bar run in a subprocess
(tests/kernel_warmup_session.py), with numba's cache in a temporary folder
(NUMBA_CACHE_DIR), so "cold" is really cold: the ``cold`` one compiles the kernels once
(about a minute on a 2-core machine).
"""

import json
import os
import pathlib
import subprocess
import sys

import pytest

from rockgis.rockfall import warmup as model_warmup
from rockgis.rockfall.warmup import COMPILE_TIME
from rockgis.rockgis_plugin import kernel_warmup

REPO_ROOT = pathlib.Path(__file__).resolve().parent.parent
SESSION = pathlib.Path(__file__).resolve().parent / "kernel_warmup_session.py"

#: Qgis.MessageLevel values as the session records them.
INFO, WARNING, SUCCESS = 0, 1, 3


def _session(scenario, tmp_path_factory, extra_env=None):
    work = tmp_path_factory.mktemp("warmup_" + scenario)
    out = work / "record.json"
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_DISABLE_JIT",)}
    env.update({"QT_QPA_PLATFORM": "offscreen", "NUMBA_CACHE_DIR": str(work / "numba"),
                "HOME": str(work)})
    env.update(extra_env or {})
    proc = subprocess.run([sys.executable, str(SESSION), scenario, str(REPO_ROOT), str(out)],
                          capture_output=True, text=True, timeout=900, env=env)
    assert out.is_file(), proc.stdout[-3000:] + proc.stderr[-3000:]
    record = json.loads(out.read_text(encoding="utf-8"))
    assert record["errors"] == [], record["errors"]
    record["_stdout"] = proc.stdout
    record["_numba_cache"] = str(work / "numba")
    return record


@pytest.fixture(scope="module")
def cold(tmp_path_factory):
    # numba says in stdout what it loads from and saves to its cache (the warm-up process's
    # own output goes to the plugin, not here): the session's own compilations show
    return _session("cold", tmp_path_factory, {"NUMBA_DEBUG_CACHE": "1"})


@pytest.fixture(scope="module")
def killed(tmp_path_factory):
    return _session("kill", tmp_path_factory)


@pytest.fixture(scope="module")
def fake(tmp_path_factory):
    return _session("fake", tmp_path_factory)


# --- a cold cache: the warm-up runs, the interface keeps running ------------------------------

def test_cold_cache_starts_the_warmup_with_a_busy_message(cold):
    assert cold["warm_before"] is False
    assert cold["started"] is True and cold["pid"] > 0
    [item] = cold["items_at_start"]
    assert item["text"].startswith(
        "RockGIS: preparing the simulation kernel (first run on this computer, "
        + COMPILE_TIME)
    assert item["busy"] == [[0, 0]]  # a busy indicator
    assert item["level"] == INFO


def test_warmup_fills_the_cache_and_reports_success(cold):
    warm = cold["warmup"]
    assert warm["ok"] is True, warm
    assert warm["finished"] == [[True, warm["message"]]]
    [item] = cold["items_at_end"]
    assert item["level"] == SUCCESS and "kernel is ready" in item["text"], item
    assert cold["warm_after"] is True
    assert cold["pid_alive_after"] is False
    # in the test's cache folder, where numba itself then found it (below)
    folder = pathlib.Path(cold["cache_folder"])
    assert folder.parent.parent == pathlib.Path(cold["_numba_cache"])
    assert any(p.name.startswith("propagate.run_pieces-") for p in folder.glob("*.nbi"))


def test_gui_event_loop_runs_while_the_kernel_compiles(cold):
    seconds = cold["warmup"]["seconds"]
    assert seconds > 3  # it really compiled (loading a warm cache takes about a second)
    # A 100 ms timer of the GUI thread kept ticking all through the compile. Compiling in
    # the GUI process would hold the GIL for the whole compile (one gap as long as it); on
    # a loaded machine single gaps of a few seconds happen, so the bounds are far from both.
    assert cold["ticks_during"] >= 0.2 * seconds * 10, (cold["ticks_during"], seconds)
    assert cold["max_tick_gap_s"] < 0.25 * seconds, (cold["max_tick_gap_s"], seconds)


def test_simulation_started_meanwhile_waits_and_compiles_nothing(cold):
    assert cold["task_started_while_running"] is True
    task = cold["task"]
    assert task["done"] is True, task["messages"]
    [waiting] = [m for m in task["messages"] if "compiled in the background" in m]
    assert "waiting for it" in waiting
    assert COMPILE_TIME in waiting
    # it waits before the simulation starts: no run report before it
    assert not any(m.startswith("Run 1/") for m in task["messages"][
        :task["messages"].index(waiting)])
    assert any(m.startswith("The simulation kernel is ready") for m in task["messages"])
    assert not any("Compiling the simulation kernel" in m for m in task["messages"])
    # the task loaded every kernel from the cache the warm-up wrote, and compiled none
    assert "[cache] data loaded" in cold["_stdout"]
    assert "[cache] data saved" not in cold["_stdout"]


def test_warm_cache_starts_nothing(cold):
    assert cold["second_load"] == {"warmup": False, "items": []}


# --- unload: the process is killed -------------------------------------------------------------

def test_unload_kills_the_warmup_process(killed):
    assert killed["warm_before"] is False and killed["started"] is True
    assert killed["alive_before_unload"] is True
    assert killed["alive_after_unload"] is False
    assert killed["unload_s"] < 5
    assert killed["done_after_unload"] is True and killed["active_after_unload"] is False
    # no busy item left, no success or failure message for a cancelled warm-up
    assert killed["items_after_unload"] == []
    assert killed["warm_after"] is False


# --- the process's outcome, with stand-in commands ---------------------------------------------

def test_wait_from_the_gui_thread_ends_with_the_process(fake):
    success = fake["success"]
    assert success["started"] and success["waited"] is True and success["ok"] is True
    assert 1.5 < success["wait_s"] < 20
    assert success["feedback"][0].startswith("The simulation kernel is being compiled")
    assert success["items_at_end"][0]["level"] == SUCCESS
    assert success["active"] is False


def test_failure_shows_the_error_output_and_the_fallback(fake):
    failure = fake["failure"]
    assert failure["ok"] is False and failure["waited"] is False
    [item] = failure["items_at_end"]
    assert item["level"] == WARNING
    assert "exit code 1" in item["text"] and "numba exploded" in item["text"]
    assert "The first simulation will compile the kernel in its task instead" in item["text"]
    assert COMPILE_TIME in item["text"]
    assert "this run compiles it itself" in failure["feedback"][-1]


def test_a_program_that_cannot_start_is_a_failure(fake):
    missing = fake["missing"]
    assert missing["ok"] is False
    assert "could not be started" in missing["items_at_end"][0]["text"]
    assert missing["active"] is False


def test_no_warmup_no_wait(fake):
    assert fake["no_warmup_wait"] == [None, []]


# --- in this process -------------------------------------------------------------------------

def _version_of(python):
    return subprocess.run([python, "-c", "import sys; print('%d.%d' % sys.version_info[:2])"],
                          capture_output=True, text=True, timeout=60).stdout.strip()


@pytest.mark.parametrize("executable", ["qgis", "python3"])
def test_python_interpreter_beside_qgis(executable, tmp_path, monkeypatch):
    """Inside QGIS sys.executable is QGIS's binary, or the first python3 on PATH (in QGIS
    desktop on this machine: another Python 3.11, pyenv's, with other packages): neither."""
    other = tmp_path / executable
    other.write_text("#!/bin/sh\nexit 1\n")
    other.chmod(0o755)
    monkeypatch.setattr(sys, "executable", str(other))
    python = kernel_warmup.python_interpreter()
    assert python is not None and os.path.basename(python).startswith("python")
    assert pathlib.Path(python).parent == pathlib.Path(sys.exec_prefix) / "bin"
    assert _version_of(python) == "{}.{}".format(*sys.version_info[:2])


def test_python_interpreter_outside_qgis():
    python = kernel_warmup.python_interpreter()
    assert os.path.realpath(python) == os.path.realpath(sys.executable)


def test_cache_folder_is_numbas():
    from rockgis.rockfall.kernel import propagate

    assert kernel_warmup.kernel_cache_folder() == propagate.run_pieces._cache._cache_path


def test_cache_is_warm_agrees_with_the_kernel():
    from rockgis.rockfall import kernel

    model_warmup.compile_kernels()  # the session's cache (compiles if it was cold)
    assert kernel_warmup.cache_is_warm() is True
    assert kernel.cache_is_cold() is False


def _fake_plugin(tmp_path, index_age_s):
    """A plugin folder with kernel sources and a cache whose indexes are index_age_s older
    than the sources."""
    folder = tmp_path / "plugin"
    kernel = folder / "rockfall" / "kernel"
    kernel.mkdir(parents=True)
    cache = pathlib.Path(kernel_warmup.kernel_cache_folder("fakepkg", str(folder)))
    cache.mkdir(parents=True)
    tag = "py{}{}".format(*sys.version_info[:2])
    for module, function in kernel_warmup.MAIN_KERNELS:
        (kernel / (module + ".py")).write_text("# source\n")
        index = cache / "{}.{}-10.{}.nbi".format(module, function, tag)
        index.write_bytes(b"")
        t = os.path.getmtime(kernel / (module + ".py"))
        os.utime(index, (t - index_age_s, t - index_age_s))
    return folder, cache


def test_cache_is_warm_needs_every_index_newer_than_its_source(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba"))
    folder, cache = _fake_plugin(tmp_path, index_age_s=-5)
    assert kernel_warmup.cache_is_warm("fakepkg", str(folder)) is True
    # a source changed after the compilation (a plugin upgrade): cold
    later = os.path.getmtime(folder / "rockfall" / "kernel" / "rasters.py") + 100
    os.utime(folder / "rockfall" / "kernel" / "rasters.py", (later, later))
    assert kernel_warmup.cache_is_warm("fakepkg", str(folder)) is False
    # an index missing: cold
    folder2, cache2 = _fake_plugin(tmp_path / "b", index_age_s=-5)
    next(cache2.glob("propagate.run_pieces-*.nbi")).unlink()
    assert kernel_warmup.cache_is_warm("fakepkg", str(folder2)) is False


def test_nothing_starts_with_the_jit_switched_off(monkeypatch):
    monkeypatch.setenv("NUMBA_DISABLE_JIT", "1")
    warmup = kernel_warmup.KernelWarmup(None)
    assert warmup.start() is False
    assert warmup.process is None and kernel_warmup.active() is None


@pytest.mark.parametrize("argv, error", [
    (["2.7"], "QGIS runs Python 2.7"),
    (["{}.{}".format(*sys.version_info[:2]), "0.0.1"], "QGIS has numba 0.0.1"),
])
def test_warmup_process_refuses_another_python_or_numba(argv, error, capsys):
    assert model_warmup.main(argv) == 3
    assert error in capsys.readouterr().err
