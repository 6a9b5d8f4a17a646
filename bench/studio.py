"""How fast the studio answers a person: `bubblecast serve` and its page in headless Chromium
(chromium-driver), the page's own timings (window.studio) read back.

    /usr/bin/python3 bench/studio.py [BUBBLECAST] [DESIGN.json]   (default build/release/bubblecast)

  * first paint: navigation start to the first rendered frame with the actuator
    (window.studio.firstPaintMs), over 5 page loads (the first one with a cold cache);
  * a slider moved, to the view it changes, median of 10 moves each:
      cast  - the radius slider to the redrawn section (a new cast)   lastSectionMs
      bend  - the radius slider to the redrawn kappa(P) plot           lastBendMs
      rod   - the radius slider to the new 3D shape (cast, section, kappa_n(P) and the
              100-segment free rod recomputed)                         lastUpdateMs
      rod   - the pressure slider to the new 3D shape (the 100-segment free rod)
Targets: first paint < 1 s, a slider < 100 ms. Prints CSV (case, slider, view, median_ms,
min_ms, max_ms, target_ms, ratio) and a line per target; a ratio below 1 meets it. Times on a
shared machine move with its load: quote the ratios.
"""

import os
import statistics
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
from studio_browser import Server, WebDriver, serve_available, set_slider  # noqa: E402

LOADS = 5
MOVES = 10
FIRST_PAINT_MS = 1000.0
SLIDER_MS = 100.0


def moves(wd, slider, values, keys):
    got = {k: [] for k in keys}
    for v in values:
        before = wd.js("return [window.studio.updates, window.studio.sectionUpdates,"
                       " window.studio.bendUpdates]")
        set_slider(wd, slider, v)
        cond = ["window.studio.updates > %d" % before[0]]
        if "lastSectionMs" in keys:
            cond.append("window.studio.sectionUpdates > %d" % before[1])
        if "lastBendMs" in keys:
            cond.append("window.studio.bendUpdates > %d" % before[2])
        wd.wait("return " + " && ".join(cond), 60, "%s = %s" % (slider, v))
        t = wd.js("const s = window.studio; return {lastSectionMs: s.lastSectionMs,"
                  " lastBendMs: s.lastBendMs, lastUpdateMs: s.lastUpdateMs,"
                  " request: s.lastSplitMs.request, frame: s.lastSplitMs.frame,"
                  " render: s.lastSplitMs.render}")
        for k in keys:
            got[k].append(t[k])
        time.sleep(0.05)
    return got


def main():
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    tool = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(here, "build", "release", "bubblecast"))
    design = sys.argv[2:3]
    if not os.path.exists(tool) or not serve_available(tool):
        print("studio bench: %s has no serve command (build it first)" % tool, file=sys.stderr)
        return 2
    log = os.path.join(os.environ.get("TMPDIR", "/tmp"), "bench_studio_serve.log")
    server = Server(tool, design + ["--port", "0"], log)
    wd = WebDriver()
    rows, split = [], []
    try:
        paints, starts = [], []
        for _ in range(LOADS):
            wd.get(server.url)
            paints.append(wd.wait("return window.studio && window.studio.firstPaintMs", 60,
                                  "the first paint"))
            starts.append(wd.js("return window.studio.viewStartMs"))
        wd.wait("return window.studio.sectionUpdates >= 1 && window.studio.bendUpdates >= 1",
                60, "the first cast and bend")
        rows.append(("first_paint", "-", "3D view", paints, FIRST_PAINT_MS))
        r0 = float(wd.js("return document.getElementById('radius').value"))
        radii = ["%.2f" % (r0 + (0.1 if k % 2 == 0 else -0.1) * (1 + k % 3)) for k in range(MOVES)]
        got = moves(wd, "radius", radii, ["lastSectionMs", "lastBendMs", "lastUpdateMs",
                                          "request", "frame", "render"])
        set_slider(wd, "radius", "%.2f" % r0)
        rows.append(("cast", "radius", "section", got["lastSectionMs"], SLIDER_MS))
        rows.append(("bend", "radius", "kappa(P) plot", got["lastBendMs"], SLIDER_MS))
        rows.append(("rod_100", "radius", "3D shape", got["lastUpdateMs"], SLIDER_MS))
        time.sleep(0.5)
        pressures = ["%.1f" % (10 + 2.5 * k) for k in range(MOVES)]
        split.append(("radius", got))
        got = moves(wd, "pressure", pressures, ["lastUpdateMs", "request", "frame", "render"])
        split.append(("pressure", got))
        segs = wd.js("return window.studio.rod.rod.segments")
        rows.append(("rod_%d" % segs, "pressure", "3D shape", got["lastUpdateMs"], SLIDER_MS))
    finally:
        wd.quit()
        server.stop()
    print("case,slider,view,median_ms,min_ms,max_ms,target_ms,ratio")
    for case, slider, view, ms, target in rows:
        med = statistics.median(ms)
        print("%s,%s,%s,%.1f,%.1f,%.1f,%.0f,%.3f" % (case, slider, view, med, min(ms), max(ms),
                                                     target, med / target))
    print()
    for case, slider, view, ms, target in rows:
        med = statistics.median(ms)
        what = "first paint" if case == "first_paint" else "%s slider -> %s" % (slider, view)
        print("%-32s median %7.1f ms over %2d, target %4.0f ms: ratio %.2f (%s)"
              % (what, med, len(ms), target, med / target,
                 "meets it" if med < target else "MISSES it"))
    med = lambda k: statistics.median(v[k] for v in starts)
    print("first paint, its parts (medians): the page's script running at %.0f ms, three.js "
          "loaded and run %.0f ms, WebGL's context and the first empty frame %.0f ms"
          % (med("at"), med("import"), med("webgl")))
    for slider, got in split:
        print("%s slider -> 3D shape, its parts (medians): the rod's request %.1f ms, the wait "
              "for a frame %.1f ms, the tube's mesh and its render %.1f ms"
              % (slider, statistics.median(got["request"]), statistics.median(got["frame"]),
                 statistics.median(got["render"])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
