"""Calibration by parameter sweep against a field inventory of stopping points (paper 4.2).

QGIS-free (numpy, scipy through rockfall.density). Matas et al. (2017, section 4.2) vary "each
parameter using fixed intervals" and keep the set that best fits the field data on several
criteria. This module does the same:

1. :func:`parse_sweep` reads ranges ``name:start:stop:step`` (or lists ``name=v1,v2``),
   separated by ``;``; :func:`parameter_grid` makes every combination (a full grid, in the
   order the ranges are given, the last one varying fastest).
2. Every set runs ``repetitions`` simulations with the seeds
   ``rockfall.streams.derive_seed(seed, r)``, r = 0..repetitions-1, which are the seeds
   rockgis:simulaterockfall uses for its REPETITIONS: a set rerun there with the same SEED and
   REPETITIONS gives the same stops. Every set uses the same seeds (common random numbers), so
   differences between sets come from the parameters, not from the draws, and the same seed
   gives the same table.
3. :func:`score_stops` compares the stopped blocks of all runs of a set (pooled) with the
   inventory on the criteria below, and combines them into one score (lower is better).

Criteria (raw values in the table; NaN where the inventory lacks what a criterion needs):

``cog_distance_m``
    distance (m) between the centres of gravity of the simulated and the field deposits
    (weighted by volume when the inventory has volumes, else by count, both alike);
``runout_ks``
    two-sample Kolmogorov-Smirnov statistic (0-1) between the runout distributions; runout
    is the horizontal distance of a stop from the release centroid (volume-weighted mean of
    the release points) for simulated and field stops alike, since an inventory does not tell
    which release point a block came from;
``runout_error``
    only for an inventory that tells it (``Inventory.source_id``: the release point each
    field block came from, as in a field experiment): the median over the field stops of
    |median simulated runout of its release point's stopped blocks - its own runout| / its
    own runout, runouts measured from that release point (0 = every run's typical runout
    right);
``inside_<p>``
    share (0-1) of the field stops inside the simulated ``p`` % density polygon (the region of
    highest stop density holding p % of the simulated stops, ``rockfall.density``; by default
    p = 50, 80, 95);
``count_diff``
    (simulated stops per run - field stops) / field stops; when the inventory has volumes only
    simulated blocks at least as large as its smallest block are counted (an inventory misses
    what is smaller than it could measure);
``volume_diff``
    (simulated stopped volume per run - field volume) / field volume (needs volumes);
``rbsd_ks``
    Kolmogorov-Smirnov statistic between the block volume distributions (needs volumes).

Combined score (documented choice): the weighted mean of normalised criteria, each 0 for a
perfect match and about 1 for a bad one:

* c.o.g.: ``cog_distance_m / L``, L the field's mean runout from the release centroid
  (a c.o.g. one mean runout away scores 1);
* runout error per run: ``min(1, runout_error)``;
* runout and RBSD: the KS statistics as they are;
* polygons: ``|inside_p - p / 100|``: too few field stops inside means the simulated deposit is
  too small or misplaced, too many that it is too spread out;
* count and volume: ``min(1, |diff|)``.

Default weights (:data:`DEFAULT_WEIGHTS`): 1 for c.o.g., runout KS, runout error per run
(when the inventory has release points), count and volume, 1/3 for
each of the 50, 80 and 95 % polygons (together the spread weighs as much as the centre of
gravity: a set that puts the deposit in the right place but too narrow, or too wide, loses as
much as one that misplaces it) and 1 for the RBSD. Criteria that are NaN are left out and the
weights of the others renormalised. Ties go to the first set in the table.

Cross-validation (:func:`cross_validate`): the field runs are split into folds (a label per
release point and per field stop); for every fold the sweep is calibrated on the others and its
best set scored on the fold left out, so that the held-out scores say how well the calibrated
model predicts runs it has not seen, next to how well it fits those it has.

Parallelism: the sets run one after another by default, and each simulate() call already uses
every core through numba's threads (pieces spread over the threads). A thread pool over sets
would have the sets fight over the same cores and gain nothing. The ``runner`` argument of
:func:`calibrate` is the hook for a distributed engine: ``runner(evaluate, sets)`` must return
an iterable of ``evaluate(set)`` results in the order of ``sets`` (``evaluate`` is a
picklable callable object, so ``client.map`` of Dask can ship it to workers).
"""

import math
import re
from dataclasses import dataclass, field, fields as dc_fields

import numpy as np

