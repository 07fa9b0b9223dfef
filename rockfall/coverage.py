"""Land cover: the class raster on the DEM grid and the restitution / friction table.

Default table: the paper's Table 1 (Matas et al. 2017) with class codes 1 forest,
2 talus deposit, 3 bare rock. The rolling friction coefficients go beyond the paper (which
has no rolling): they are Coulomb coefficients of the contact phase, typical of the values
lumped-mass codes use for these surfaces, and meant to be calibrated.
"""
import csv
import math

import numpy as np

#: The columns of a coverage table, in order: the one spelling that readers, writers, help
#: texts and the calibration use (friction may be left out when read).
COLUMNS = ("class", "name", "rn", "rt", "friction")
#: The per-class coefficients among them (what rockgis:calibrate can sweep per class).
COEFFICIENTS = COLUMNS[2:]
#: The columns a table must have (friction has a default).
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

    def __init__(self, codes, names, rn, rt, friction):
        self.codes = np.asarray(codes, dtype=np.int64)
        self.names = [str(n) for n in names]
        self.rn = np.asarray(rn, dtype=np.float64)
        self.rt = np.asarray(rt, dtype=np.float64)
        self.friction = np.asarray(friction, dtype=np.float64)
        n = self.codes.size
        if n == 0:
            raise ValueError("coverage table: it has no classes")
        if not (len(self.names) == self.rn.size == self.rt.size == self.friction.size == n):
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
        self._index = seen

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
            idx = {c: header.index(c) for c in COLUMNS if c in header}
            codes, names, rn, rt, fr = [], [], [], [], []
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
                codes.append(code)
                names.append(row[idx["name"]].strip())
                rn.append(r_n)
                rt.append(r_t)
                fr.append(f)
        if not codes:
            raise ValueError(f"{where}: no classes below the header")
        return cls(codes, names, rn, rt, fr)

    def rows(self):
        """The table as one dict a class, keyed by COLUMNS (class int, name str, the
        coefficients float): what a CSV writer or a report needs."""
        return [dict(zip(COLUMNS, (int(c), str(n), float(rn), float(rt), float(f))))
                for c, n, rn, rt, f in zip(self.codes, self.names, self.rn, self.rt,
                                           self.friction)]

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
        present = np.unique(classes[valid])
        missing = [int(c) for c in present if int(c) not in self._index]
        if missing:
            raise ValueError("coverage raster: class(es) " + ", ".join(map(str, missing))
                             + " are not in the coverage table (classes there: "
                             + ", ".join(str(c) for c in self.codes) + ")")
        lut_codes = self.codes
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
