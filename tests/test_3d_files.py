#!/usr/bin/python3
"""The 3D files as users open them: every centerline (.vtk, .vtu) and surface (.stl, .obj)
the tool writes, read by meshio (the reader behind many Python pipelines, which takes the
same legacy and XML files ParaView does), and the series indexes (.pvd, .vtk.series).

For the free rod, its motion, the pull scenario, a mold's stepped tube, a branched network
and the whole chain (`bubblecast run`):
  - one length unit, the millimetre: each centerline's points are the JSON's nodes in m
    times 1000 (its last point the tip, to 1e-6 relative), and each surface's bounding box
    encloses its centerline and reaches at most one tube radius beyond it;
  - at every node `radius` is the tube's outer radius [mm] (the section's, or a mold
    segment's own) and `natural_curvature` the pressure's kappa_n [1/mm], the JSON's
    kappa_n / 1000 (times a mold segment's factor);
  - the files parse as what they claim: the legacy header and its counts (POINTS, CELLS,
    CELL_TYPES of VTK_LINE, POINT_DATA, CELL_DATA), the XML's piece and arrays, the binary
    STL's triangle count against its size, the indexes listing existing files at the
    JSON's times.

usage: test_3d_files.py BUBBLECAST   (exit 77 when meshio is missing: a skip)
"""
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

try:
    import meshio
    import numpy as np
except ImportError as e:  # pragma: no cover - the skip
    print("SKIP: %s (install python3-meshio)" % e)
    sys.exit(77)