from . import density as _density
from .coverage import COEFFICIENTS, CoverageIndex, CoverageTable
from .params import Params
from .simulate import Cancelled
from .statistics import weighted_centre
from .streams import derive_seed

#: Largest number of parameter sets a sweep may have (each set is `repetitions` runs).
MAX_SETS = 10_000

#: Table parameters that can be swept per coverage class, as ``name[class]``.
TABLE_PARAMETERS = COEFFICIENTS

#: Params fields that cannot be swept (switches, not numbers).
NOT_SWEEPABLE = ("rolling", "fragmentation")

#: Density-polygon shares (%) whose field-stop share is reported.
INSIDE_PERCENTAGES = (50.0, 80.0, 95.0)

#: Weights of the normalised criteria in the combined score (see the module docstring).
DEFAULT_WEIGHTS = {
    "cog_distance_m": 1.0,
    "runout_ks": 1.0,
    "runout_error": 1.0,
    "inside_50": 1.0 / 3.0,
    "inside_80": 1.0 / 3.0,
    "inside_95": 1.0 / 3.0,
    "count_diff": 1.0,
    "volume_diff": 1.0,
    "rbsd_ks": 1.0,
}

#: Smoothing of the density polygons, in DEM cells (as rockgis:simulaterockfall).
DENSITY_BANDWIDTH_CELLS = 2.5

_TABLE_NAME = re.compile(r"^\s*(" + "|".join(COEFFICIENTS) + r")\s*\[\s*(-?\d+)\s*\]\s*$",
                         re.IGNORECASE)


# ---------------------------------------------------------------------------------------------
# The sweep

@dataclass(frozen=True)
class SweepAxis:
    """One swept parameter: ``name`` as written by the user, its ``target`` and its values.

    target: ("table", column, class code) or ("params", Params field name).
    """

    name: str
    target: tuple
    values: tuple

    @property
    def column(self):
        """A field-name-safe spelling: ``rn[1]`` -> ``rn_1``."""
        if self.target[0] == "table":
            return "{}_{}".format(self.target[1], self.target[2])
        return self.name


def _range_values(name, start, stop, step):
    if not all(math.isfinite(v) for v in (start, stop, step)):
        raise ValueError("sweep {}: start, stop and step must be finite numbers".format(name))
    if step <= 0:
        raise ValueError("sweep {}: the step must be > 0 (got {:g})".format(name, step))
    if stop < start:
        raise ValueError("sweep {}: stop {:g} is below start {:g}".format(name, stop, start))
    # The stop is included when it lies on the grid (to rounding): 0.2:0.6:0.1 -> 5 values.
    count = int(math.floor((stop - start) / step + 1e-9)) + 1
    if count > MAX_SETS:
        raise ValueError("sweep {}: {} values; at most {} sets are allowed".format(
            name, count, MAX_SETS))
    return tuple(float(round(start + k * step, 12)) for k in range(count))


def _target(name, aliases):
    match = _TABLE_NAME.match(name)
    if match:
        return ("table", match.group(1).lower(), int(match.group(2)))
    key = name.strip()
    if aliases and key.upper() in aliases:
        return ("params", aliases[key.upper()])
    names = [f.name for f in dc_fields(Params)]
    if key.lower() in names and key.lower() not in NOT_SWEEPABLE:
        return ("params", key.lower())
    known = ["{}[class]".format(c) for c in COEFFICIENTS]
    known += sorted(aliases) if aliases else [n for n in names if n not in NOT_SWEEPABLE]
    raise ValueError("sweep: unknown parameter '{}'; sweepable are {}".format(
        key, ", ".join(known)))


