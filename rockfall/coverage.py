"""Land cover: the class raster on the DEM grid and the restitution / friction table.

Default table: the paper's Table 1 (Matas et al. 2017) with class codes 1 forest,
2 talus deposit, 3 bare rock. The rolling friction coefficients go beyond the paper (which
has no rolling): they are Coulomb coefficients of the contact phase, typical of the values
lumped-mass codes use for these surfaces, and meant to be calibrated.

Terrain roughness (beyond the paper, optional): the columns rg70, rg20, rg10 give the heights
(m) of the obstacles a block meets in 70, 20 and 10 % of its impacts (Rockyfor3D's inputs,
Dorren 2016); docs/model.md, "Terrain roughness", says how the kernel uses them. A table
without them, or with them all 0, simulates as a table without roughness, bit for bit.

Protection forest (beyond the paper, optional): the columns stems_per_ha (trees per hectare),
dbh_cm (their mean diameter at breast height) and dbh_std_cm (its standard deviation) describe
a class's stand the way foresters have it (rockfall.forest; docs/model.md, "Protection
forest"). A table without them, or with no stems, simulates as one without trees, bit for bit.
"""
import csv
import math

import numpy as np

#: The columns of a coverage table, in order: the one spelling that readers, writers, help
#: texts and the calibration use (friction may be left out when read).
COLUMNS = ("class", "name", "rn", "rt", "friction")
#: The optional terrain-roughness columns (m): obstacle heights met in 70, 20, 10 % of impacts.
ROUGHNESS = ("rg70", "rg20", "rg10")
#: How often an impact meets each of them (the order of ROUGHNESS).
ROUGHNESS_SHARES = (0.70, 0.20, 0.10)
#: The optional stand columns: stems per hectare, mean DBH (cm), its standard deviation (cm).
FOREST = ("stems_per_ha", "dbh_cm", "dbh_std_cm")
#: Their largest credible values (a denser or thicker stand is refused as a typo): trees per
#: hectare, cm, cm.
FOREST_LIMITS = {"stems_per_ha": 2000.0, "dbh_cm": 200.0, "dbh_std_cm": 200.0}
#: The per-class coefficients (what rockgis:calibrate can sweep per class).
COEFFICIENTS = COLUMNS[2:] + ROUGHNESS + FOREST
#: The optional columns (0 when absent).
OPTIONAL = ROUGHNESS + FOREST
#: The columns a table must have (friction has a default, roughness is 0 without).
REQUIRED = COLUMNS[:4]

#: Column separators of a coverage table, as error messages name them.
_SEPARATORS = {",": "commas", ";": "semicolons", "\t": "tabs"}


def _delimiter(header_line):
    """The separator of a table from its header line: the first of comma, semicolon, tab that
    gives the required columns; failing that, the one that splits the line into most fields
    (so that the error names the columns as the user will see them)."""
    required = REQUIRED
    best, best_count = ",", 0
    for delimiter in _SEPARATORS:
        fields = [f.strip().lower() for f in next(csv.reader([header_line],
                                                             delimiter=delimiter))]
        if all(c in fields for c in required):
            return delimiter
        if len(fields) > best_count:
            best, best_count = delimiter, len(fields)
    return best


