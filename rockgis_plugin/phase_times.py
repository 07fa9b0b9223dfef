"""Where an algorithm's time goes: the wall time of its named phases, in the order they
happen, reported in one line of the log (and read back by ``make bench``)."""
import os
import time

#: The log line's first words (tests/bench/kernel.py finds the line by them).
PREFIX = "Time by phase:"


class PhaseTimes:
    """Laps of one run: ``lap(name)`` closes the phase that began at the previous lap (or at
    construction) and names it; a name given twice adds up."""

    def __init__(self):
        self._start = self._last = time.perf_counter()
        self.phases = {}

    def lap(self, name):
        now = time.perf_counter()
        self.phases[name] = self.phases.get(name, 0.0) + (now - self._last)
        self._last = now

    def total(self):
        return time.perf_counter() - self._start

    def text(self, detail=None):
        """One log line: every phase and its seconds, then the total; ``detail``: extra
        parts (name -> seconds) said in brackets after the phase of that name."""
        detail = detail or {}
        parts = []
        for name, seconds in self.phases.items():
            extra = detail.get(name)
            parts.append("{} {:.2f} s{}".format(
                name, seconds, " ({})".format(", ".join(
                    "{} {:.2f} s".format(k, v) for k, v in extra.items())) if extra else ""))
        return "{} {}; total {:.2f} s.".format(PREFIX, "; ".join(parts), self.total())


#: The environment variable that asks for the process clock line (``make bench`` sets it).
CLOCK_ENV = "ROCKGIS_PROCESS_CLOCK"

#: The first words of the process clock line.
CLOCK_PREFIX = "Process clock:"

#: Moments of this process (name -> seconds since the epoch, time.time()), in the order they
#: happened: when the plugin began loading, when its provider was registered, when an
#: algorithm began and ended. A parent that started the process (qgis_process) and saw it end
#: places them between its own clock readings: start-up, plugin load, exit.
MARKS = {}


def mark(name):
    """Note the moment ``name`` (the latest one of a name given twice)."""
    MARKS.pop(name, None)
    MARKS[name] = time.time()


def clock_line():
    """The process clock line (``Process clock: name=seconds; ...``, seconds since the epoch)
    when CLOCK_ENV is set, else None."""
    if not os.environ.get(CLOCK_ENV):
        return None
    return "{} {}.".format(CLOCK_PREFIX, "; ".join(
        "{}={:.6f}".format(name, when) for name, when in MARKS.items()))


def parse_clock_line(line):
    """{name: seconds since the epoch} of a process clock line (clock_line)."""
    body = line[len(CLOCK_PREFIX):].strip().rstrip(".")
    marks = {}
    for part in body.split(";"):
        name, _sep, when = part.strip().rpartition("=")
        if name:
            marks[name] = float(when)
    return marks


def parse_text(line):
    """(phases, details, total) of a "Time by phase" line (PhaseTimes.text): phase name ->
    seconds in order, phase name -> {part: seconds} of the bracketed parts, and the total."""
    body = line[len(PREFIX):].strip().rstrip(".")
    phases, details, total = {}, {}, None
    for part in body.split("; "):
        name, seconds, extra = _phase(part)
        if name == "total":
            total = seconds
            continue
        phases[name] = seconds
        if extra:
            details[name] = dict(_phase(p)[:2] for p in extra.split(", "))
    return phases, details, total


def _phase(text):
    """(name, seconds, bracketed text or None) of ``name 1.23 s (...)``."""
    extra = None
    if text.endswith(")") and " (" in text:
        text, extra = text[:-1].split(" (", 1)
    name, seconds, _unit = text.rsplit(" ", 2)
    return name, float(seconds), extra
