"""Property-based test of the kernel: whatever the terrain, the parameters (within their
bounds) and the release points, it returns, conserves volume, keeps energies finite and
non-negative, and keeps every stop on the DEM or marks it `left_dem`."""
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rockgis.rockfall import CoverageTable, Params, Releases, Terrain, simulate

pytestmark = pytest.mark.kernel
CASES = {"n": 0}


@st.composite
def terrains(draw):
    rows = draw(st.integers(4, 30))
    cols = draw(st.integers(4, 30))
    cell = draw(st.sampled_from([0.5, 1.0, 2.0, 5.0]))
    kind = draw(st.sampled_from(["flat", "step", "noisy", "slope"]))
    seed = draw(st.integers(0, 2 ** 16))
    rng = np.random.default_rng(seed)
    y = np.arange(rows)[:, None] * cell
    if kind == "flat":
        dem = np.full((rows, cols), 100.0)
    elif kind == "step":
        # a vertical step: a cliff one cell wide
        dem = np.where(np.arange(rows)[:, None] < rows // 2, 150.0, 100.0) + np.zeros((1, cols))
    elif kind == "noisy":
        dem = 100.0 + rng.normal(0.0, draw(st.floats(0.01, 5.0)), (rows, cols))
    else:
        dem = 200.0 - y * draw(st.floats(0.0, 3.0)) + rng.normal(0.0, 0.2, (rows, cols))
    mask = None
    if draw(st.booleans()):
        mask = rng.random((rows, cols)) < 0.05
        mask[rows // 2, cols // 2] = False
    return Terrain(dem, 1000.0, 5000.0, cell, cell, nodata_mask=mask)


@st.composite
def parameters(draw):
    return Params(
        restitution_variation=draw(st.floats(0.0, 0.5)),
        size_effect=draw(st.floats(0.0, 0.5)),
        stop_velocity=draw(st.floats(0.05, 3.0)),
        rolling=draw(st.booleans()),
        fragmentation=draw(st.booleans()),
        energy_threshold_kj=draw(st.floats(0.0, 500.0)),
        survival_probability=draw(st.floats(0.0, 1.0)),
        breakage_energy_loss=draw(st.floats(0.0, 1.0)),
        power_law_c=draw(st.floats(0.001, 0.5)),
        power_law_b=draw(st.floats(0.3, 3.0)),
        cone_angle_deg=draw(st.floats(0.0, 180.0)),
        max_fragments=draw(st.integers(1, 200)),
        max_impacts=draw(st.integers(1, 300)),
        max_time_s=draw(st.floats(1.0, 60.0)),
    )


@settings(max_examples=80, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(terr=terrains(), params=parameters(), data=st.data())
def check_kernel_returns_sane_results(terr, params, data):
    CASES["n"] += 1
    x0, y0, x1, y1 = terr.extent()
    n = data.draw(st.integers(1, 5))
    rng = np.random.default_rng(data.draw(st.integers(0, 1000)))
    cw = terr.cell_w
    x = rng.uniform(x0 + 0.6 * cw, x1 - 0.6 * cw, n)
    y = rng.uniform(y0 + 0.6 * cw, y1 - 0.6 * cw, n)
    keep = np.isfinite(terr.height(x, y))
    if not keep.any():
        return
    x, y = np.atleast_1d(x)[np.atleast_1d(keep)], np.atleast_1d(y)[np.atleast_1d(keep)]
    vol = rng.uniform(0.01, 50.0, x.size)
    rel = Releases(x, y, rng.uniform(0.0, 30.0, x.size), vol,
                   vx=rng.normal(0, 3, x.size), vy=rng.normal(0, 3, x.size))
    table = CoverageTable([1], ["any"], [data.draw(st.floats(0.0, 1.0))],
                          [data.draw(st.floats(0.0, 1.0))], [data.draw(st.floats(0.0, 2.0))])
    res = simulate(terr, rel, params, table=table, seed=data.draw(st.integers(0, 99)))
    s = res.stops
    assert s["volume_m3"].sum() == pytest.approx(vol.sum(), rel=1e-9)
    for key in ("max_energy_kj", "birth_energy_kj", "final_speed", "runout_m"):
        assert np.all(np.isfinite(s[key])) and np.all(s[key] >= 0), key
    for name in ("energy_max", "energy_mean", "energy_p95", "height_max", "height_mean",
                 "height_p95"):
        arr = getattr(res, name)
        assert np.all(np.isfinite(arr)) and np.all(arr >= 0), name
    on_dem = np.isfinite(terr.height(s["x"], s["y"]))
    assert np.all(on_dem | (s["status"] == 1) | (s["status"] == 3))
    # `nodata` only where the terrain has holes inside it
    assert terr.holes() is not None or not np.any(s["status"] == 3)
    assert np.all(np.bincount(s["root_id"], minlength=x.size) <= params.max_fragments)


def test_kernel_always_returns_sane_results(capsys):
    CASES["n"] = 0
    check_kernel_returns_sane_results()
    with capsys.disabled():
        print(f"\n[hypothesis] kernel property test: {CASES['n']} cases tried")
    assert CASES["n"] >= 40