CLI = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("BC_CLI", "bubblecast")
SRC = os.environ.get("BC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
EX = os.path.join(SRC, "examples")
REL = 1e-6  # the points: 17 digits written, so far below this

passed = failed = 0


def ok(name):
    global passed
    passed += 1
    print("ok   " + name, file=sys.stderr)


def bad(name, why):
    global failed
    failed += 1
    print("FAIL %s: %s" % (name, why), file=sys.stderr)


def check(name, fn, *args):
    try:
        fn(*args)
        ok(name)
    except Exception as e:  # a failed assertion or a file that does not parse
        bad(name, "%s: %s" % (type(e).__name__, e))


def run(out, *args):
    p = subprocess.run([CLI, *args, "--out", out], stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    assert p.returncode == 0, "%s: exit %d: %s" % (" ".join(args), p.returncode, p.stderr)


def close(a, b, rel=REL, name=""):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(float(np.max(np.abs(b))) if b.size else 0.0, 1e-300)
    err = float(np.max(np.abs(a - b))) if a.size else 0.0
    assert a.shape == b.shape and err <= rel * scale, "%s: %g off (of %g)" % (name, err, scale)


# ---- the formats, as text ------------------------------------------------------------------

def legacy_counts(path):
    """The legacy file's sections, checked against each other; its cells' point pairs."""
    lines = open(path).read().split("\n")
    assert lines[0] == "# vtk DataFile Version 3.0", lines[0]
    assert lines[1].endswith("; lengths in mm"), lines[1]
    assert lines[2] == "ASCII" and lines[3] == "DATASET UNSTRUCTURED_GRID", lines[2:4]
    w = lines[4].split()
    assert w[0] == "POINTS" and w[2] == "double", w
    n = int(w[1])
    i = 5 + n
    w = lines[i].split()
    assert w[0] == "CELLS", w
    c = int(w[1])
    assert int(w[2]) == 3 * c
    pairs = [list(map(int, l.split())) for l in lines[i + 1:i + 1 + c]]
    assert all(len(p) == 3 and p[0] == 2 and 0 <= p[1] < n and p[2] == p[1] + 1 for p in pairs)
    i += 1 + c
    assert lines[i] == "CELL_TYPES %d" % c and lines[i + 1:i + 1 + c] == ["3"] * c
    i += 1 + c
    sections = [l for l in lines[i:] if l.split()[:1] and l.split()[0] in
                ("POINT_DATA", "CELL_DATA")]
    assert sections == ["POINT_DATA %d" % n, "CELL_DATA %d" % c], sections
    return n, c


def xml_counts(path):
    text = open(path).read()
    assert "; lengths in mm -->" in text.split("\n")[1], text.split("\n")[1]
    root = ET.fromstring(text)
    assert root.get("type") == "UnstructuredGrid", root.get("type")
    piece = root.find("UnstructuredGrid/Piece")
    n, c = int(piece.get("NumberOfPoints")), int(piece.get("NumberOfCells"))
    assert len(piece.find("Points/DataArray").text.split()) == 3 * n
    arrays = {a.get("Name"): a.text.split() for a in piece.find("Cells")}
    assert len(arrays["connectivity"]) == 2 * c
    assert arrays["offsets"] == [str(2 * k) for k in range(1, c + 1)]
    assert arrays["types"] == ["3"] * c
    assert piece.find("PointData").get("Scalars") == "radius"
    for a in piece.find("PointData"):
        assert len(a.text.split()) == n, a.get("Name")
    for a in piece.find("CellData"):
        assert len(a.text.split()) == c, a.get("Name")
    return n, c


def stl_triangles(path):
    data = open(path, "rb").read()
    head = data[:80].rstrip(b"\0").decode()
    assert head == "bubblecast actuator surface; unit: mm", head
    t = struct.unpack("<I", data[80:84])[0]
    assert len(data) == 84 + 50 * t, (len(data), t)
    return t


# ---- one output directory ------------------------------------------------------------------

def centerline_files(d):
    """The series' files, in the order of the frames: (legacy .vtk, .vtu, time)."""
    series = json.load(open(os.path.join(d, "centerlines.vtk.series")))
    assert series["file-series-version"] == "1.0"
    pvd = ET.parse(os.path.join(d, "centerlines.pvd")).getroot()
    assert pvd.get("type") == "Collection"
    sets = pvd.find("Collection").findall("DataSet")
    assert len(sets) == len(series["files"]) >= 1
    out = []
    for f, s in zip(series["files"], sets):
        legacy, xml = os.path.join(d, f["name"]), os.path.join(d, s.get("file"))
        assert legacy.endswith(".vtk") and xml.endswith(".vtu"), (legacy, xml)
        assert os.path.isfile(legacy) and os.path.isfile(xml), (legacy, xml)
        assert os.path.splitext(legacy)[0] == os.path.splitext(xml)[0]
        assert float(s.get("timestep")) == f["time"]
        out.append((legacy, xml, f["time"]))
    return out


def all_3d_files(d):
    found = []
    for root, _, files in os.walk(d):
        for f in files:
            if f.endswith((".vtk", ".vtu", ".stl", ".obj")) and not f.startswith("."):
                found.append(os.path.join(root, f))
    return sorted(found)


def read_centerlines(d):
    """Every frame through meshio, both encodings alike: [(points, point_data, cell_data)]."""
    frames = []
    for legacy, xml, _ in centerline_files(d):
        nl, cl = legacy_counts(legacy)
        nx, cx = xml_counts(xml)
        assert (nl, cl) == (nx, cx)
        a, b = meshio.read(legacy), meshio.read(xml)
        for m in (a, b):
            assert [c.type for c in m.cells] == ["line"], [c.type for c in m.cells]
            assert len(m.points) == nl and len(m.cells[0].data) == cl
            for key in ("radius", "natural_curvature", "arc_length"):
                assert key in m.point_data, (key, list(m.point_data))
        assert np.array_equal(a.points, b.points)
        # the legacy reader gives a scalar as an n x 1 array, the XML one as n
        pa = {k: np.asarray(v).reshape(-1) for k, v in a.point_data.items()}
        pb = {k: np.asarray(v).reshape(-1) for k, v in b.point_data.items()}
        ca = {k: [np.asarray(x).reshape(-1) for x in v] for k, v in a.cell_data.items()}
        cb = {k: [np.asarray(x).reshape(-1) for x in v] for k, v in b.cell_data.items()}
        assert pa.keys() == pb.keys() and ca.keys() == cb.keys()
        for key in pa:
            assert np.array_equal(pa[key], pb[key]), key
        for key in ca:
            assert all(np.array_equal(x, y) for x, y in zip(ca[key], cb[key])), key
        assert np.array_equal(a.cells[0].data, b.cells[0].data)
        frames.append((a.points, pa, ca, a.cells[0].data))
    return frames


def surface_box(d, centerline, radius):
    """surface.stl and .obj: the same mesh, its box around the centerline within a radius."""
    stl, obj = meshio.read(os.path.join(d, "surface.stl")), meshio.read(os.path.join(d, "surface.obj"))
    assert open(os.path.join(d, "surface.obj")).readline().rstrip().endswith("; unit: mm")
    t = stl_triangles(os.path.join(d, "surface.stl"))
    assert sum(len(c.data) for c in stl.cells) == t
    assert sum(len(c.data) for c in obj.cells) == t
    lo, hi = centerline.min(axis=0), centerline.max(axis=0)
    for m, tol in ((obj, 1e-9), (stl, 1e-5)):  # the STL's float32: 6e-8 relative
        slo, shi = m.points.min(axis=0), m.points.max(axis=0)
        eps = tol * max(1.0, float(np.max(np.abs(centerline))))
        assert np.all(slo <= lo + eps) and np.all(shi >= hi - eps), (slo, lo, shi, hi)
        assert np.all(lo - slo <= radius + eps) and np.all(shi - hi <= radius + eps), \
            (lo - slo, shi - hi, radius)
        # a tube: in a direction it spans, the box reaches a full radius beyond the line
        assert np.max(np.maximum(lo - slo, shi - hi)) > 0.9 * radius * math.cos(math.pi / 24)


def open_every_file(d):
    files = all_3d_files(d)
    assert files, "no 3D file in " + d
    for f in files:
        m = meshio.read(f)
        assert len(m.points) > 0 and np.all(np.isfinite(m.points)), f
    return len(files)


# ---- the cases -----------------------------------------------------------------------------

def case_free(tmp):
    d = os.path.join(tmp, "free")
    run(d, "rod", "--scenario", "free", "--pressure", "0:20kPa:5")
    j = json.load(open(os.path.join(d, "rod.json")))
    frames = read_centerlines(d)
    check("free: meshio opens every 3D file (%d)" % open_every_file(d), lambda: None)

    def coords():
        assert len(frames) == len(j["tip"]) == 5
        for (pts, _, _, _), tip in zip(frames, j["tip"]):
            close(pts[-1], 1e3 * np.array(tip), name="tip")
            assert np.all(pts[0] == 0)
    check("free: each centerline ends at the JSON's tip x 1000 (mm)", coords)

    def arrays():
        r = j["section"]["radius"]
        assert r == j["rod"]["tube_radius"]
        L = j["rod"]["length"]
        for (pts, pd, cd, _), k, p in zip(frames, j["kappa_n"], j["pressure"]):
            close(pd["radius"], np.full(len(pts), 1e3 * r), 1e-15, "radius")
            close(pd["natural_curvature"], np.full(len(pts), k / 1e3), 1e-15, "kappa")
            close(pd["arc_length"], np.linspace(0, 1e3 * L, len(pts)), 1e-12, "s")
            # the arc length is the distance along the points: the chords of an arc fall
            # short by (kappa h)^2 / 24, 2e-6 here, and the rod barely stretches
            seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
            close(np.cumsum(seg), pd["arc_length"][1:], 1e-5, "s along")
            close(cd["pressure_Pa"][0], np.full(len(pts) - 1, p), 1e-15, "pressure")
        assert j["kappa_n"][-1] > 1, j["kappa_n"]  # a bend worth the name
    check("free: radius = the section's in mm, natural_curvature = kappa_n / 1000", arrays)
    check("free: the surface's box holds the centerline, within one radius (mm)",
          surface_box, d, frames[-1][0], 1e3 * j["section"]["radius"])


def case_motion(tmp):
    d = os.path.join(tmp, "motion")
    run(d, "rod", "--scenario", "free", "--pressure", "0:20kPa:5", "--motion", "0.2s")
    j = json.load(open(os.path.join(d, "motion.json")))
    frames = read_centerlines(d)
    check("motion: meshio opens every 3D file (%d)" % open_every_file(d), lambda: None)

    def coords():
        times = [t for _, _, t in centerline_files(d)]
        assert times == j["time"], (times, j["time"])
        assert len(frames) == len(j["tip"]) == 5
        for (pts, pd, _, _), tip, k in zip(frames, j["tip"], j["kappa_n"]):
            close(pts[-1], 1e3 * np.array(tip), name="tip")
            close(pd["natural_curvature"], np.full(len(pts), k / 1e3), 1e-15, "kappa")
            close(pd["radius"], np.full(len(pts), 1e3 * j["rod"]["tube_radius"]), 1e-15, "r")
    check("motion: the frames at the JSON's times, tips x 1000, kappa_n / 1000", coords)
    check("motion: the surface's box holds the last frame, within one radius (mm)",
          surface_box, d, frames[-1][0], 1e3 * j["rod"]["tube_radius"])


def case_pull(tmp):
    """Hanging at one pressure, its end pulled down: the line's array is the elongation [mm]."""
    d = os.path.join(tmp, "pull")
    run(d, "rod", "--scenario", "pull", "--elongation", "0:10mm:4")
    j = json.load(open(os.path.join(d, "rod.json")))
    frames = read_centerlines(d)
    check("pull: meshio opens every 3D file (%d)" % open_every_file(d), lambda: None)

    def arrays():
        assert len(frames) == len(j["elongation"]) == 4
        for (pts, pd, cd, _), tip, k, e in zip(frames, j["tip"], j["kappa_n"], j["elongation"]):
            close(pts[-1], 1e3 * np.array(tip), name="tip")
            close(pd["natural_curvature"], np.full(len(pts), k / 1e3), 1e-15, "kappa")
            close(cd["elongation"][0], np.full(len(pts) - 1, 1e3 * e), 1e-15, "elongation")
        assert abs(j["elongation"][-1] - 0.01) < 1e-15
    check("pull: the tips x 1000, kappa_n / 1000, the elongation in mm on the line", arrays)


def case_mold(tmp):
    """A straight actuator whose second half was cast in a narrower tube (R = 2.4 mm, then
    1.6 mm from 40 mm): each node's radius and curvature factor are its segment's."""
    d = os.path.join(tmp, "mold")
    run(d, "rod", "--scenario", "free", os.path.join(EX, "stepped_radius.json"),
        "--pressure", "0:20kPa:3")
    j = json.load(open(os.path.join(d, "rod.json")))
    frames = read_centerlines(d)
    check("mold: meshio opens every 3D file (%d)" % open_every_file(d), lambda: None)
    seg = j["rod"]["recipe_segments"][0]
    R, r, f = 1e3 * j["section"]["radius"], 1e3 * seg["radius"], seg["kappa_factor"]

    def arrays():
        assert (R, r) == (2.4, 1.6) and 0.5 < f < 1, (R, r, f)
        for (pts, pd, _, _), tip, k in zip(frames, j["tip"], j["kappa_n"]):
            close(pts[-1], 1e3 * np.array(tip), name="tip")
            s = pd["arc_length"]
            lo, hi = s < 1e3 * seg["from"] - 1e-9, s > 1e3 * seg["from"] + 1e-9
            # 100 segments over 80 mm: a node on the step (the mean of the two sides)
            assert lo.sum() == 50 and hi.sum() == 50 and len(s) == 101, (lo.sum(), hi.sum())
            close(pd["radius"][50], (R + r) / 2, 1e-14, "step")
            close(pd["radius"][lo], np.full(lo.sum(), R), 1e-15, "R")
            close(pd["radius"][hi], np.full(hi.sum(), r), 1e-15, "r")
            close(pd["natural_curvature"][lo], np.full(lo.sum(), k / 1e3), 1e-15, "kappa")
            close(pd["natural_curvature"][hi], np.full(hi.sum(), f * k / 1e3), 1e-15, "f kappa")
    check("mold: radius and natural_curvature are each segment's (mm, 1/mm)", arrays)
    check("mold: the surface's box holds the centerline, within the largest radius",
          surface_box, d, frames[-1][0], R)


def case_network(tmp):
    """The fish tail (Fig. 1f): a stem and two branches, a line each in every file."""
    d = os.path.join(tmp, "network")
    run(d, "rod", "--scenario", "free", os.path.join(EX, "fig1f_fish_tail.json"),
        "--pressure", "0:20kPa:3")
    j = json.load(open(os.path.join(d, "network.json")))
    run_j = json.load(open(os.path.join(d, "run.json")))
    frames = read_centerlines(d)
    check("network: meshio opens every 3D file (%d)" % open_every_file(d), lambda: None)
    b = j["network"]["branches"]
    radius = 1e3 * run_j["input"]["cast"]["radius"]  # the tube it was cast in

    def lines():
        counts = [br["segments"] + 1 for br in b]
        for v, (pts, pd, cd, cells) in enumerate(frames):
            assert len(pts) == sum(counts) and len(cells) == sum(counts) - len(b)
            first = 0
            for k, br in enumerate(b):
                close(pts[first + counts[k] - 1], 1e3 * np.array(br["tip"][v]), name="tip")
                first += counts[k]
            close(pd["natural_curvature"], np.full(len(pts), j["kappa_n"][v] / 1e3), 1e-15, "k")
            assert sorted(set(cd["branch"][0])) == list(range(len(b)))
            close(pd["radius"], np.full(len(pts), radius), 1e-15, "radius")
    check("network: a line per branch, ending at its tip x 1000; radius, kappa_n / 1000", lines)
    check("network: the surface's box holds the branches, within one radius (mm)",
          surface_box, d, frames[-1][0], radius)


def case_run(tmp):
    """The whole chain's rod stage: the same files as the rod command."""
    d = os.path.join(tmp, "run")
    run(d, "run")
    rod = os.path.join(d, "rod")
    j = json.load(open(os.path.join(rod, "rod.json")))
    frames = read_centerlines(rod)
    check("run: meshio opens every 3D file (%d)" % open_every_file(d), lambda: None)

    def coords():
        for (pts, pd, _, _), tip, k in zip(frames, j["tip"], j["kappa_n"]):
            close(pts[-1], 1e3 * np.array(tip), name="tip")
            close(pd["natural_curvature"], np.full(len(pts), k / 1e3), 1e-15, "kappa")
            close(pd["radius"], np.full(len(pts), 1e3 * j["section"]["radius"]), 1e-15, "r")
    check("run: the rod stage's centerlines in mm with radius and natural_curvature", coords)
    check("run: the surface's box holds the centerline, within one radius (mm)",
          surface_box, rod, frames[-1][0], 1e3 * j["section"]["radius"])


def main():
    with tempfile.TemporaryDirectory() as tmp:
        for case in (case_free, case_motion, case_pull, case_mold, case_network, case_run):
            try:
                case(tmp)
            except Exception as e:  # the command or its files: the case fails as a whole
                bad(case.__name__, "%s: %s" % (type(e).__name__, e))
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