def parse_sweep(text, aliases=None):
    """Parse ``name:start:stop:step; name=v1,v2,...`` into a list of :class:`SweepAxis`.

    Names: ``rn[c]``, ``rt[c]``, ``friction[c]`` (c a coverage class code), a field of
    :class:`rockfall.Params` (``cone_angle_deg``) or a key of ``aliases`` (a mapping of
    upper-case names, such as the algorithm's ``CONE_ANGLE``, to Params fields). ValueError
    naming the part at fault for anything else, a parameter given twice or an empty sweep.
    """
    axes = []
    seen = {}
    for part in str(text).split(";"):
        part = part.strip()
        if not part:
            continue
        if "=" in part:
            name, _, rest = part.partition("=")
            try:
                values = tuple(float(v) for v in rest.split(",") if v.strip())
            except ValueError:
                raise ValueError("sweep '{}': the values after '=' must be numbers separated "
                                 "by commas".format(part)) from None
            if not values or not all(math.isfinite(v) for v in values):
                raise ValueError("sweep '{}': give at least one finite value".format(part))
        else:
            pieces = part.split(":")
            if len(pieces) != 4:
                raise ValueError("sweep '{}': write name:start:stop:step (such as "
                                 "rn[1]:0.2:0.6:0.1) or name=v1,v2,...".format(part))
            name = pieces[0]
            try:
                start, stop, step = (float(p) for p in pieces[1:])
            except ValueError:
                raise ValueError("sweep '{}': start, stop and step must be numbers".format(
                    part)) from None
            values = _range_values(name.strip(), start, stop, step)
        target = _target(name, aliases)
        if target in seen:
            raise ValueError("sweep: '{}' and '{}' set the same parameter".format(
                seen[target], name.strip()))
        seen[target] = name.strip()
        axes.append(SweepAxis(name.strip(), target, values))
    if not axes:
        raise ValueError("sweep: no parameter ranges given (such as rn[1]:0.2:0.6:0.1)")
    n = int(np.prod([len(a.values) for a in axes]))
    if n > MAX_SETS:
        raise ValueError("sweep: {} parameter sets; at most {} are allowed (use larger steps)"
                         .format(n, MAX_SETS))
    return axes


def parameter_grid(axes):
    """Every combination of the axes' values: a list of tuples (last axis fastest)."""
    import itertools

    return list(itertools.product(*[a.values for a in axes]))


def apply_set(axes, values, params, table):
    """(Params, CoverageTable) of one parameter set; ValueError naming the parameter at fault.

    Raises for a class that is not in the table, and for values the model refuses (an rn
    above 1, a negative cone angle...): :func:`calibrate` applies every set before running any.
    """
    p_values = dict(params.__dict__)
    cols = {column: getattr(table, column).copy() for column in COEFFICIENTS}
    for axis, value in zip(axes, values):
        if axis.target[0] == "table":
            _kind, column, code = axis.target
            try:
                pos = table.index_of(code)
            except ValueError as err:
                raise ValueError("sweep {}: {}".format(axis.name, err)) from None
            cols[column][pos] = value
        else:
            name = axis.target[1]
            p_values[name] = int(round(value)) if name == "max_fragments" else float(value)
    try:
        new_params = Params(**p_values).validate()
        new_table = table.replaced(**cols)
    except ValueError as err:
        shown = ", ".join("{}={:g}".format(a.name, v) for a, v in zip(axes, values))
        raise ValueError("sweep set ({}): {}".format(shown, err)) from None
    return new_params, new_table


# ---------------------------------------------------------------------------------------------
# The inventory and the criteria

@dataclass
class Inventory:
    """Field stopping points (m, the DEM's CRS) with their volumes (m3) when known, and the
    source_id of the release point each came from when known (a field experiment)."""

    x: np.ndarray
    y: np.ndarray
    volume: np.ndarray = None
    source_id: np.ndarray = None

    def __post_init__(self):
        self.x = np.asarray(self.x, dtype=np.float64).ravel()
        self.y = np.asarray(self.y, dtype=np.float64).ravel()
        if self.x.size == 0 or self.x.size != self.y.size:
            raise ValueError("inventory: it needs at least one stopping point with x and y")
        if not (np.all(np.isfinite(self.x)) and np.all(np.isfinite(self.y))):
            raise ValueError("inventory: coordinates must be finite numbers")
        if self.volume is not None:
            v = np.asarray(self.volume, dtype=np.float64).ravel()
            if v.size != self.x.size:
                raise ValueError("inventory: one volume per point is needed ({} != {})".format(
                    v.size, self.x.size))
            if not np.all(np.isfinite(v)) or np.any(v <= 0):
                raise ValueError("inventory: volumes must be finite and > 0 m3")
            self.volume = v
        if self.source_id is not None:
            sid = np.asarray(self.source_id, dtype=np.float64).ravel()
            if sid.size != self.x.size:
                raise ValueError("inventory: one release point per stop is needed ({} != {})"
                                 .format(sid.size, self.x.size))
            if not np.all(np.isfinite(sid)) or np.any(sid != np.round(sid)):
                raise ValueError("inventory: the release points (source ids) must be whole "
                                 "numbers")
            self.source_id = sid.astype(np.int64)

    def subset(self, mask):
        """The stops where ``mask`` is true, with their volumes and release points."""
        return Inventory(self.x[mask], self.y[mask],
                         None if self.volume is None else self.volume[mask],
                         None if self.source_id is None else self.source_id[mask])

    def __len__(self):
        return int(self.x.size)


