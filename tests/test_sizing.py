"""Requests sized before they run (issue 16): rockfall.sizing estimates memory and time from
the released blocks, MAX_FRAGMENTS, the grid and the repetitions; simulate (the Python API)
and rockgis:simulaterockfall refuse a run that would not fit, naming what to lower and a
value that fits, and warn when it would be long. The time warning is tested by lowering its
threshold, never by timing a run."""
import numpy as np
import pytest
from qgis.core import QgsProcessingException

from rockgis.rockfall import Params, Releases, Terrain, config, simulate, sizing

from rockgis_dev import simulate_data as data

GIB = 2 ** 30


sim_params = data.sim_params


# --- the model ----------------------------------------------------------------------------

def test_available_memory_is_read():
    assert sizing.available_memory() > 0


def test_estimate_is_built_from_the_sizes_of_a_run():
    est = sizing.estimate([1.0], [100_000_000], Params(fragmentation=False), (60, 100))
    assert est.released == est.pieces == 100_000_000
    assert est.parts["blocks"] == 100_000_000 * config.BYTES_PER_BLOCK
    assert "{:.3g}".format(est.parts["blocks"] / GIB) == "38.7"
    two = sizing.estimate([1.0], [1000], Params(fragmentation=False), (60, 100), repetitions=2)
    one = sizing.estimate([1.0], [1000], Params(fragmentation=False), (60, 100))
    assert two.bytes > one.bytes and two.seconds == pytest.approx(2 * one.seconds)


def test_worst_pieces_bounded_by_volume_and_max_fragments():
    params = Params(max_fragments=10 ** 9, power_law_c=0.02, power_law_b=1.0)
    # 2 V / vmin, vmin = c^(1/b) = 0.02 m3
    assert sizing.worst_pieces([10.0], params, 1)[0] == 1000
    # MAX_FRAGMENTS, and the run-wide cap (MAX_PIECES_TOTAL / released blocks)
    assert sizing.worst_pieces([10000.0], Params(max_fragments=300), 1)[0] == 300
    assert sizing.worst_pieces([10000.0], params, 30)[0] == config.MAX_PIECES_TOTAL // 30
    # never above the threshold's energy (Eq. 4): stays whole
    energy = sizing.energy_bound([1.0], params, [120.0], [0.0])
    assert energy[0] < params.energy_threshold_kj * 1e3
    assert sizing.worst_pieces([1.0], params, 1, energy)[0] == 1
    assert sizing.worst_pieces([1.0], Params(fragmentation=False), 1)[0] == 1


