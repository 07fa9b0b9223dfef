"""Counter-based random numbers on the numpy side, identical to the kernel's streams.

A draw has an address (seed, key...) hashed with splitmix64, so it does not depend on the
order in which blocks are simulated (see kernel/rng.py).
"""
import numpy as np

_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)


def mix64(z):
    """splitmix64's finaliser, vectorised over uint64 arrays."""
    z = np.asarray(z, dtype=np.uint64)
    with np.errstate(over="ignore"):
        z = z + _GOLDEN
        z = (z ^ (z >> np.uint64(30))) * _M1
        z = (z ^ (z >> np.uint64(27))) * _M2
        return z ^ (z >> np.uint64(31))


def key(*parts):
    """Chain integers (or uint64 arrays) into one address."""
    h = np.uint64(0)
    for p in parts:
        h = mix64(np.asarray(h, dtype=np.uint64) ^ np.asarray(p).astype(np.uint64))
    return h


def uniform(*parts):
    """Uniform in [0, 1) at the address given by parts (53 high bits)."""
    h = key(*parts)
    return (h >> np.uint64(11)).astype(np.float64) / 9007199254740992.0


def derive_seed(seed, run):
    """Seed of repetition `run` (0-based) of a run with base seed `seed`; run 0 keeps `seed`."""
    if int(run) == 0:
        return int(seed)
    return int(key(np.uint64(int(seed) & 0xFFFFFFFFFFFFFFFF), 0x52E9, int(run)) >> np.uint64(1))