def ks_statistic(a, b):
    """Two-sample Kolmogorov-Smirnov statistic sup |F_a - F_b| (0-1); NaN if one is empty."""
    a = np.sort(np.asarray(a, dtype=np.float64).ravel())
    b = np.sort(np.asarray(b, dtype=np.float64).ravel())
    if a.size == 0 or b.size == 0:
        return float("nan")
    grid = np.concatenate([a, b])
    fa = np.searchsorted(a, grid, side="right") / a.size
    fb = np.searchsorted(b, grid, side="right") / b.size
    return float(np.max(np.abs(fa - fb)))


def inside_shares(sim_x, sim_y, field_x, field_y, cell, bandwidth,
                  percentages=INSIDE_PERCENTAGES):
    """Share (0-1) of the field points inside each simulated density region, and the
    (grid, DensityLevels) the regions come from. Regions: rockfall.density.density_regions of
    the simulated points (counts), ``cell`` and ``bandwidth`` in metres."""
    grid, _dens, levels = _density.density_regions(sim_x, sim_y, None, cell, bandwidth,
                                                   percentages)
    row, col = grid.cell_index(field_x, field_y)
    lab = np.full(row.shape, _density.OUTSIDE, dtype=np.int64)
    ok = row >= 0
    lab[ok] = levels.levels[row[ok], col[ok]]
    shares = {}
    for i, p in enumerate(levels.percentages):
        shares[float(p)] = float(np.mean((lab >= 0) & (lab <= i)))
    return shares, grid, levels


@dataclass
class Scores:
    """Raw criteria and the combined score of one parameter set (see the module docstring)."""

    raw: dict
    normalised: dict
    score: float
    stopped: int = 0
    extra: dict = field(default_factory=dict)


def criterion_names(percentages=INSIDE_PERCENTAGES):
    """Column names of the raw criteria, in table order."""
    return (["cog_distance_m", "runout_ks", "runout_error"]
            + ["inside_{:g}".format(p) for p in percentages]
            + ["count_diff", "volume_diff", "rbsd_ks"])


def runout_error(stops_list, inventory, releases):
    """The ``runout_error`` criterion (module docstring): NaN without the inventory's release
    points, or when none of its release points is among ``releases`` (a Releases)."""
    if inventory.source_id is None or releases is None:
        return float("nan")
    where = {}
    for sid, x, y in zip(releases.source_id.tolist(), releases.x.tolist(),
                         releases.y.tolist()):
        where.setdefault(int(sid), (x, y))
    sim_sid = np.concatenate([s["source_id"][s["status"] == 0] for s in stops_list])
    sim_runout = np.concatenate([s["runout_m"][s["status"] == 0] for s in stops_list])
    errors = []
    for sid, fx, fy in zip(inventory.source_id.tolist(), inventory.x, inventory.y):
        if sid not in where:
            continue
        own = math.hypot(fx - where[sid][0], fy - where[sid][1])
        mine = sim_runout[sim_sid == sid]
        if own > 0.0:
            errors.append(abs(float(np.median(mine)) - own) / own if mine.size else 1.0)
    return float(np.median(errors)) if errors else float("nan")


