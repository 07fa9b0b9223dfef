"""Eq. 5 power-law fit (rockfall.powerlaw), QGIS-free."""

import numpy as np
import pytest

from rockgis.rockfall.powerlaw import cumulative_frequency, fit_power_law


def eq6_samples(c, b, n, seed):
    """Fragment volumes drawn by the paper's Eq. 6, V = (c / R)^(1/b), R uniform in (0, 1]."""
    r = 1.0 - np.random.default_rng(seed).random(n)
    return (c / r) ** (1.0 / b)


def test_cumulative_frequency_counts_at_least_v():
    v, p = cumulative_frequency([1.0, 2.0, 2.0, 4.0])
    assert v.tolist() == [1.0, 2.0, 4.0]
    assert p.tolist() == [1.0, 0.75, 0.25]


def test_exact_quantiles_are_recovered_exactly():
    # R_i = i / N makes the empirical P of the i-th largest volume exactly c V^-b.
    c, b, n = 0.02, 1.25, 400
    v = (c / (np.arange(1, n + 1) / n)) ** (1.0 / b)
    fit = fit_power_law(v)
    assert fit.c == pytest.approx(c, rel=1e-9)
    assert fit.b == pytest.approx(b, rel=1e-9)
    assert fit.r2 == pytest.approx(1.0, abs=1e-12)
    assert fit.n == n and fit.n_points == n


@pytest.mark.parametrize("c, b", [(0.02, 1.0), (0.05, 0.75), (0.01, 1.5)])
@pytest.mark.parametrize("seed", range(6))
def test_fit_recovers_c_and_b_from_eq6_samples(c, b, seed):
    # Stated tolerance: 6 % on b, 20 % on c for 5000 fragments (c sits at the far end of the
    # log-log line, so its relative error is the larger one).
    fit = fit_power_law(eq6_samples(c, b, 5000, seed))
    assert abs(fit.b - b) / b < 0.06
    assert abs(fit.c - c) / c < 0.20
    assert fit.r2 > 0.99


def test_fit_tells_different_exponents_apart():
    low = fit_power_law(eq6_samples(0.02, 0.75, 5000, 1))
    high = fit_power_law(eq6_samples(0.02, 1.25, 5000, 1))
    assert high.b - low.b > 0.4


def test_volume_window_restricts_the_points():
    v = eq6_samples(0.02, 1.0, 2000, 3)
    fit = fit_power_law(v, v_min=0.05, v_max=1.0)
    assert fit.v_min >= 0.05 and fit.v_max <= 1.0
    assert fit.n < v.size
    assert abs(fit.b - 1.0) < 0.1


@pytest.mark.parametrize("bad", [[], [1.0, -2.0, 3.0], [1.0, np.nan, 2.0], [1.0, 1.0, 2.0]])
def test_bad_volumes_raise(bad):
    with pytest.raises(ValueError):
        fit_power_law(bad)
