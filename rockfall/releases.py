"""Released blocks: one entry per block, and the IBSD assignment to release points."""
import numpy as np

from .streams import uniform


class Releases:
    """Blocks to release.

    x, y: release position (m, the DEM's CRS); height: release height above ground (m, >= 0);
    volume: m3 (> 0); vx, vy, vz: initial velocity (m/s, default 0); source_id: the release
    point each block comes from (default: its index).
    """

    def __init__(self, x, y, height, volume, vx=None, vy=None, vz=None, source_id=None):
        x = np.atleast_1d(np.asarray(x, dtype=np.float64))
        n = x.size

        def arr(v, name, default=0.0):
            if v is None:
                return np.full(n, default, dtype=np.float64)
            a = np.asarray(v, dtype=np.float64)
            a = np.full(n, float(a)) if a.ndim == 0 else a.ravel()
            if a.size != n:
                raise ValueError(f"releases: {name} has {a.size} values for {n} blocks")
            if not np.all(np.isfinite(a)):
                bad = np.flatnonzero(~np.isfinite(a))[:5]
                raise ValueError(f"releases: {name} is not a finite number for block(s) "
                                 + ", ".join(map(str, bad)))
            return np.ascontiguousarray(a)

        self.x = arr(x, "x")
        self.y = arr(y, "y")
        self.height = arr(height, "height")
        self.volume = arr(volume, "volume")
        self.vx = arr(vx, "vx")
        self.vy = arr(vy, "vy")
        self.vz = arr(vz, "vz")
        if source_id is None:
            self.source_id = np.arange(n, dtype=np.int64)
        else:
            self.source_id = np.ascontiguousarray(np.asarray(source_id, dtype=np.int64).ravel())
            if self.source_id.size != n:
                raise ValueError(f"releases: source_id has {self.source_id.size} values "
                                 f"for {n} blocks")
        bad = np.flatnonzero(self.volume <= 0)
        if bad.size:
            raise ValueError("releases: volume must be > 0 m3; block(s) "
                             + ", ".join(map(str, bad[:10])) + f" have {self.volume[bad[0]]:g}")
        bad = np.flatnonzero(self.height < 0)
        if bad.size:
            raise ValueError("releases: release height must be >= 0 m; block(s) "
                             + ", ".join(map(str, bad[:10])) + f" have {self.height[bad[0]]:g}")

    def __len__(self):
        return int(self.x.size)

    #: the per-block arrays, in the constructor's order
    FIELDS = ("x", "y", "height", "volume", "vx", "vy", "vz", "source_id")

    def subset(self, index):
        """The blocks ``index`` (an integer array) as Releases of their own."""
        return Releases(*(getattr(self, name)[index] for name in self.FIELDS))

    @property
    def total_volume(self):
        return float(self.volume.sum())

    @classmethod
    def from_sources(cls, x, y, height, volume, n_blocks, vx=None, vy=None, vz=None,
                     source_id=None):
        """Each release point releases n_blocks blocks of its own volume."""
        n_blocks = np.asarray(n_blocks, dtype=np.int64).ravel()
        x = np.asarray(x, dtype=np.float64).ravel()
        if n_blocks.size == 1:
            n_blocks = np.full(x.size, int(n_blocks[0]))
        if np.any(n_blocks < 1):
            bad = np.flatnonzero(n_blocks < 1)
            raise ValueError("releases: the number of blocks must be >= 1; release point(s) "
                             + ", ".join(map(str, bad[:10])) + f" have {n_blocks[bad[0]]}")
        rep = np.repeat(np.arange(x.size), n_blocks)
        sid = np.arange(x.size) if source_id is None else np.asarray(source_id).ravel()

        def take(v):
            if v is None:
                return None
            a = np.asarray(v, dtype=np.float64)
            return np.full(rep.size, float(a)) if a.ndim == 0 else a.ravel()[rep]

        return cls(x[rep], np.asarray(y, dtype=np.float64).ravel()[rep], take(height),
                   take(volume), take(vx), take(vy), take(vz), sid[rep])

    @classmethod
    def from_ibsd(cls, volumes, x, y, height, seed, vx=None, vy=None, vz=None, source_id=None):
        """Assign each IBSD block to a release point at random, anew for every seed (paper
        section 4.1). The draw for block k depends only on (seed, k)."""
        volumes = np.asarray(volumes, dtype=np.float64).ravel()
        if volumes.size == 0:
            raise ValueError("IBSD: the block size distribution is empty")
        bad = np.flatnonzero(~np.isfinite(volumes) | (volumes <= 0))
        if bad.size:
            raise ValueError("IBSD: block volumes must be positive numbers (m3); entries "
                             + ", ".join(map(str, bad[:10])) + f" have {volumes[bad[0]]:g}")
        x = np.asarray(x, dtype=np.float64).ravel()
        if x.size == 0:
            raise ValueError("IBSD: there are no release points to assign blocks to")
        u = uniform(np.uint64(int(seed) & 0xFFFFFFFFFFFFFFFF), 0x1B5D,
                    np.arange(volumes.size, dtype=np.uint64))
        pick = np.minimum((u * x.size).astype(np.int64), x.size - 1)
        sid = np.arange(x.size) if source_id is None else np.asarray(source_id).ravel()

        def take(v):
            if v is None:
                return None
            a = np.asarray(v, dtype=np.float64)
            return np.full(pick.size, float(a)) if a.ndim == 0 else a.ravel()[pick]

        return cls(x[pick], np.asarray(y, dtype=np.float64).ravel()[pick], take(height),
                   volumes, take(vx), take(vy), take(vz), sid[pick])


