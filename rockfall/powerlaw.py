"""Least-squares fit of the fragment-volume power law, Eq. 5 of Matas et al. (2017).

P_i = c V^-b, where P_i is the relative cumulative frequency: the share of fragments whose
volume is at least V (the paper's Fig. 4). Taking logarithms, log10 P = log10 c - b log10 V is
a straight line; c and b follow from ordinary least squares on the empirical cumulative
distribution, as the paper does to back-analyse b and c from field data. QGIS-free (numpy).

Consistency with the sampler (Eq. 6, V = (c / R)^(1/b), R uniform in (0, 1]): for v >= c^(1/b),
P(V >= v) = P(R <= c v^-b) = c v^-b, so a fit on fragments drawn by Eq. 6 recovers c and b.
"""

from dataclasses import dataclass

import numpy as np

#: Fewest distinct volumes a fit accepts (a line through fewer points says nothing).
MIN_DISTINCT_VOLUMES = 3


@dataclass(frozen=True)
class PowerLawFit:
    """c and b of P = c V^-b, R2 of the fit in log-log space, and what was fitted.

    ``n``: blocks used; ``n_points``: distinct volumes (points of the cumulative curve);
    ``v_min``/``v_max``: volume range used (m3).
    """

    c: float
    b: float
    r2: float
    n: int
    n_points: int
    v_min: float
    v_max: float

    def predict(self, volume):
        """Relative cumulative frequency c V^-b at ``volume`` (m3)."""
        return self.c * np.power(np.asarray(volume, dtype=np.float64), -self.b)


def cumulative_frequency(volumes):
    """Empirical relative cumulative frequency of Eq. 5.

    Returns (v, p): the distinct volumes ascending and, for each, the share of blocks with a
    volume of at least v (so p[0] = 1).
    """
    v = np.asarray(volumes, dtype=np.float64).ravel()
    values, counts = np.unique(v, return_counts=True)
    n_ge = np.cumsum(counts[::-1])[::-1]
    return values, n_ge / float(v.size) if v.size else np.empty(0)


def fit_power_law(volumes, v_min=None, v_max=None):
    """Fit P = c V^-b to fragment ``volumes`` (m3) by least squares in log10-log10 space.

    The cumulative frequency is computed over all blocks; ``v_min``/``v_max`` (m3, optional)
    then restrict the points of the curve that enter the fit (for example to leave out a
    censored range of small fragments that were not measured). ValueError for volumes that are
    not positive finite numbers or fewer than ``MIN_DISTINCT_VOLUMES`` distinct volumes.
    """
    v = np.asarray(volumes, dtype=np.float64).ravel()
    if v.size == 0:
        raise ValueError("no volumes to fit a power law to")
    if not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise ValueError("volumes must be positive finite numbers (smallest {})"
                         .format(np.nanmin(v) if np.any(np.isfinite(v)) else v[0]))
    values, p = cumulative_frequency(v)
    keep = np.ones(values.size, dtype=bool)
    if v_min is not None:
        keep &= values >= v_min
    if v_max is not None:
        keep &= values <= v_max
    values, p = values[keep], p[keep]
    if values.size < MIN_DISTINCT_VOLUMES:
        raise ValueError("a power-law fit needs at least {} distinct volumes (got {})"
                         .format(MIN_DISTINCT_VOLUMES, values.size))
    lx = np.log10(values)
    ly = np.log10(p)
    slope, intercept = np.polyfit(lx, ly, 1)
    resid = ly - (intercept + slope * lx)
    ss_tot = float(np.sum((ly - ly.mean()) ** 2))
    r2 = 1.0 - float(np.sum(resid ** 2)) / ss_tot if ss_tot > 0 else float("nan")
    n_used = int(np.sum((v >= values[0]) & (v <= values[-1])))
    return PowerLawFit(c=float(10.0 ** intercept), b=float(-slope), r2=r2, n=n_used,
                       n_points=int(values.size), v_min=float(values[0]),
                       v_max=float(values[-1]))
