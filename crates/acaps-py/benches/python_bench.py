"""Python overhead of acaps.simulate and the parallel speed-up of batches.

    pip install ./crates/acaps-py   # release build
    python crates/acaps-py/benches/python_bench.py [--missions N]

Overhead: the wall time of the Python call minus the core's own
`summary["stats"]["wall_time_s"]` for the same flight (medians of 300).
Speed-up: the best of 7 runs of `simulate_batch` of N missions (Mars 2007
at N entry angles) on 1 and 2 threads, and a plain Python loop. Run on an
idle machine: other processes on the cores lower the speed-up.
"""

import argparse
import os
import statistics
import time
from pathlib import Path

import acaps

ROOT = Path(__file__).resolve().parents[3]


def best(f, n=7):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--missions", type=int, default=1000)
    args = p.parse_args()
    m = acaps.Mission.from_toml(ROOT / "missions" / "mars2007.toml")
    print(f"acaps {acaps.__version__}, {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}")
    for samples in (True, False):
        py, core = [], []
        for _ in range(300):
            t0 = time.perf_counter()
            t = acaps.simulate(m, samples=samples)
            py.append(time.perf_counter() - t0)
            core.append(t.summary["stats"]["wall_time_s"])
        mp, mc = statistics.median(py), statistics.median(core)
        print(f"simulate(samples={samples}): Python call {mp * 1e6:.1f} µs, core {mc * 1e6:.1f} µs, "
              f"overhead {(mp - mc) * 1e6:.1f} µs")
    t = acaps.simulate(m)
    t0 = time.perf_counter()
    t.to_dict()
    print(f"first to_dict() (builds all {len(t.columns)} arrays): {(time.perf_counter() - t0) * 1e6:.1f} µs")
    ms = [m.replace(entry={"flight_path_angle_deg": -10.2 - 0.5 * i / args.missions}) for i in range(args.missions)]
    for samples in (False, True):
        loop = best(lambda: [acaps.simulate(x, samples=samples) for x in ms])
        one = best(lambda: acaps.simulate_batch(ms, threads=1, samples=samples))
        two = best(lambda: acaps.simulate_batch(ms, threads=2, samples=samples))
        print(f"{args.missions} missions, samples={samples}: loop {loop * 1e3:.1f} ms, batch 1 thread {one * 1e3:.1f} ms, "
              f"2 threads {two * 1e3:.1f} ms: speed-up {one / two:.2f}x (vs the loop {loop / two:.2f}x)")


if __name__ == "__main__":
    main()