def score_stops(stops_list, inventory, release_xy, cell, bandwidth=None, weights=None,
                percentages=INSIDE_PERCENTAGES, releases=None):
    """Score the runs of one set (a list of result.stops dicts) against ``inventory``.

    release_xy: the release centroid (m) runouts are measured from. cell: density grid cell
    (m; the DEM's); bandwidth: Gaussian smoothing (m; default DENSITY_BANDWIDTH_CELLS cells).
    releases: the Releases of the runs (for ``runout_error``, with an inventory that knows
    its release points). Only blocks with status ``stopped`` count as deposits. Returns
    :class:`Scores`.
    """
    if bandwidth is None:
        bandwidth = DENSITY_BANDWIDTH_CELLS * cell
    w_all = dict(DEFAULT_WEIGHTS)
    if weights:
        unknown = set(weights) - set(w_all) - {"inside_{:g}".format(p) for p in percentages}
        if unknown:
            raise ValueError("weights: unknown criteria {}".format(", ".join(sorted(unknown))))
        w_all.update(weights)
    runs = len(stops_list)
    keep = [s["status"] == 0 for s in stops_list]
    sx = np.concatenate([s["x"][k] for s, k in zip(stops_list, keep)])
    sy = np.concatenate([s["y"][k] for s, k in zip(stops_list, keep)])
    sv = np.concatenate([s["volume_m3"][k] for s, k in zip(stops_list, keep)])
    fx, fy, fv = inventory.x, inventory.y, inventory.volume
    has_volume = fv is not None
    rx, ry = release_xy
    names = criterion_names(percentages)
    raw = {n: float("nan") for n in names}
    field_w = fv if has_volume else np.ones(fx.size)
    field_runout = np.hypot(fx - rx, fy - ry)
    ref_length = float(np.dot(field_w, field_runout) / field_w.sum())
    extra = {"field_cog": weighted_centre(fx, fy, field_w), "ref_length_m": ref_length,
             "sim_cog": None}
    if sx.size:
        sim_w = sv if has_volume else np.ones(sx.size)
        cog = weighted_centre(sx, sy, sim_w)
        extra["sim_cog"] = cog
        raw["cog_distance_m"] = math.hypot(cog[0] - extra["field_cog"][0],
                                           cog[1] - extra["field_cog"][1])
        raw["runout_ks"] = ks_statistic(np.hypot(sx - rx, sy - ry), field_runout)
        shares, _g, _l = inside_shares(sx, sy, fx, fy, cell, bandwidth, percentages)
        for p, share in shares.items():
            raw["inside_{:g}".format(p)] = share
        if has_volume:
            raw["rbsd_ks"] = ks_statistic(np.log10(sv), np.log10(fv))
    counted = sv >= fv.min() * (1 - 1e-9) if has_volume else np.ones(sv.size, dtype=bool)
    raw["runout_error"] = runout_error(stops_list, inventory, releases)
    raw["count_diff"] = (counted.sum() / runs - fx.size) / fx.size
    if has_volume:
        raw["volume_diff"] = (sv.sum() / runs - fv.sum()) / fv.sum()
    norm = normalise(raw, ref_length, percentages)
    score = combine(norm, w_all)
    return Scores(raw, norm, score, int(sx.size), extra)


def normalise(raw, ref_length, percentages=INSIDE_PERCENTAGES):
    """The normalised criteria (0 = perfect match) of the raw ones (module docstring)."""
    norm = {}
    for name, value in raw.items():
        if name == "cog_distance_m":
            norm[name] = value / ref_length if ref_length > 0 else float("nan")
        elif name.startswith("inside_"):
            norm[name] = abs(value - float(name[7:]) / 100.0)
        elif name in ("count_diff", "volume_diff", "runout_error"):
            norm[name] = value if math.isnan(value) else min(1.0, abs(value))
        else:
            norm[name] = value
    if math.isnan(norm.get("cog_distance_m", 0.0)) and not math.isnan(raw["count_diff"]):
        # Nothing stopped on the DEM: no deposit to compare, the worst score on position.
        for name in ["cog_distance_m", "runout_ks"] + ["inside_{:g}".format(p)
                                                       for p in percentages]:
            norm[name] = 1.0
    return norm


def combine(norm, weights):
    """Weighted mean of the non-NaN normalised criteria (weights renormalised)."""
    num = den = 0.0
    for name, value in norm.items():
        w = float(weights.get(name, 0.0))
        if w > 0 and not math.isnan(value):
            num += w * value
            den += w
    return num / den if den > 0 else float("nan")


# ---------------------------------------------------------------------------------------------
# Running the sweep