def test_shattering_case_is_bounded_and_estimated():
    """BLOCK_VOLUME 10000 m3 with MAX_FRAGMENTS 1e9: at most the run-wide piece budget, and a
    time estimate from the per-piece cost."""
    params = Params(max_fragments=10 ** 9)
    est = sizing.estimate([10000.0] * 3, [10] * 3, params, (60, 100), threads=2, drop_m=150.0)
    assert est.pieces <= config.MAX_PIECES_TOTAL
    assert est.pieces == 30 * (config.MAX_PIECES_TOTAL // 30)
    assert est.seconds == pytest.approx(est.pieces * config.SECONDS_PER_PIECE / 2)


def test_low_memory_names_what_to_lower():
    many = dict(volumes=[1.0], counts=[10 ** 6], params=Params(fragmentation=False),
                shape=(60, 100))
    with pytest.raises(sizing.TooLarge) as info:
        sizing.check_memory(**many, available=100 * 2 ** 20)
    err = info.value
    assert err.knob == "blocks" and 0 < err.fit < 10 ** 6
    assert sizing.estimate([1.0], [err.fit], many["params"], (60, 100)).bytes <= 100 * 2 ** 20
    assert sizing.estimate([1.0], [err.fit + 2000], many["params"],
                           (60, 100)).bytes > 100 * 2 ** 20
    with pytest.raises(sizing.TooLarge) as info:
        sizing.check_memory([1.0], [10], Params(), (60, 100), repetitions=50,
                            available=int(sizing.estimate([1.0], [10], Params(), (60, 100),
                                                          repetitions=5).bytes))
    assert info.value.knob == "repetitions" and info.value.fit == 5
    with pytest.raises(sizing.TooLarge) as info:
        sizing.check_memory([1.0], [10], Params(), (30000, 30000), available=GIB)
    assert info.value.knob == "grid"
    with pytest.raises(sizing.TooLarge) as info:
        sizing.check_memory([10000.0], [30], Params(max_fragments=10 ** 9), (60, 100),
                            available=GIB)
    assert info.value.knob == "max_fragments" and 1 <= info.value.fit < 10 ** 9


def small_terrain():
    return Terrain(data.dem_array(), data.X0, data.Y0, data.CELL, data.CELL)


def test_python_api_refuses_a_run_too_large(monkeypatch):
    terrain = small_terrain()
    rel = Releases(np.full(5000, data.RELEASES[0][0]), np.full(5000, data.RELEASES[0][1]),
                   20.0, 1.0)
    monkeypatch.setattr(sizing, "available_memory", lambda: 8 * 2 ** 20)
    with pytest.raises(ValueError, match=r"^releases: 5,000 blocks .* at most about"):
        simulate(terrain, rel, Params(fragmentation=False))


def test_progress_moves_when_every_block_shatters():
    """Blocks that each break into thousands of pieces: the first chunks are small, so that
    progress is reported (and cancel checked) before the whole run is done."""
    terrain = small_terrain()
    x, y = data.RELEASES[1]
    rel = Releases(np.full(8, x), np.full(8, y), 20.0, 1000.0)
    params = Params(energy_threshold_kj=0.0, survival_probability=0.0, power_law_c=0.01)
    calls = []
    res = simulate(terrain, rel, params, seed=3, progress=lambda f: calls.append(f))
    assert res.summary["final_blocks"] > 1000
    assert len(calls) >= 2 and calls[-1] == 1.0, calls
    # the same result whatever the chunking
    again = simulate(terrain, rel, params, seed=3, chunk_size=8)
    assert np.array_equal(again.stops["x"], res.stops["x"])


# --- the algorithm ------------------------------------------------------------------------

def test_hundred_million_blocks_refused_before_any_work(run_alg, tmp_path, monkeypatch):
    def no_releases(*args, **kwargs):
        raise AssertionError("the releases were built")
    monkeypatch.setattr(Releases, "from_sources", classmethod(no_releases))
    params = sim_params(tmp_path, n_blocks=100_000_000)
    with pytest.raises(QgsProcessingException) as info:
        run_alg("simulaterockfall", params)
    message = str(info.value)
    for word in ("N_BLOCKS: 100,000,000 blocks per release point", "300,000,000 blocks",
                 "GiB", "available", "set N_BLOCKS to at most about"):
        assert word in message, (word, message)
    fit = int(message.rsplit("at most about ", 1)[1].split()[0].rstrip(".").replace(",", ""))
    assert 0 < fit < 100_000_000


def test_small_run_is_not_refused_and_says_its_size(run_alg, tmp_path, feedback):
    res = run_alg("simulaterockfall", sim_params(tmp_path))
    assert res["RELEASED_BLOCKS"] == 6
    assert any(i.startswith("Sizing: at most 6 final piece(s)") for i in feedback.infos)
    assert not [w for w in feedback.warnings if "may take" in w]


def test_long_run_is_announced(run_alg, tmp_path, feedback, monkeypatch):
    monkeypatch.setattr(config, "LONG_RUN_S", 0.0)
    run_alg("simulaterockfall", sim_params(tmp_path))
    assert [w for w in feedback.warnings if "This run may take up to about" in w], \
        feedback.warnings


def test_low_memory_refuses_a_moderate_run(run_alg, tmp_path, monkeypatch):
    """With little memory (monkeypatched), 100,000 blocks per point are refused with a value
    that fits, and that value runs."""
    monkeypatch.setattr(sizing, "available_memory", lambda: 64 * 2 ** 20)
    with pytest.raises(QgsProcessingException) as info:
        run_alg("simulaterockfall", sim_params(tmp_path, n_blocks=100_000))
    message = str(info.value)
    assert message.startswith("N_BLOCKS: 100,000 blocks per release point"), message
    fit = int(message.rsplit("at most about ", 1)[1].split()[0].rstrip(".").replace(",", ""))
    assert 1000 < fit < 100_000
    (tmp_path / "fit").mkdir()
    res = run_alg("simulaterockfall", sim_params(tmp_path / "fit", n_blocks=fit))
    assert res["RELEASED_BLOCKS"] == 3 * fit


def test_shattering_run_refused_naming_max_fragments(run_alg, tmp_path, monkeypatch):
    """BLOCK_VOLUME 10000 m3 and MAX_FRAGMENTS 1e9 on a machine with 1 GiB free: refused
    before any work, naming MAX_FRAGMENTS and a value that fits."""
    monkeypatch.setattr(sizing, "available_memory", lambda: GIB)
    params = sim_params(tmp_path, n_blocks=10, FRAGMENTATION=True, BLOCK_VOLUME=10000.0,
                        MAX_FRAGMENTS=1_000_000_000)
    with pytest.raises(QgsProcessingException) as info:
        run_alg("simulaterockfall", params)
    message = str(info.value)
    assert message.startswith("MAX_FRAGMENTS: 30 blocks per run"), message
    assert "set MAX_FRAGMENTS to at most" in message and "POWER_LAW_C" in message
