"""CoverageTable.index_raster: class codes to table positions, by a look-up table where the
codes lie in a short range and by sorting where they do not; the same answer either way."""

import numpy as np
import pytest

from rockgis.rockfall import CoverageTable


def table(codes):
    n = len(codes)
    return CoverageTable(list(codes), ["c{}".format(c) for c in codes], [0.3] * n, [0.8] * n,
                         [0.4] * n)


def by_sorting(tab, classes):
    """The positions as a plain dictionary gives them."""
    pos = {int(c): k for k, c in enumerate(tab.codes)}
    return np.vectorize(lambda c: pos[int(c)])(classes).astype(np.int32)


@pytest.mark.parametrize("codes", [[3, 1, 2], [-5, 0, 7, 100], [1, 10 ** 9, 2 * 10 ** 9]])
def test_positions_are_the_table_positions(codes):
    tab = table(codes)
    rng = np.random.default_rng(len(codes))
    classes = rng.choice(codes, (40, 30))
    out = tab.index_raster(classes)
    assert out.dtype == np.int32 and out.flags.c_contiguous
    np.testing.assert_array_equal(out, by_sorting(tab, classes))
    # floats of whole numbers, NaN where no coverage: the default class there
    as_float = classes.astype(np.float64)
    as_float[3, 4] = np.nan
    out = tab.index_raster(as_float, default_class=codes[-1])
    expected = by_sorting(tab, classes)
    expected[3, 4] = len(codes) - 1
    np.testing.assert_array_equal(out, expected)


@pytest.mark.parametrize("codes, present", [([1, 2, 3], [1, 4, 9]), ([1, 10 ** 9], [5, 1])])
def test_classes_missing_from_the_table_are_all_named(codes, present):
    tab = table(codes)
    classes = np.array([present * 3])
    with pytest.raises(ValueError) as err:
        tab.index_raster(classes)
    missing = sorted(set(present) - set(codes))
    assert "class(es) {} are not in the coverage table".format(
        ", ".join(map(str, missing))) in str(err.value)


def test_cells_without_coverage_may_hold_any_code():
    tab = table([1, 2])
    classes = np.array([[1, 2, 77], [2, 1, 1]])
    valid = classes != 77
    out = tab.index_raster(classes, valid=valid, default_class=2)
    np.testing.assert_array_equal(out, [[0, 1, 1], [1, 0, 0]])
    with pytest.raises(ValueError, match="no default class"):
        tab.index_raster(classes, valid=valid)


def _three_classes(terr):
    """Bands of classes 1, 2, 3 down the slope, a few cells without coverage (NaN)."""
    rows, cols = terr.shape
    classes = np.repeat((1 + (np.arange(rows) * 3) // rows)[:, None], cols, axis=1)
    classes = classes.astype(np.float64)
    classes[5:8, 10:30] = np.nan
    return classes


def test_an_index_made_once_runs_as_the_raster_it_was_made_of():
    from rockgis.rockfall import Params, Releases, simulate
    from rockgis_dev.kernel_cases import assert_same_run, bumpy_slope

    terr = bumpy_slope()
    tab = CoverageTable.default()
    classes = _three_classes(terr)
    index = tab.indexed(classes, default_class=2)
    assert index.codes == (1, 2, 3) and index.default_class == 2
    np.testing.assert_array_equal(index.positions, tab.index_raster(classes, default_class=2))
    rel = Releases(np.linspace(40.0, 120.0, 12), terr.y_max - 8.0, 2.0, 0.5)
    params = Params(fragmentation=False)
    raw = simulate(terr, rel, params, coverage=classes, table=tab, default_class=2, seed=4)
    # a table with the same classes and other coefficients (a calibration's set) takes it too
    assert_same_run(raw, simulate(terr, rel, params, coverage=index, table=tab,
                                  default_class=2, seed=4))
    other = tab.replaced(rn=np.array([0.1, 0.2, 0.3]))
    assert_same_run(simulate(terr, rel, params, coverage=classes, table=other,
                             default_class=2, seed=4),
                    simulate(terr, rel, params, coverage=index, table=other, seed=4))


def test_an_index_refuses_another_table_grid_or_default_class():
    from rockgis_dev.kernel_cases import bumpy_slope

    terr = bumpy_slope()
    tab = CoverageTable.default()
    index = tab.indexed(_three_classes(terr), default_class=2)
    reordered = CoverageTable([3, 2, 1], ["a", "b", "c"], [0.3] * 3, [0.8] * 3, [0.4] * 3)
    with pytest.raises(ValueError, match=r"made for the classes \[1, 2, 3\].*has \[3, 2, 1\]"):
        index.for_table(reordered, terr.shape)
    with pytest.raises(ValueError, match="differs from the DEM's"):
        index.for_table(tab, (terr.shape[0] + 1, terr.shape[1]))
    with pytest.raises(ValueError, match="made with default class 2, asked for 3"):
        index.for_table(tab, terr.shape, default_class=3)
    assert index.for_table(tab, terr.shape, default_class=2) is index.positions


def test_a_calibration_maps_its_coverage_raster_once(monkeypatch):
    from rockgis.rockfall import Params, Releases
    from rockgis.rockfall import calibration as cal
    from rockgis_dev.kernel_cases import bumpy_slope, count_calls

    terr = bumpy_slope()
    tab = CoverageTable.default()
    classes = _three_classes(terr)
    rel = Releases(np.linspace(40.0, 120.0, 6), terr.y_max - 8.0, 2.0, 0.5,
                   source_id=np.arange(6))
    inventory = cal.Inventory(np.linspace(40.0, 120.0, 6), np.full(6, terr.y_max - 150.0))
    calls = count_calls(monkeypatch, CoverageTable, "index_raster")
    common = dict(params=Params(fragmentation=False), table=tab, coverage=classes,
                  default_class=2, repetitions=2, seed=1)
    cal.calibrate(terr, rel, inventory, "rn[2]=0.3,0.4; rt[3]=0.6,0.7", **common)
    assert len(calls) == 1                   # 4 sets x 2 runs, and the best set's rerun
    calls.clear()
    cal.cross_validate(terr, rel, inventory, "rn[2]=0.3,0.4", {i: 1 + i % 2 for i in range(6)},
                       1 + np.arange(6) % 2, **common)
    assert len(calls) == 1
