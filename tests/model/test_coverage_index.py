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
