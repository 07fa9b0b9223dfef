"""Small terrains and runs shared by the kernel tests (no QGIS)."""
import numpy as np

from rockgis.rockfall import CoverageTable, Params, Releases, Terrain, simulate


def plane(rows=200, cols=200, cell=1.0, slope_y=0.0, slope_x=0.0, z0=100.0, x_min=0.0,
          y_max=None):
    """A plane z = z0 + slope_x * x + slope_y * y on a north-up grid (cell centres)."""
    if y_max is None:
        y_max = rows * cell
    xc = x_min + (np.arange(cols) + 0.5) * cell
    yc = y_max - (np.arange(rows) + 0.5) * cell
    dem = z0 + slope_x * xc[None, :] + slope_y * yc[:, None]
    return Terrain(dem, x_min, y_max, cell, cell)


def bumpy_slope(rows=120, cols=80, cell=2.0, seed=3):
    """A 30-degree slope falling to the south onto a flat run-out, with smooth bumps."""
    rng = np.random.default_rng(seed)
    y = (np.arange(rows) + 0.5) * cell
    x = (np.arange(cols) + 0.5) * cell
    drop = np.where(y < 120.0, -y * np.tan(np.radians(30.0)), -120.0 * np.tan(np.radians(30.0))
                    - (y - 120.0) * 0.05)
    dem = 500.0 + drop[:, None] + 0.8 * np.sin(x[None, :] / 7.0) * np.cos(y[:, None] / 5.0)
    dem += rng.normal(0.0, 0.05, dem.shape)
    return Terrain(dem, 0.0, rows * cell, cell, cell)


def table(rn, rt, friction=0.5, code=1):
    return CoverageTable([code], ["test"], [rn], [rt], [friction])


def exact(**kw):
    """Parameters with no perturbation and no size effect."""
    base = dict(restitution_variation=0.0, size_effect=0.0, fragmentation=False)
    base.update(kw)
    return Params(**base)


def slope_run(n=40, seed=1, **kw):
    terr = bumpy_slope()
    rng = np.random.default_rng(11)
    x = rng.uniform(40.0, 120.0, n)
    y = terr.y_max - rng.uniform(6.0, 20.0, n)
    rel = Releases(x, y, 10.0, rng.uniform(0.5, 30.0, n))
    params = Params(**kw)
    return terr, rel, params


def run(terr, rel, params, tbl=None, **kw):
    return simulate(terr, rel, params, table=tbl, **kw)


def assert_same_run(a, b):
    """Two SimulationResults equal to the bit: every stop field and every raster."""
    assert a.stops.keys() == b.stops.keys()
    for k in a.stops:
        np.testing.assert_array_equal(a.stops[k], b.stops[k], err_msg=k)
    for name in a.RASTERS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def count_calls(monkeypatch, owner, name):
    """Count the calls of ``owner.name`` (a function or method) from now on, through
    monkeypatch: returns the list that gets one entry per call."""
    calls = []
    original = getattr(owner, name)

    def counted(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(owner, name, counted)
    return calls