class PointReleases:
    """The blocks of release points that each release ``n_blocks`` blocks of their own
    volume (``Releases.from_sources``), held per point: a run of many blocks from few
    points (a regional run) then holds no array per block. Block ids run point by point, as
    in ``Releases.from_sources``, whose Releases ``subset`` gives for any block ids.

    len() is the number of blocks; ``points`` the points as Releases (one block each);
    ``first`` the id of every point's first block.
    """

    FIELDS = Releases.FIELDS

    def __init__(self, x, y, height, volume, n_blocks, vx=None, vy=None, vz=None,
                 source_id=None):
        n_blocks = np.asarray(n_blocks, dtype=np.int64).ravel()
        x = np.atleast_1d(np.asarray(x, dtype=np.float64)).ravel()
        if n_blocks.size == 1:
            n_blocks = np.full(x.size, int(n_blocks[0]))
        if n_blocks.size != x.size:
            raise ValueError(f"releases: n_blocks has {n_blocks.size} values for {x.size} "
                             "release points")
        if np.any(n_blocks < 1):
            bad = np.flatnonzero(n_blocks < 1)
            raise ValueError("releases: the number of blocks must be >= 1; release point(s) "
                             + ", ".join(map(str, bad[:10])) + f" have {n_blocks[bad[0]]}")
        try:
            self.points = Releases(x, y, height, volume, vx, vy, vz, source_id)
        except ValueError as err:
            raise ValueError(str(err).replace("block(s)", "release point(s)")
                             .replace(" blocks", " release points")) from None
        self.n_blocks = n_blocks
        self.first = np.concatenate(([0], np.cumsum(n_blocks)[:-1])).astype(np.int64)
        self._n = int(n_blocks.sum())

    def __len__(self):
        return self._n

    @property
    def total_volume(self):
        return float(np.dot(self.points.volume, self.n_blocks.astype(np.float64)))

    def point_of(self, index):
        """The release point of every block id in ``index``."""
        return np.searchsorted(self.first, np.asarray(index, np.int64), side="right") - 1

    def subset(self, index):
        """The blocks ``index`` as Releases (the same values as from_sources' subset)."""
        return self.points.subset(self.point_of(index))

    @property
    def source_id(self):
        """source_id by block id, without an array per block: index it with block ids."""
        return _ByBlock(self, self.points.source_id)


class _ByBlock:
    """A per-point array indexed by block ids (PointReleases)."""

    def __init__(self, releases, per_point):
        self.releases = releases
        self.per_point = per_point

    def __getitem__(self, index):
        return self.per_point[self.releases.point_of(index)]

    def __array__(self, *args, **kwargs):
        # not a sequence of every block (that is what it avoids): index it with block ids
        raise TypeError("PointReleases.source_id: index it with block ids")
