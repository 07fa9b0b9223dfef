"""The "Time by phase" and "Process clock" lines and the qgis_process profile that make bench
builds from them (issue 22)."""

import importlib.util
import pathlib

import pytest

from rockgis.rockgis_plugin import phase_times as pt

BENCH = pathlib.Path(__file__).resolve().parent / "bench" / "kernel.py"


def bench_kernel():
    spec = importlib.util.spec_from_file_location("bench_kernel", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_phase_line_parses_back():
    times = pt.PhaseTimes()
    for name in ("reading and checking inputs", "terrain and kernel load", "simulation",
                 "writing STOP_POINTS"):
        times.lap(name)
    line = times.text({"terrain and kernel load": {"numba import": 0.25, "terrain": 0.125},
                       "simulation": {"trajectories": 1.5, "raster merge": 0.5}})
    phases, details, total = pt.parse_text(line)
    assert list(phases) == ["reading and checking inputs", "terrain and kernel load",
                            "simulation", "writing STOP_POINTS"]
    assert details == {"terrain and kernel load": {"numba import": 0.25, "terrain": 0.12},
                       "simulation": {"trajectories": 1.5, "raster merge": 0.5}}
    assert total >= sum(phases.values()) - 0.01 * len(phases)


def test_clock_line_only_when_asked(monkeypatch):
    monkeypatch.delenv(pt.CLOCK_ENV, raising=False)
    assert pt.clock_line() is None
    monkeypatch.setenv(pt.CLOCK_ENV, "1")
    monkeypatch.setattr(pt, "MARKS", {})
    pt.mark("plugin load")
    pt.mark("algorithm start")
    marks = pt.parse_clock_line(pt.clock_line())
    assert list(marks) == ["plugin load", "algorithm start"]
    assert marks == pytest.approx(pt.MARKS, abs=1e-6)


def test_qgis_process_profile_adds_up_to_the_wall_time():
    t0 = 1000.0
    marks = {"plugin load": t0 + 1.0, "provider registered": t0 + 1.25,
             "parameter check": t0 + 2.0, "algorithm start": t0 + 2.125,
             "algorithm end": t0 + 6.0}
    clock = "{} {}.".format(pt.CLOCK_PREFIX, "; ".join(
        "{}={:.6f}".format(k, v) for k, v in marks.items()))
    phases = ("Time by phase: reading and checking inputs 0.25 s; terrain and kernel load "
              "0.75 s (numba import 0.25 s, kernel load 0.12 s, terrain 0.38 s); simulation "
              "2.00 s (trajectories 1.50 s, raster merge 0.25 s, set-up and assembly 0.25 s); "
              "writing STOP_POINTS 0.50 s; total 3.50 s.")
    run = bench_kernel().qgis_process_profile(["Run 1/1: ...", phases, "Done in 3.9 s.",
                                               clock], t0, t0 + 6.5)
    profile = run["profile"]
    assert run["wall_s"] == 6.5 and run["algorithm_s"] == 3.9
    assert list(profile)[:4] == ["start-up (QGIS, Python, Processing)", "plugin load",
                                 "other providers, parameters", "parameter check"]
    assert profile["start-up (QGIS, Python, Processing)"] == pytest.approx(1.0)
    assert profile["plugin load"] == pytest.approx(0.25)
    assert profile["numba import"] == 0.25 and "terrain and kernel load" not in profile
    assert profile["exit"] == pytest.approx(0.5)
    assert sum(profile.values()) == pytest.approx(6.5, abs=0.02)
    assert run["profile_text"].startswith("start-up (QGIS, Python, Processing) 1.00 s; ")
    # a log without the clock (an older plugin): no profile, but the phases
    old = bench_kernel().qgis_process_profile([phases], t0, t0 + 6.5)
    assert old["profile"] == {} and old["phases"]["simulation"] == 2.0