class SetEvaluator:
    """Runs and scores one parameter set; picklable (for a distributed ``runner``).

    Called with (index, values) it returns (index, Scores, stops of its runs or None).
    ``releases``: a rockfall.Releases, or a picklable callable seed -> Releases (an IBSD
    assigned anew in every run).
    """

    def __init__(self, terrain, releases, axes, params, table, inventory, release_xy,
                 repetitions, seed, coverage=None, default_class=None, weights=None,
                 percentages=INSIDE_PERCENTAGES, keep_stops=False, threads=None,
                 cell=None, bandwidth=None):
        self.terrain = terrain
        self.releases = releases
        self.axes = axes
        self.params = params
        self.table = table
        self.inventory = inventory
        self.release_xy = release_xy
        self.repetitions = int(repetitions)
        self.seed = int(seed)
        self.coverage = coverage
        self.default_class = default_class
        self.weights = weights
        self.percentages = tuple(percentages)
        self.keep_stops = keep_stops
        self.threads = threads
        self.cell = float(cell if cell is not None else max(terrain.cell_w, terrain.cell_h))
        self.bandwidth = bandwidth

    def releases_for(self, seed_r):
        return self.releases(seed_r) if callable(self.releases) else self.releases

    def __call__(self, item):
        from .simulate import simulate

        index, values = item
        params, table = apply_set(self.axes, values, self.params, self.table)
        stops = []
        first = None
        for r in range(self.repetitions):
            seed_r = derive_seed(self.seed, r)
            releases = self.releases_for(seed_r)
            first = releases if first is None else first
            result = simulate(self.terrain, releases, params, coverage=self.coverage,
                              table=table, seed=seed_r, threads=self.threads,
                              default_class=self.default_class)
            stops.append(result.stops)
        # the release points' positions (for runout_error) are those of every run
        scores = score_stops(stops, self.inventory, self.release_xy, self.cell,
                             self.bandwidth, self.weights, self.percentages, first)
        return index, scores, (stops if self.keep_stops else None)


def serial_runner(evaluate, items):
    """The default runner: the sets one after another (lazily, so progress and cancel work
    between sets); every simulate() call uses all cores through numba threads."""
    return map(evaluate, items)


@dataclass
class CalibrationResult:
    """The table of every set and the best one.

    axes: the SweepAxis list; rows: one dict per set (``set`` 1-based, the swept values by
    axis column, the raw criteria, ``score``), in grid order; best: index into rows;
    best_params / best_table: the model inputs of the best set; best_stops: its runs' stops;
    best_scores: its Scores (extra: centres of gravity, reference length); columns: the
    table's column names; release_xy: where runouts were measured from.
    """

    axes: list
    rows: list
    best: int
    best_params: Params
    best_table: CoverageTable
    best_stops: list
    best_scores: Scores
    columns: list
    release_xy: tuple = None

    @property
    def best_row(self):
        return self.rows[self.best]


def release_centroid(releases):
    """Volume-weighted centroid (x, y) of released blocks (a rockfall.Releases)."""
    return weighted_centre(releases.x, releases.y, releases.volume)


def index_coverage(coverage, table, default_class):
    """A coverage raster as the CoverageIndex of ``table`` (mapped once for every run of a
    sweep: its sets change coefficients, not classes); None and an index as they are."""
    if coverage is None or isinstance(coverage, CoverageIndex):
        return coverage
    return (CoverageTable.default() if table is None else table).indexed(
        coverage, default_class=default_class)


def calibrate(terrain, releases, inventory, sweep, params=None, table=None, coverage=None,
              default_class=None, repetitions=1, seed=1, weights=None,
              percentages=INSIDE_PERCENTAGES, runner=None, progress=None, threads=None,
              aliases=None, release_xy=None):
    """Run every parameter set of ``sweep`` and score it against ``inventory``.

    terrain, coverage, default_class, threads: as rockfall.simulate. releases: a Releases or a
    picklable callable seed -> Releases. inventory: :class:`Inventory`. sweep: the text of
    :func:`parse_sweep` or a list of SweepAxis. params / table: the values of everything not
    swept (defaults: Params(), paper Table 1). repetitions, seed: runs per set and the base
    seed (derive_seed(seed, r) for run r). weights: overrides of DEFAULT_WEIGHTS. runner: see
    the module docstring. progress: callable(fraction) between sets; returning True cancels
    (raises rockfall.Cancelled). release_xy: where runouts are measured from (default: the
    volume-weighted release centroid of the seed's first run). Returns CalibrationResult.
    """
    params = Params() if params is None else params
    params.validate()
    table = CoverageTable.default() if table is None else table
    axes = parse_sweep(sweep, aliases) if isinstance(sweep, str) else list(sweep)
    if int(repetitions) < 1:
        raise ValueError("repetitions: at least one run per set is needed")
    sets = parameter_grid(axes)
    for values in sets:            # every set checked before any work
        apply_set(axes, values, params, table)
    coverage = index_coverage(coverage, table, default_class)
    first = releases(derive_seed(seed, 0)) if callable(releases) else releases
    if release_xy is None:
        release_xy = release_centroid(first)
    evaluate = SetEvaluator(terrain, releases, axes, params, table, inventory, release_xy,
                            repetitions, seed, coverage, default_class, weights, percentages,
                            False, threads)
    runner = serial_runner if runner is None else runner
    names = criterion_names(percentages)
    columns = ["set"] + [a.column for a in axes] + names + ["score"]
    rows = [None] * len(sets)
    done = 0
    for index, scores, _stops in runner(evaluate, list(enumerate(sets))):
        row = {"set": index + 1}
        row.update({a.column: v for a, v in zip(axes, sets[index])})
        row.update(scores.raw)
        row["score"] = scores.score
        rows[index] = row
        done += 1
        if progress is not None and progress(done / len(sets)):
            raise Cancelled()
    finite = [i for i, r in enumerate(rows) if not math.isnan(r["score"])]
    if not finite:
        raise ValueError("calibration: no parameter set could be scored (no block stopped "
                         "on the DEM in any set)")
    best = min(finite, key=lambda i: (rows[i]["score"], i))
    keep = SetEvaluator(terrain, releases, axes, params, table, inventory, release_xy,
                        repetitions, seed, coverage, default_class, weights, percentages,
                        True, threads)
    _i, best_scores, best_stops = keep((best, sets[best]))
    best_params, best_table = apply_set(axes, sets[best], params, table)
    return CalibrationResult(axes, rows, best, best_params, best_table, best_stops,
                             best_scores, columns, tuple(release_xy))


