"""Throughput of distributed runs: blocks per second per core, and the speed-up from 1 to 2
Dask workers (LocalCluster processes, one thread each) on this machine.

    /usr/bin/python3 tests/bench/scaling.py [--blocks 100000] [--repeat 2]

Workload: a 2 m DEM of 400 x 250 cells (a 30-degree slope of 240 m onto a gentle run-out,
with bumps), blocks of 0.5-30 m3 released 10 m above the top of the slope, with and without
fragmentation (paper defaults except E_threshold 400 kJ, so that blocks do break). The kernel
is compiled (and the workers' cache warmed) before anything is timed; each figure is the
best of --repeat runs. Results are checked to be identical to the local run.
"""
import argparse
import json
import os
import sys
import time

import numpy as np


def _package():
    """The repository as package ``rockgis`` (as the tests load it), without sys.path."""
    from kernel import load_model  # tests/bench/kernel.py, beside this script
    load_model()


def workload(n, fragmentation, seed=11):
    from rockgis.rockfall import Params, Releases, Terrain
    rows, cols, cell = 400, 250, 2.0
    rng = np.random.default_rng(seed)
    y = (np.arange(rows) + 0.5) * cell
    x = (np.arange(cols) + 0.5) * cell
    drop = np.where(y < 240.0, -y * np.tan(np.radians(30.0)),
                    -240.0 * np.tan(np.radians(30.0)) - (y - 240.0) * 0.08)
    dem = 800.0 + drop[:, None] + 0.8 * np.sin(x[None, :] / 7.0) * np.cos(y[:, None] / 5.0)
    dem += rng.normal(0.0, 0.05, dem.shape)
    terr = Terrain(dem, 0.0, rows * cell, cell, cell)
    rx = rng.uniform(50.0, 450.0, n)
    ry = terr.y_max - rng.uniform(6.0, 20.0, n)
    rel = Releases(rx, ry, 10.0, rng.uniform(0.5, 30.0, n))
    params = Params(fragmentation=fragmentation, energy_threshold_kj=400.0)
    return terr, rel, params


def best(fn, repeat):
    times = []
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--blocks", type=int, default=100000)
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    _package()
    import distributed

    from rockgis.rockfall import simulate
    from rockgis.rockfall.distributed import simulate_distributed

    report = {"cores": os.cpu_count(), "blocks": args.blocks, "cases": {}}
    clusters = {}
    for n_workers in (1, 2):
        cluster = distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1,
                                           processes=True, dashboard_address=":0")
        clusters[n_workers] = (cluster, distributed.Client(cluster))
    try:
        for frag in (False, True):
            # fragmentation makes about 50 pieces a block here: fewer blocks, similar work
            n_blocks = args.blocks // 10 if frag else args.blocks
            terr, rel, params = workload(n_blocks, frag)
            simulate(terr, rel, params, seed=1, threads=1)          # compile
            t_local, local = best(lambda: simulate(terr, rel, params, seed=1, threads=1),
                                  args.repeat)
            case = {"blocks": n_blocks, "final_pieces": int(local.summary["final_blocks"]),
                    "local_1_thread_s": t_local,
                    "local_blocks_per_s_per_core": n_blocks / t_local}
            for n_workers, (_cluster, client) in clusters.items():
                def dask_run(client=client, n_workers=n_workers):
                    return simulate_distributed(terr, rel, params, seed=1, client=client,
                                                tasks=4 * n_workers)
                dask_run()                                              # warm the workers
                t_dask, res = best(dask_run, args.repeat)
                for key in local.stops:
                    assert np.array_equal(res.stops[key], local.stops[key]), key
                assert np.array_equal(res.passage, local.passage)
                case[f"dask_{n_workers}_workers_s"] = t_dask
                case[f"dask_{n_workers}_blocks_per_s_per_core"] = (
                    n_blocks / t_dask / n_workers)
            case["speedup_1_to_2_workers"] = (case["dask_1_workers_s"]
                                              / case["dask_2_workers_s"])
            report["cases"]["fragmentation" if frag else "no_fragmentation"] = case
    finally:
        for cluster, client in clusters.values():
            client.close()
            cluster.close()
    json.dump(report, sys.stdout, indent=2)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
