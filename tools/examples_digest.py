#!/usr/bin/python3
"""The examples' results as a digest, and a comparison with a stored one.

    tools/examples_digest.py OUTDIR > tests/data/examples_digest.json
    tools/examples_digest.py --compare tests/data/examples_digest.json OUTDIR

OUTDIR is what scripts/examples writes: one directory per example, each with the run.json
of its command. The digest holds every number of each run.json's "results" by its path, to
12 significant digits, without the timings, the memory and the solvers' counts (which vary
from run to run, or from build to build). The
comparison fails on a missing or extra example or number, or a number that differs by more
than 1e-6 of its magnitude (with a floor of 1e-9 of the largest magnitude of its example,
for values that should be zero)."""
import json
import math
import os
import sys

SKIP = {"seconds", "time_s", "bytes", "factor_bytes", "max_rss_kb", "threads", "iterations",
        "steps", "rejected", "evaluations", "sweeps", "nlopt_status"}


def leaves(obj, path, out):
    if isinstance(obj, dict):
        for k, v in obj.items():
            if k not in SKIP:
                leaves(v, path + "/" + k, out)
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            leaves(v, "%s[%d]" % (path, i), out)
    elif isinstance(obj, bool):
        out[path] = int(obj)
    elif isinstance(obj, (int, float)):
        out[path] = float("%.12g" % obj)


def digest(outdir):
    d = {}
    for name in sorted(os.listdir(outdir)):
        p = os.path.join(outdir, name, "run.json")
        if os.path.isfile(p):
            nums = {}
            leaves(json.load(open(p)).get("results", {}), "", nums)
            d[name] = nums
    return d


def compare(ref, new):
    bad = []
    for name in sorted(set(ref) | set(new)):
        if name not in new or name not in ref:
            bad.append("%s: %s" % (name, "missing" if name not in new else "not in the digest"))
            continue
        r, n = ref[name], new[name]
        scale = max([abs(v) for v in r.values() if math.isfinite(v)] + [0.0])
        for k in sorted(set(r) | set(n)):
            if k not in n or k not in r:
                bad.append("%s %s: %s" % (name, k, "missing" if k not in n else "new"))
                continue
            a, b = r[k], n[k]
            if math.isnan(a) and math.isnan(b):
                continue
            if not abs(a - b) <= 1e-6 * max(abs(a), abs(b)) + 1e-9 * scale:
                bad.append("%s %s: %.12g, stored %.12g" % (name, k, b, a))
    return bad


if __name__ == "__main__":
    if sys.argv[1] == "--compare":
        bad = compare(json.load(open(sys.argv[2])), digest(sys.argv[3]))
        for b in bad[:40]:
            print(b)
        if bad:
            print("%d differences" % len(bad))
        sys.exit(1 if bad else 0)
    json.dump(digest(sys.argv[1]), sys.stdout, indent=0, sort_keys=True)
    sys.stdout.write("\n")
