"""rockfall.accumulate.RunRasters: the published rasters of one or several runs of a site.

One run is used as it is (no pass over the grid, nothing copied); from the second run on the
rasters are combined: passages and reaches summed, maxima and p95 the largest, the mean
weighted by each run's passages. The runs' own arrays are never written.
"""
import numpy as np
import pytest

from rockgis.rockfall.accumulate import RunRasters

QUANTITIES = ("energy", "height")


class Run:
    """The rasters of a SimulationResult, random but consistent (zero where not passed)."""

    def __init__(self, seed, shape=(7, 9)):
        rng = np.random.default_rng(seed)
        self.passage = rng.integers(0, 4, shape).astype(np.int32)
        self.reach = np.minimum(self.passage, rng.integers(0, 3, shape)).astype(np.int32)
        passed = self.passage > 0
        for q in QUANTITIES:
            top = np.where(passed, rng.uniform(0.0, 50.0, shape), 0.0)
            setattr(self, q + "_max", top)
            setattr(self, q + "_mean", top * np.where(passed, rng.uniform(0.2, 1.0, shape), 0))
            setattr(self, q + "_p95", top * np.where(passed, rng.uniform(0.9, 1.0, shape), 0))

    def arrays(self):
        return {name: value.copy() for name, value in vars(self).items()}


def reference(runs, released):
    """The combination by its definition, cell by cell."""
    passage = sum(r.passage.astype(np.int64) for r in runs)
    out = {"passage": passage, "reach": sum(r.reach.astype(np.int64) for r in runs) / released}
    for q in QUANTITIES:
        weighted = sum(getattr(r, q + "_mean") * r.passage for r in runs)
        out[q] = [np.max([getattr(r, q + "_max") for r in runs], axis=0),
                  np.where(passage > 0, weighted / np.maximum(passage, 1), 0.0),
                  np.max([getattr(r, q + "_p95") for r in runs], axis=0)]
    return out


def test_one_run_is_published_as_it_is():
    run = Run(1)
    before = run.arrays()
    acc = RunRasters(run.passage.shape)
    acc.add(run, 40)
    assert acc.passage.dtype == np.int64
    np.testing.assert_array_equal(acc.passage, run.passage)
    np.testing.assert_array_equal(acc.reach_probability(), run.reach / 40.0)
    for q in QUANTITIES:
        maximum, mean, p95 = acc.bands(q)
        # exactly the run's values (its mean is not re-derived from a weighted sum)
        np.testing.assert_array_equal(maximum, getattr(run, q + "_max"))
        np.testing.assert_array_equal(mean, getattr(run, q + "_mean"))
        np.testing.assert_array_equal(p95, getattr(run, q + "_p95"))
    for name, value in before.items():
        np.testing.assert_array_equal(getattr(run, name), value)


@pytest.mark.parametrize("n_runs", [2, 3, 5])
def test_several_runs_combine_by_definition_and_leave_the_runs_alone(n_runs):
    runs = [Run(seed) for seed in range(n_runs)]
    before = [run.arrays() for run in runs]
    acc = RunRasters(runs[0].passage.shape)
    for run in runs:
        acc.add(run, 25)
    ref = reference(runs, 25 * n_runs)
    np.testing.assert_array_equal(acc.passage, ref["passage"])
    np.testing.assert_allclose(acc.reach_probability(), ref["reach"], rtol=0, atol=1e-15)
    for q in QUANTITIES:
        for got, want in zip(acc.bands(q), ref[q]):
            np.testing.assert_allclose(got, want, rtol=1e-12, atol=0)
    # the first run's arrays were used as they were, then copied before anything was added
    for run, saved in zip(runs, before):
        for name, value in saved.items():
            np.testing.assert_array_equal(getattr(run, name), value)


def test_no_run_gives_zero_rasters():
    acc = RunRasters((3, 4))
    assert not acc.passage.any() and not acc.reach_probability().any()
    for q in QUANTITIES:
        assert all(band.shape == (3, 4) and not band.any() for band in acc.bands(q))