@dataclass
class SweepEdge:
    """A swept parameter whose best value is the smallest or largest of its values, where the
    model would accept a value one step further out: the score may still improve beyond the
    sweep (the best set is the best of the sets run, not necessarily near the optimum).

    axis: the SweepAxis; value: its best value; side: "smallest" or "largest"; beyond: the
    value one step (the spacing of its two outermost values) further out."""

    axis: SweepAxis
    value: float
    side: str
    beyond: float

    def message(self):
        return ("{} = {:g} is the {} value of its sweep and {:g} would be accepted: the "
                "score may improve beyond it; widen the sweep past {:g}".format(
                    self.axis.name, self.value, self.side, self.beyond, self.value))


def sweep_edges(result):
    """The :class:`SweepEdge` list of a CalibrationResult: every axis of two or more values
    whose best value is its smallest or its largest, unless the value one step further out is
    one the model refuses (apply_set raises: a friction variation of 0 swept from 0 up, an rn
    of 1 swept up to 1), where the edge is the parameter's own bound."""
    best = result.best_row
    out = []
    for axis in result.axes:
        values = sorted(set(float(v) for v in axis.values))
        if len(values) < 2:
            continue
        value = float(best[axis.column])
        if value == values[0]:
            side, beyond = "smallest", values[0] - (values[1] - values[0])
        elif value == values[-1]:
            side, beyond = "largest", values[-1] + (values[-1] - values[-2])
        else:
            continue
        beyond = float(round(beyond, 12))
        try:
            apply_set([axis], [beyond], result.best_params, result.best_table)
        except ValueError:
            continue
        out.append(SweepEdge(axis, value, side, beyond))
    return out


# ---------------------------------------------------------------------------------------------
# Cross-validation

def _take_sources(releases, source_ids):
    """The released blocks of ``releases`` (a Releases) whose source_id is in source_ids."""
    from .releases import Releases

    keep = np.isin(releases.source_id, np.asarray(source_ids, dtype=np.int64))
    return Releases(releases.x[keep], releases.y[keep], releases.height[keep],
                    releases.volume[keep], releases.vx[keep], releases.vy[keep],
                    releases.vz[keep], releases.source_id[keep])


class SourceSubset:
    """A callable seed -> Releases (an IBSD assigned anew for every seed) restricted to some
    release points; picklable like the callable it wraps."""

    def __init__(self, releases, source_ids):
        self.releases = releases
        self.source_ids = np.asarray(source_ids, dtype=np.int64)

    def __call__(self, seed):
        return _take_sources(self.releases(seed), self.source_ids)


def subset_releases(releases, source_ids):
    """``releases`` (a Releases or a callable seed -> Releases) restricted to the release
    points ``source_ids``; ValueError when none of its blocks comes from them."""
    if callable(releases):
        out = SourceSubset(releases, source_ids)
        probe = out(0)
    else:
        out = probe = _take_sources(releases, source_ids)
    if len(probe) == 0:
        raise ValueError("releases: no block comes from the release points {}".format(
            ", ".join(str(int(s)) for s in source_ids)))
    return out


