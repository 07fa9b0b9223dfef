"""Where an algorithm's time goes: the wall time of its named phases, in the order they
happen, reported in one line of the log (and read back by ``make bench``)."""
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
