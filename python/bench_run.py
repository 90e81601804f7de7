#!/usr/bin/env python3
"""In-process timing of eou.run on a long synthetic well (a benchmark, not a test).

    PYTHONPATH=build/python python3 python/bench_run.py [STATIONS] [REPEATS]

Splits the time into numpy -> eou.Survey (input conversion and checks), the engine (WellRun,
GIL released) and engine buffers -> numpy arrays (output conversion); best of REPEATS. With
pandas installed, also Result.to_pandas() (the 27 columns of `eou run`).
"""
import sys
import time

import numpy as np

import eou

n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
md = np.linspace(0.0, 6000.0, n)                       # m
inc = np.clip((md - 500.0) / 2500.0, 0.0, 1.0) * 85.0  # build to 85 deg
azi = (30.0 + 40.0 * np.clip((md - 2000.0) / 3000.0, 0.0, 1.0)) % 360.0
model = eou.load_model("models/iscwsa-mwd-rev5.yaml")

def timed(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


best = None
for _ in range(repeats):
    t0 = time.perf_counter()
    s = eou.Survey(md, inc, azi, latitude=60, gravity=9.80665, btotal=50000, dip=72,
                   declination=-4, convergence=0)
    t1 = time.perf_counter()
    r = eou.run(model, s, sigma=2.0)
    t2 = time.perf_counter()
    row = (t1 - t0, r.timing["engine_s"], r.timing["convert_s"], t2 - t1)
    best = row if best is None or row[3] + row[0] < best[3] + best[0] else best
conv_in, engine, conv_out, run_total = best
print(f"{n} stations, {len(model.terms)} terms ({model.short_name}), best of {repeats}")
print(f"  numpy -> Survey   {conv_in * 1e3:9.2f} ms")
print(f"  engine            {engine * 1e3:9.2f} ms  ({engine / n * 1e9:.0f} ns/station)")
print(f"  result -> numpy   {conv_out * 1e3:9.2f} ms")
print(f"  eou.run total     {run_total * 1e3:9.2f} ms")
try:
    import pandas  # noqa: F401
    best_pd = min(timed(r.to_pandas) for _ in range(repeats))
    print(f"  to_pandas()       {best_pd * 1e3:9.2f} ms")
except ImportError:
    print("  to_pandas()       (pandas not installed)")
