#!/usr/bin/python3
"""The experiment layer through the Python binding on threads (bench_experiment.c's cases).

  hang4      4 contraction curves of the paper's muscle (Fig. 4d-e: VPS-16, R 1.6 mm,
             h_f 0.17 mm, L 320 mm, 0 to 30 kPa in 31 points), one after another, then on
             4 threads (concurrent.futures.ThreadPoolExecutor); the results compared bit
             for bit (the wall-time keys aside).
  sweep1000  1000 blocking-force recipes (Fig. 3c), a seeded random draw of material
             (VPS-08, VPS-16, VPS-32), radius 1-4 mm, length 20-100 mm, h_f 100-300 um, at
             15 kPa, on 1 thread then on 2; failures (an Error) counted.
  overhead   the time of one call spent in Python (the options, the design, the JSON of
             the result) against the library's own time for it.

Prints CSV (case,threads,time_s,ratio,spread,failed,differ): the best of REPS runs (argv[1],
default 3) and the spread (worst / best). Run it when `uptime` is low; it reads
BUBBLECAST_LIB_DIR (the build directory with libbubblecast.so):

  BUBBLECAST_LIB_DIR=build/release /usr/bin/python3 bench/python_threads.py 3
"""

import concurrent.futures as cf
import os
import random
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))

import bubblecast as bc  # noqa: E402

WALL = {"seconds", "time_s"}


def equal(a, b):
    """Bit for bit, the wall times aside (the binding's lists are NumPy arrays)."""
    if isinstance(a, dict):
        return (isinstance(b, dict) and set(a) - WALL == set(b) - WALL and
                all(equal(a[k], b[k]) for k in a if k not in WALL))
    if isinstance(a, np.ndarray):
        return (isinstance(b, np.ndarray) and a.dtype == b.dtype and a.shape == b.shape and
                a.tobytes() == b.tobytes())
    if isinstance(a, (list, tuple)):
        return (isinstance(b, (list, tuple)) and len(a) == len(b) and
                all(equal(x, y) for x, y in zip(a, b)))
    if isinstance(a, float) and isinstance(b, float):
        return np.float64(a).tobytes() == np.float64(b).tobytes()
    return type(a) is type(b) and a == b


def same(a, b):
    """The JSON's values and the arrays, bit for bit."""
    return equal(dict(a), dict(b)) and equal(a.arrays, b.arrays)


def hang(_=None):
    return bc.rod("hang", material="VPS-16", radius="1.6mm", hf="0.17mm", length="320mm",
                  pressure="0:30kPa:31")


def recipes(n=1000, seed=20211111):
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        out.append((rng.choice(("VPS-08", "VPS-16", "VPS-32")), rng.uniform(1, 4),
                    rng.uniform(20, 100), rng.uniform(100, 300)))
    return out


def block(r):
    m, radius, length, hf = r
    try:
        res = bc.rod("block", material=m, radius="%.6fmm" % radius, length="%.6fmm" % length,
                     hf="%.6fum" % hf, pressure="15kPa")
        return res["force"][-1] if res["force"] else None, None
    except bc.Error as e:
        return None, str(e)


CPU = {}


def timed(fn, tag=None):
    """Wall time of fn(); the process's CPU time (all threads) kept under tag for the best
    run, which says whether threads cost extra work or only waited for a core."""
    c0, t0 = time.process_time(), time.perf_counter()
    v = fn()
    t, c = time.perf_counter() - t0, time.process_time() - c0
    if tag is not None and t < CPU.get(tag, (float("inf"), 0))[0]:
        CPU[tag] = (t, c)
    return t, v


def cpu_line(case, serial, threaded, threads):
    (ts, cs), (tp, cp) = CPU[serial], CPU[threaded]
    print("# %s: CPU %.3f s in a row, %.3f s on %d threads (x%.3f); cores busy on the threads: "
          "%.2f" % (case, cs, cp, threads, cp / cs, cp / tp))


def best(ts):
    return min(ts), max(ts) / min(ts)


def bench_hang4(reps):
    serial, par, differ = [], [], 0
    ref = hang()
    for _ in range(reps):
        t, a = timed(lambda: [hang() for _ in range(4)], "h1")
        serial.append(t)
        with cf.ThreadPoolExecutor(4) as ex:
            t, b = timed(lambda: list(ex.map(hang, range(4))), "h4")
        par.append(t)
        differ += sum(not same(x, ref) for x in a + b)
    s, ss = best(serial)
    p, ps = best(par)
    print("hang4,1,%.4f,1.000,spread %.2f,," % (s, ss))
    print("hang4,4,%.4f,%.3f,spread %.2f,failed 0,differ %d" % (p, s / p, ps, differ))
    cpu_line("hang4", "h1", "h4", 4)
    return s / p


def bench_sweep(reps):
    rs = recipes()
    one, two = [], []
    for _ in range(reps):
        t, a = timed(lambda: [block(r) for r in rs], "s1")
        one.append(t)
        with cf.ThreadPoolExecutor(2) as ex:
            t, b = timed(lambda: list(ex.map(block, rs, chunksize=8)), "s2")
        two.append(t)
    failed = sum(1 for f, e in a if e is not None)
    differ = sum(1 for x, y in zip(a, b) if x[0] != y[0])
    s, ss = best(one)
    p, ps = best(two)
    print("sweep1000,1,%.4f,1.000,spread %.2f,failed %d," % (s, ss, failed))
    print("sweep1000,2,%.4f,%.3f,spread %.2f,failed %d,differ %d" % (p, s / p, ps, failed, differ))
    cpu_line("sweep1000", "s1", "s2", 2)
    for (m, radius, length, hf), (f, e) in list(zip(rs, a)):
        if e is not None:
            print("  first failure: %s R %.3g mm L %.3g mm h_f %.3g um: %s"
                  % (m, radius, length, hf, e[:160]), file=sys.stderr)
            break
    return s / p


def bench_overhead():
    """Per call: the Python side (wall time minus the library's solver time) of a block
    recipe that converges, and of the hang curve."""
    for name, fn, key in (("block", lambda: bc.rod("block", material="VPS-16", radius="1.6mm",
                                                   length="60mm", hf="170um", pressure="15kPa"),
                           "seconds"),
                          ("hang", hang, "seconds")):
        ts, lib = [], []
        for _ in range(20):
            t, r = timed(fn)
            ts.append(t)
            lib.append(r["stats"][key])
        print("overhead_%s,1,%.6f,%.3f,library solver %.6f s,," % (name, min(ts),
                                                                  min(lib) / min(ts), min(lib)))


def main():
    reps = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    only = sys.argv[2] if len(sys.argv) > 2 else ""
    print("case,threads,time_s,ratio,spread,failed,differ")
    print("# load average %.2f %.2f %.2f" % os.getloadavg())
    if only in "hang4":
        bench_hang4(reps)
    if only in "overhead":
        bench_overhead()
    if only in "sweep1000":
        bench_sweep(reps)


if __name__ == "__main__":
    main()
