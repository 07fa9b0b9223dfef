"""How a run is organised (rockfall.simulate: chunks, waves of pieces, output arenas) changes
no result: the room first given to a piece, the arenas' growth and the re-runs of pieces that
needed more room, the number of threads and the chunks."""
import importlib

import numpy as np
import pytest

from rockgis.rockfall import config
from rockgis_dev.kernel_cases import assert_same_run, run, slope_run

pytestmark = pytest.mark.kernel

simulate_module = importlib.import_module("rockgis.rockfall.simulate")


def shattering():
    return slope_run(n=24, fragmentation=True, energy_threshold_kj=2.0,
                     survival_probability=0.0, cone_angle_deg=40.0)


def test_arena_growth_keeps_only_the_live_slices_and_moves_their_offsets():
    arena = simulate_module._Arena((np.int32, np.float32))
    off = arena.reserve([3, 4])                       # two slices, 7 items in use (room 14)
    for a in arena.arrays:
        a[off[0]:off[0] + 2] = [1, 2]                 # slice 0 holds 2 items, slice 1 none
    lengths = np.array([2, 0])
    new = arena.reserve([10], live=[(off, lengths)])  # 7 + 10 > 14: grows, keeping 2 items
    assert arena.arrays[0].size >= 2 + 10
    assert off[0] == 0 and new[0] == 2 and arena.used == 12
    np.testing.assert_array_equal(arena.arrays[0][:2], [1, 2])
    np.testing.assert_array_equal(arena.arrays[1][:2], [1.0, 2.0])


def test_rows_arena_gives_row_offsets():
    arena = simulate_module._Arena((np.float64,), cols=3, first=2)
    first = arena.reserve([2, 1])
    second = arena.reserve([4])                       # grows, copying the rows in use
    np.testing.assert_array_equal(first, [0, 2])
    assert second[0] == 3 and arena.rows().shape[1] == 3 and arena.rows().shape[0] >= 7


def test_rows_arena_growth_keeps_only_the_live_rows():
    arena = simulate_module._Arena((np.float64,), cols=2)
    off = arena.reserve([2, 3])                       # rows 0-1 and 2-4 (room 10 values)
    arena.rows()[off[1]] = [7.0, 8.0]                 # slice 1 holds one row, slice 0 none
    new = arena.reserve([10], live=[(off, np.array([0, 1]))])  # grows, keeping that row
    assert off[1] == 0 and new[0] == 1 and arena.used == 2 + 20
    np.testing.assert_array_equal(arena.rows()[0], [7.0, 8.0])


def _lines():
    from rockgis.rockfall.barriers import Barriers
    lines = Barriers()
    lines.add_barrier(np.array([[0.0, 150.0], [160.0, 150.0]]), 50.0, 3.0)
    for y in (190.0, 175.0, 165.0, 120.0):
        lines.add_evaluation_line(np.array([[0.0, y], [160.0, y + 2.0]]))
    return lines


def test_small_first_room_and_arenas_give_the_same_run(monkeypatch):
    """Pieces given far too little room are run again with what they need, and arenas that
    must grow in the middle of a chunk keep what is written (crossing records too): the same
    run to the bit."""
    terr, rel, p = shattering()
    plain = run(terr, rel, p, seed=6, trajectories=True, barriers=_lines())
    assert plain.stops["x"].size > 5 * len(rel)
    assert plain.crossings["line"].size > 5 * len(rel)
    monkeypatch.setattr(config, "CHUNK_RECORD_BUDGET", 50)
    monkeypatch.setattr(config, "CHUNK_TASKS_FIRST", 2)
    monkeypatch.setattr(config, "CELLS_PER_BLOCK_FIRST", 1)
    monkeypatch.setattr(config, "PIECES_PER_BLOCK_FIRST", 1)
    monkeypatch.setattr(config, "VERTICES_PER_BLOCK_FIRST", 1)
    monkeypatch.setattr(simulate_module._CellHint, "MIN", 1)
    monkeypatch.setattr(simulate_module._CellHint, "SAMPLES", 4)
    room = simulate_module._piece_room

    def one_fragment_row(*args):
        cells, verts, crossings, frags = room(*args)
        # every breakage and every piece crossing more than one line runs again
        return cells, verts, np.minimum(crossings, 1), np.minimum(frags, 1)

    monkeypatch.setattr(simulate_module, "_piece_room", one_fragment_row)
    tight = run(terr, rel, p, seed=6, trajectories=True, barriers=_lines())
    assert_same_run(plain, tight)
    for key in plain.crossings:
        np.testing.assert_array_equal(plain.crossings[key], tight.crossings[key], err_msg=key)
    assert len(plain.trajectories) == len(tight.trajectories)
    for a, b in zip(plain.trajectories, tight.trajectories):
        assert a[:2] == b[:2]
        np.testing.assert_array_equal(a[2], b[2])