class CoverageTable:
    """class code -> name, rn, rt, friction. Arrays are indexed by table position."""

    def __init__(self, codes, names, rn, rt, friction, rg70=None, rg20=None, rg10=None,
                 stems_per_ha=None, dbh_cm=None, dbh_std_cm=None):
        self.codes = np.asarray(codes, dtype=np.int64)
        self.names = [str(n) for n in names]
        self.rn = np.asarray(rn, dtype=np.float64)
        self.rt = np.asarray(rt, dtype=np.float64)
        self.friction = np.asarray(friction, dtype=np.float64)
        n = self.codes.size
        for col, values in zip(OPTIONAL, (rg70, rg20, rg10, stems_per_ha, dbh_cm, dbh_std_cm)):
            setattr(self, col, np.zeros(n) if values is None
                    else np.asarray(values, dtype=np.float64))
        if n == 0:
            raise ValueError("coverage table: it has no classes")
        if not (len(self.names) == self.rn.size == self.rt.size == self.friction.size == n
                and all(getattr(self, col).size == n for col in OPTIONAL)):
            raise ValueError("coverage table: columns of different lengths")
        seen = {}
        for k, code in enumerate(self.codes):
            if int(code) in seen:
                raise ValueError(f"coverage table: class {int(code)} appears twice")
            seen[int(code)] = k
            for col, arr in (("rn", self.rn), ("rt", self.rt)):
                if not (0.0 <= arr[k] <= 1.0):
                    raise ValueError(f"coverage table: class {int(code)} ({self.names[k]}): "
                                     f"{col} = {arr[k]} is outside [0, 1]")
            if not (self.friction[k] >= 0.0 and math.isfinite(self.friction[k])):
                raise ValueError(f"coverage table: class {int(code)} ({self.names[k]}): "
                                 f"friction = {self.friction[k]} must be >= 0")
            for col in ROUGHNESS:
                value = getattr(self, col)[k]
                if not (value >= 0.0 and math.isfinite(value)):
                    raise ValueError(f"coverage table: class {int(code)} ({self.names[k]}): "
                                     f"{col} = {value} must be a height >= 0 m")
            for col in FOREST:
                message = forest_value_error(col, getattr(self, col)[k])
                if message:
                    raise ValueError(f"coverage table: class {int(code)} ({self.names[k]}): "
                                     f"{message}")
            if self.stems_per_ha[k] > 0.0 and not self.dbh_cm[k] > 0.0:
                raise ValueError(f"coverage table: class {int(code)} ({self.names[k]}): "
                                 f"stems_per_ha = {self.stems_per_ha[k]:g} needs a dbh_cm "
                                 f"above 0 (the trunks' mean diameter)")
        self._index = seen

    @property
    def has_roughness(self):
        """True when some class has an obstacle height above 0 (the kernel's roughness on)."""
        return bool(any(np.any(getattr(self, col) > 0.0) for col in ROUGHNESS))

    @property
    def has_forest(self):
        """True when some class has stems (the kernel's trees on)."""
        return bool(np.any(self.stems_per_ha > 0.0))

    @property
    def columns(self):
        """The columns this table is written with: COLUMNS, ROUGHNESS when it has any, FOREST
        when it has stems."""
        return (COLUMNS + (ROUGHNESS if self.has_roughness else ())
                + (FOREST if self.has_forest else ()))

    def roughness(self):
        """The obstacle heights (m) as one (classes, 3) C-contiguous array, ROUGHNESS order."""
        return np.ascontiguousarray(np.stack([getattr(self, col) for col in ROUGHNESS],
                                             axis=1))

    def to_dict(self):
        """The constructor's arguments (arrays), to rebuild the table elsewhere (a worker)."""
        out = {"codes": self.codes, "names": self.names}
        out.update({col: getattr(self, col) for col in COEFFICIENTS})
        return out

    def replaced(self, **columns):
        """A copy with some coefficient columns replaced (arrays by column name)."""
        args = self.to_dict()
        for col, values in columns.items():
            if col not in COEFFICIENTS:
                raise ValueError(f"coverage table: no coefficient column '{col}'")
            args[col] = values
        return CoverageTable(**args)

    @classmethod
    def default(cls):
        """The paper's Table 1, with rolling friction beyond the paper."""
        return cls([1, 2, 3], ["forest", "talus deposit", "bare rock"],
                   [0.20, 0.37, 0.52], [0.40, 0.50, 0.70], [0.45, 0.40, 0.35])

    @classmethod
    def from_csv(cls, path):
        """Read a CSV with header class,name,rn,rt,friction (friction optional).

        The columns may be separated by commas, semicolons or tabs (the header line tells
        which: the separator that gives the required columns). With semicolons or tabs, the
        usual choice where the decimal separator is a comma, numbers may have a decimal comma
        ("0,37"). Errors name the file, the separator it was read with, the line and the
        column at fault.
        """
        path = str(path)
        try:
            handle = open(path, newline="", encoding="utf-8-sig")
        except OSError as exc:
            raise ValueError(f"coverage table {path}: cannot be read ({exc.strerror})") from exc
        with handle:
            first = handle.readline()
            if not first.strip():
                raise ValueError(f"coverage table {path}: the file is empty")
            delimiter = _delimiter(first)
            where = f"coverage table {path} (read as separated by {_SEPARATORS[delimiter]})"
            handle.seek(0)
            reader = csv.reader(handle, delimiter=delimiter)
            header = [h.strip().lower() for h in next(reader)]
            missing = [c for c in REQUIRED if c not in header]
            if missing:
                raise ValueError(f"{where}, line 1: missing column(s) "
                                 f"{', '.join(missing)}; the header must be "
                                 f"{','.join(COLUMNS)} (or the same separated by ';' or tabs)")
            idx = {c: header.index(c) for c in COLUMNS + OPTIONAL if c in header}
            codes, names, rn, rt, fr = [], [], [], [], []
            rough = {col: [] for col in OPTIONAL}
            default_friction = dict(zip(cls.default().codes.tolist(),
                                        cls.default().friction.tolist()))
            first_line = {}
            for row in reader:
                line = reader.line_num
                if not row or all(not c.strip() for c in row):
                    continue
                if len(row) < len(header):
                    raise ValueError(f"{where}, line {line}: expected "
                                     f"{len(header)} columns, found {len(row)}")

                def number(col, kind=float, row=row, line=line):
                    text = row[idx[col]].strip()
                    # a decimal comma, where commas do not separate the columns
                    parsed = (text.replace(",", ".", 1) if delimiter != ","
                              and text.count(",") == 1 and "." not in text else text)
                    try:
                        value = kind(parsed)
                    except ValueError:
                        raise ValueError(f"{where}, line {line}, column "
                                         f"'{col}': '{text}' is not a number") from None
                    if kind is float and not math.isfinite(value):
                        raise ValueError(f"{where}, line {line}, column "
                                         f"'{col}': '{text}' is not a finite number")
                    return value

                code = number("class", int)
                if code in first_line:
                    raise ValueError(f"{where}, line {line}, column 'class': "
                                     f"class {code} already defined on line {first_line[code]}")
                first_line[code] = line
                r_n, r_t = number("rn"), number("rt")
                for col, val in (("rn", r_n), ("rt", r_t)):
                    if not 0.0 <= val <= 1.0:
                        raise ValueError(f"{where}, line {line}, column '{col}': "
                                         f"{val} is outside [0, 1]")
                if "friction" in idx and row[idx["friction"]].strip():
                    f = number("friction")
                    if f < 0:
                        raise ValueError(f"{where}, line {line}, column "
                                         f"'friction': {f} must be >= 0")
                else:
                    f = default_friction.get(code, 0.5)
                for col in ROUGHNESS:
                    height = (number(col) if col in idx and row[idx[col]].strip() else 0.0)
                    if height < 0:
                        raise ValueError(f"{where}, line {line}, column '{col}': "
                                         f"{height} must be a height >= 0 m")
                    rough[col].append(height)
                for col in FOREST:
                    value = (number(col) if col in idx and row[idx[col]].strip() else 0.0)
                    message = forest_value_error(col, value)
                    if message:
                        raise ValueError(f"{where}, line {line}, column '{col}': {message}")
                    rough[col].append(value)
                codes.append(code)
                names.append(row[idx["name"]].strip())
                rn.append(r_n)
                rt.append(r_t)
                fr.append(f)
        if not codes:
            raise ValueError(f"{where}: no classes below the header")
        return cls(codes, names, rn, rt, fr, **rough)

    def rows(self):
        """The table as one dict a class, keyed by :attr:`columns` (class int, name str, the
        coefficients float): what a CSV writer or a report needs."""
        coefficients = self.columns[2:]
        return [dict({"class": int(c), "name": str(n)},
                     **{col: float(getattr(self, col)[k]) for col in coefficients})
                for k, (c, n) in enumerate(zip(self.codes, self.names))]

    def __len__(self):
        return int(self.codes.size)

    def index_of(self, code):
        """Table position of a class code; ValueError naming the class when absent."""
        try:
            return self._index[int(code)]
        except KeyError:
            raise ValueError(f"coverage class {int(code)} is not in the coverage table "
                             f"(classes there: {', '.join(str(c) for c in self.codes)})") from None

    def index_raster(self, classes, valid=None, default_class=None):
        """Map a class raster to table positions (int32), checking every class is known.

        `valid` (bool array) marks cells that have coverage data; the others get
        `default_class`. Raises ValueError listing all classes missing from the table.
        """
        classes = np.asarray(classes)
        if valid is None:
            valid = np.ones(classes.shape, dtype=bool)
        if np.issubdtype(classes.dtype, np.floating):
            finite = np.isfinite(classes)
            valid = valid & finite
            vals = classes[valid]
            if vals.size and np.any(vals != np.round(vals)):
                bad = np.unique(vals[vals != np.round(vals)])[:5]
                raise ValueError("coverage raster: classes must be integers, found "
                                 + ", ".join(f"{v:g}" for v in bad))
            classes = np.where(finite, classes, 0).astype(np.int64)
        else:
            classes = classes.astype(np.int64)
        lut_codes = np.asarray(self.codes, dtype=np.int64)
        lo, hi = (int(classes.min()), int(classes.max())) if classes.size else (0, 0)
        # class codes in a short range (the usual case): the classes present by a bincount,
        # the positions by a look-up table, each in one pass; else by sorting
        short = hi - lo < max(1 << 16, classes.size // 4)
        if short:
            present = np.flatnonzero(np.bincount((classes[valid] - lo).ravel(),
                                                 minlength=hi - lo + 1)) + lo
        else:
            present = np.unique(classes[valid])
        missing = [int(c) for c in present if int(c) not in self._index]
        if missing:
            raise ValueError("coverage raster: class(es) " + ", ".join(map(str, missing))
                             + " are not in the coverage table (classes there: "
                             + ", ".join(str(c) for c in self.codes) + ")")
        if short:
            lut = np.zeros(hi - lo + 1, dtype=np.int32)
            inside = (lut_codes >= lo) & (lut_codes <= hi)
            lut[lut_codes[inside] - lo] = np.flatnonzero(inside)
            out = lut[classes - lo]
        else:
            out = np.empty(classes.shape, dtype=np.int32)
            order = np.argsort(lut_codes)
            pos = np.searchsorted(lut_codes[order], classes)
            pos = np.clip(pos, 0, len(lut_codes) - 1)
            out[...] = order[pos]
        if not valid.all():
            if default_class is None:
                raise ValueError("coverage raster: some DEM cells have no coverage class and "
                                 "no default class is given")
            out[~valid] = self.index_of(default_class)
        return np.ascontiguousarray(out)

    def indexed(self, classes, valid=None, default_class=None):
        """The :class:`CoverageIndex` of a class raster (index_raster, with its checks): what
        simulate() takes instead of the raster, so that runs sharing one (repetitions,
        batches, the sets of a calibration, which change coefficients, not classes) map it
        once."""
        return CoverageIndex(self.index_raster(classes, valid=valid,
                                               default_class=default_class),
                             tuple(int(c) for c in self.codes),
                             None if default_class is None else int(default_class))


class CoverageIndex:
    """A coverage raster mapped to the positions of a table's classes (CoverageTable.indexed).

    positions: int32 array, each cell's row in the table; codes: the table's class codes, in
    order, the positions refer to; default_class: the class uncovered cells got (or None).
    Valid for any table with the same codes in the same order (coefficients may differ)."""

    def __init__(self, positions, codes, default_class=None):
        self.positions = positions
        self.codes = tuple(codes)
        self.default_class = default_class

    @property
    def shape(self):
        return self.positions.shape

    def for_table(self, table, shape, default_class=None):
        """The positions, for ``table`` on a DEM of ``shape``; ValueError when the index was
        made for other classes, another grid or another default class."""
        codes = tuple(int(c) for c in table.codes)
        if codes != self.codes:
            raise ValueError("coverage index: made for the classes {} of a coverage table, "
                             "but this table has {}; index the raster with this table"
                             .format(list(self.codes), list(codes)))
        if tuple(self.shape) != tuple(shape):
            raise ValueError(f"coverage raster: shape {self.shape} differs from the DEM's "
                             f"{tuple(shape)}; resample it onto the DEM grid first")
        if default_class is not None and self.default_class is not None \
                and int(default_class) != self.default_class:
            raise ValueError("coverage index: made with default class {}, asked for {}"
                             .format(self.default_class, int(default_class)))
        return self.positions


def forest_value_error(column, value):
    """What is wrong with a stand value of `column` (FOREST), or "" (a number from 0 to its
    FOREST_LIMITS value)."""
    limit = FOREST_LIMITS[column]
    unit = "trees per hectare" if column == "stems_per_ha" else "cm"
    if not (math.isfinite(value) and 0.0 <= value <= limit):
        return (f"{column} = {value:g} is outside 0-{limit:g} {unit}"
                + (" (a denser or thicker stand than any forest)" if value > limit else ""))
    return ""
