"""A slow, plain-Python reference of the kernel's bouncing model (no rolling, no breakage).

Written independently of rockfall.kernel: Python integers for the counter-based random
draws, scipy's brentq for the contacts, the bilinear patch from its textbook formula. Used
as an oracle on small cases only.
"""
import math

from scipy.optimize import brentq

MASK = (1 << 64) - 1


def mix64(z):
    z = (z + 0x9E3779B97F4A7C15) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def uniform(seed, root, piece, impact, purpose, k):
    h = mix64(seed & MASK)
    h = mix64(h ^ root)
    h = mix64(h ^ piece)
    h = mix64(h ^ (impact * 8 + purpose))
    h = mix64(h ^ k)
    return (h >> 11) / 2.0 ** 53


def bilinear(terrain, x, y):
    """(h, dh/dx, dh/dy) or None outside the cell-centre domain."""
    u = (x - terrain.x_min) / terrain.cell_w - 0.5
    v = (terrain.y_max - y) / terrain.cell_h - 0.5
    rows, cols = terrain.shape
    if not (0 <= u <= cols - 1 and 0 <= v <= rows - 1):
        return None
    j, i = min(int(u), cols - 2), min(int(v), rows - 2)
    a, b = u - j, v - i
    z = terrain.dem
    h = (z[i, j] * (1 - a) * (1 - b) + z[i, j + 1] * a * (1 - b) + z[i + 1, j] * (1 - a) * b
         + z[i + 1, j + 1] * a * b)
    dhdu = (z[i, j + 1] - z[i, j]) * (1 - b) + (z[i + 1, j + 1] - z[i + 1, j]) * b
    dhdv = (z[i + 1, j] - z[i, j]) * (1 - a) + (z[i + 1, j + 1] - z[i, j + 1]) * a
    return h, dhdu / terrain.cell_w, -dhdv / terrain.cell_h


def bounce(terrain, x, y, z, vx, vy, vz, rn0, rt0, variation, vstop, seed, root,
           g=9.81, max_impacts=1000, tol=1e-9):
    """Propagate one block; returns (x, y, z, impacts, status) with status 0 stopped,
    1 left the DEM."""
    impacts = 0
    cell = min(terrain.cell_w, terrain.cell_h)
    while impacts < max_impacts:
        def f(t):
            s = bilinear(terrain, x + vx * t, y + vy * t)
            return (z + vz * t - 0.5 * g * t * t) - (s[0] if s else -1e9)
        # sample finely along the parabola for the first sign change
        t0, f0 = 0.0, max(f(0.0), 0.0)
        while True:
            sp = math.sqrt(vx * vx + vy * vy + (vz - g * t0) ** 2)
            dt = min(0.02 * cell / (sp + 1e-9), math.sqrt(2 * 0.02 * cell / g))
            t1 = t0 + dt
            if bilinear(terrain, x + vx * t1, y + vy * t1) is None:
                return x + vx * t0, y + vy * t0, z + vz * t0 - 0.5 * g * t0 * t0, impacts, 1
            f1 = f(t1)
            if f1 <= 0:
                lo = t0
                if f0 <= 0:
                    # leaving the ground: start the search just after lift-off
                    lo = 1e-9
                    if f(lo) <= 0:
                        tc = t0
                        break
                tc = brentq(f, lo, t1, xtol=1e-14)
                break
            t0, f0 = t1, f1
        x, y = x + vx * tc, y + vy * tc
        vz = vz - g * tc
        h, gx, gy = bilinear(terrain, x, y)
        z = h
        impacts += 1
        norm = math.sqrt(gx * gx + gy * gy + 1)
        n = (-gx / norm, -gy / norm, 1 / norm)
        vn = vx * n[0] + vy * n[1] + vz * n[2]
        vn = min(vn, 0.0)
        t = (vx - vn * n[0], vy - vn * n[1], vz - vn * n[2])
        rn = rn0 * (1 + variation * (2 * uniform(seed, root, 0, impacts, 0, 0) - 1))
        rt = rt0 * (1 + variation * (2 * uniform(seed, root, 0, impacts, 1, 0) - 1))
        rn, rt = min(rn, 1.0), min(rt, 1.0)
        vx, vy, vz = (-rn * vn * n[0] + rt * t[0], -rn * vn * n[1] + rt * t[1],
                      -rn * vn * n[2] + rt * t[2])
        if math.sqrt(vx * vx + vy * vy + vz * vz) < vstop:
            return x, y, z, impacts, 0
    return x, y, z, impacts, 2