def test_buffers_given_back_after_a_sparse_chunk_give_the_same_run(monkeypatch):
    """A chunk that filled less than 1 / SPARSE_ROOM_RATIO of the room it reserved for cell
    records gives the buffer's pages back (the first pieces get the room of the longest
    path). Giving them back after every chunk, or never, changes no result; with the default
    ratio the first chunk of a shattering run gives them back."""
    terr, rel, p = shattering()
    released = []
    release = simulate_module._Arena.release

    def counted(arena):
        released.append(arena.used)
        release(arena)

    monkeypatch.setattr(simulate_module._Arena, "release", counted)
    plain = run(terr, rel, p, seed=3, chunk_size=6)
    assert released and released[0] > 0  # the first chunk's room: the longest path's
    monkeypatch.setattr(config, "SPARSE_ROOM_RATIO", 0)  # after every chunk
    released.clear()
    always = run(terr, rel, p, seed=3, chunk_size=6)
    assert len(released) == 4  # 24 blocks in chunks of 6
    monkeypatch.setattr(config, "SPARSE_ROOM_RATIO", 10 ** 12)  # never
    released.clear()
    never = run(terr, rel, p, seed=3, chunk_size=6)
    assert not released
    assert_same_run(plain, always)
    assert_same_run(plain, never)


def test_released_arena_reserves_afresh():
    arena = simulate_module._Arena((np.int32, np.float32), first=8)
    arena.reserve([3, 4])
    arena.release()
    assert arena.used == 0 and all(a.size == 0 for a in arena.arrays)
    off = arena.reserve([5])
    assert off[0] == 0 and arena.used == 5 and arena.arrays[0].size >= 8


def test_the_kernel_call_is_typed_from_numbas_cache(monkeypatch):
    # numba's dispatcher types a tuple argument from its cache only when the tuple is short
    # (about four arrays): longer ones went through Python's typeof at every call, 0.35 ms a
    # call. run_pieces takes its long tuples in parts (propagate.split_tuple): none of its
    # arguments is typed in Python once the kernel is compiled (in a run with barriers or
    # evaluation lines, their 6-tuple still is: one typeof a call)
    import numba.core.dispatcher as dispatcher

    from rockgis.rockfall import Releases, Params, simulate
    from rockgis.rockfall.kernel.propagate import split_tuple
    from rockgis_dev.kernel_cases import bumpy_slope, count_calls

    assert split_tuple(tuple(range(6)), 2) == ((0, 1, 2, 3), (4, 5))
    assert split_tuple((1,), 2) == ((1,), ())
    with pytest.raises(ValueError, match="9 items do not fit 2 tuples"):
        split_tuple(tuple(range(9)), 2)
    terr = bumpy_slope()
    rel = Releases(np.linspace(40.0, 120.0, 6), terr.y_max - 8.0, 2.0, 2.0)
    for params in (Params(fragmentation=False), Params(energy_threshold_kj=1.0)):
        simulate(terr, rel, params, seed=1)          # compiled (or loaded) here
        calls = count_calls(monkeypatch, dispatcher.Dispatcher, "typeof_pyval")
        res = simulate(terr, rel, params, seed=2)
        assert len(calls) == 0
        monkeypatch.undo()
    assert res.summary["breakages"] > 0