@dataclass
class FoldResult:
    """One fold of a cross-validation: its label, the calibration on the other folds
    (``train``: a CalibrationResult) and the scores of its best set on this fold
    (``test``: Scores), with the release points and field stops on either side."""

    fold: float
    train: CalibrationResult
    test: Scores
    train_sources: int
    test_sources: int
    train_stops: int
    test_stops: int


def cross_validate(terrain, releases, inventory, sweep, source_folds, inventory_folds,
                   progress=None, **kwargs):
    """Calibrate on all folds but one and score the best set on the fold left out, for every
    fold: a list of :class:`FoldResult`, in the order of the fold labels.

    source_folds: release point source_id -> fold label (a mapping); inventory_folds: one
    label per field stop (the labels are numbers: the field's values). Every fold must have
    release points and field stops, and there must be at least two folds. kwargs: those of
    :func:`calibrate` (params, table, coverage, default_class, repetitions, seed, weights,
    percentages, runner, threads, aliases). progress: callable(fraction) over all folds;
    returning True cancels (rockfall.Cancelled).
    """
    inventory_folds = np.asarray(inventory_folds, dtype=np.float64).ravel()
    if inventory_folds.size != len(inventory):
        raise ValueError("cross-validation: one fold label per field stop is needed ({} != "
                         "{})".format(inventory_folds.size, len(inventory)))
    if not np.all(np.isfinite(inventory_folds)):
        raise ValueError("cross-validation: every field stop needs a fold label (some are "
                         "empty or not numbers)")
    labels = sorted(set(float(v) for v in source_folds.values()) | set(inventory_folds.tolist()))
    if len(labels) < 2:
        raise ValueError("cross-validation: at least two folds are needed (found {})".format(
            ", ".join("{:g}".format(v) for v in labels) or "none"))
    sources = np.array(sorted(source_folds), dtype=np.int64)
    source_label = np.array([float(source_folds[s]) for s in sources])
    for label in labels:
        if not np.any(source_label == label):
            raise ValueError("cross-validation: fold {:g} has field stops but no release "
                             "points".format(label))
        if not np.any(inventory_folds == label):
            raise ValueError("cross-validation: fold {:g} has release points but no field "
                             "stops".format(label))
    axes = (parse_sweep(sweep, kwargs.get("aliases")) if isinstance(sweep, str)
            else list(sweep))
    options = {k: v for k, v in kwargs.items() if k not in ("aliases", "release_xy")}
    options["coverage"] = index_coverage(options.get("coverage"), options.get("table"),
                                         options.get("default_class"))
    percentages = options.get("percentages", INSIDE_PERCENTAGES)
    out = []
    for k, label in enumerate(labels):
        def fold_progress(fraction, k=k):
            return progress is not None and progress((k + fraction) / len(labels))

        train_ids = sources[source_label != label]
        test_ids = sources[source_label == label]
        train_rel = subset_releases(releases, train_ids)
        test_rel = subset_releases(releases, test_ids)
        held = inventory_folds == label

        train = calibrate(terrain, train_rel, inventory.subset(~held), axes,
                          progress=fold_progress,
                          **options)
        first = test_rel(derive_seed(options.get("seed", 1), 0)) if callable(test_rel) \
            else test_rel
        evaluate = SetEvaluator(terrain, test_rel, [], train.best_params, train.best_table,
                                inventory.subset(held), release_centroid(first),
                                options.get("repetitions", 1), options.get("seed", 1),
                                options.get("coverage"), options.get("default_class"),
                                options.get("weights"), percentages, False,
                                options.get("threads"))
        # no axes: the best set is already applied to best_params / best_table
        _i, test_scores, _stops = evaluate((train.best, ()))
        out.append(FoldResult(label, train, test_scores, int(train_ids.size),
                              int(test_ids.size), int((~held).sum()), int(held.sum())))
        if progress is not None and progress((k + 1) / len(labels)):
            raise Cancelled()
    return out


def fold_summary(folds):
    """criterion -> (median over folds of the training score, of the held-out score), for the
    combined score and every raw criterion (NaN criteria left out)."""
    names = ["score"] + list(folds[0].test.raw)
    out = {}
    for name in names:
        def values(side):
            vals = [f.train.best_row[name] if side == "train" else
                    (f.test.score if name == "score" else f.test.raw[name]) for f in folds]
            vals = [v for v in vals if not math.isnan(v)]
            return float(np.median(vals)) if vals else float("nan")
        out[name] = (values("train"), values("test"))
    return out
