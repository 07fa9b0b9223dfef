#!/usr/bin/env python3
"""Where the kernel's time goes, by numba function, under ``perf``.

numba's machine code has no symbols that perf can read. This script compiles the kernels
afresh (into a temporary numba cache: kernels loaded from a cache keep no module to name their
functions), runs a case several times, then writes ``/tmp/perf-<pid>.map``, the file in which
perf looks up the names of code generated at run time::

    perf record -F 2000 -o /tmp/kernel.perf /usr/bin/python3 tests/bench/profile_kernel.py
    perf report -i /tmp/kernel.perf --no-children --sort sym

Cases (``--case``): ``event``, the 10,000 m3 event of the example site with fragmentation
(rolling on, the paper's Table 1); ``plane``, 2,000 blocks rolling down a 3 km plane with 2 cm
of height noise (contact steps, take-offs and landings); ``yardstick``, the slope of
../shared/bench/minimal_loop.py with pure bouncing. One thread by default, so that the
samples of one run are not split between threads. The compile (a minute or two) is in the
profile too: read the kernel's functions against each other, not against the total.
"""
import argparse
import os
import sys
import tempfile
import time


def _case(name, rf, threads):
    """A callable running the case once."""
    import kernel as bench  # tests/bench/kernel.py, beside this script (on sys.path)

    if name == "event":
        _rf, terr, cov, xs, ys, vols, table = bench.example_site()
        rel = rf.Releases.from_ibsd(vols, xs, ys, 20.0, seed=1)
        params = rf.Params()
        return (lambda: rf.simulate(terr, rel, params, coverage=cov, table=table, seed=1,
                                    threads=threads))
    if name == "plane":
        return lambda: bench.contact_cost(rf, 0.02, threads=threads, repeats=1)
    dem = bench.yardstick_slope(bench.ROOT.parent / "shared" / "bench" / "minimal_loop.py")
    return lambda: bench.kernel_on_slope(rf, dem, 20000, threads)


def kernel_symbols():
    """(address, size, name) of every compiled function of the kernels' dispatchers."""
    from numba.core.registry import CPUDispatcher

    found = set()
    seen = set()
    for module_name, module in list(sys.modules.items()):
        if "rockfall" not in module_name:
            continue
        for attr in dir(module):
            dispatcher = getattr(module, attr, None)
            if not isinstance(dispatcher, CPUDispatcher) or id(dispatcher) in seen:
                continue
            seen.add(id(dispatcher))
            for cres in dispatcher.overloads.values():
                library = cres.library
                module_ir = getattr(library, "_final_module", None)
                if module_ir is None:
                    continue
                for function in module_ir.functions:
                    if function.is_declaration:
                        continue
                    address = library.get_pointer_to_function(function.name)
                    if address:
                        found.add((address, function.name))
    ordered = sorted(found)
    return [(address, (ordered[k + 1][0] - address) if k + 1 < len(ordered) else 0x10000,
             name) for k, (address, name) in enumerate(ordered)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", choices=("event", "plane", "yardstick"), default="event")
    parser.add_argument("--runs", type=int, default=4)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="rockgis_profile_cache_")
    import kernel as bench

    rf = bench.load_model()
    run = _case(args.case, rf, args.threads)
    for k in range(args.runs + 1):
        started = time.perf_counter()
        run()
        phase = "with the compile" if k == 0 else "compiled"
        print("run {} ({}): {:.2f} s".format(k, phase, time.perf_counter() - started),
              flush=True)
    symbols = kernel_symbols()
    path = "/tmp/perf-{}.map".format(os.getpid())
    with open(path, "w", encoding="ascii") as out:
        for address, size, name in symbols:
            out.write("{:x} {:x} {}\n".format(address, size, name))
    print("{} kernel functions named in {}".format(len(symbols), path))


if __name__ == "__main__":
    main()
