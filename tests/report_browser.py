"""The HTML report as a person sees it: each example's report.html rendered by headless
Chromium (Debian's chromium), its DOM read back, a full-page screenshot kept, and each
embedded plot's pixels compared with the plot's own PNG.

    /usr/bin/python3 tests/report_browser.py BUBBLECAST OUT_DIR

For each example: `bubblecast run` into OUT_DIR/<example>, then
  * the DOM as Chromium built it (--dump-dom) holds no id twice, and every reference
    (href="#x", url(#x)) names an id that is there: inlined SVGs that share ids borrow each
    other's glyphs and clips, and the plots come out garbled;
  * a screenshot of the whole page, OUT_DIR/screens/<example>.png (a test artifact);
  * each <figure data-source="stage/name.svg">, shown alone in the same page (everything
    else hidden, but still in the document, so that any id it borrows is still borrowed),
    at the size of stage/name.png, against two references:
      - the same SVG file drawn by the same browser on a page of its own: the same renderer
        on the same vector picture, so a plot embedded right is the same picture, and fewer
        than 0.2% of its pixels may move by more than 32 of 255 (measured: 0.00%); a plot
        that borrows another figure's glyphs or clips is not (the negative control: 1.3%);
      - its PNG, which cairo drew: another rasteriser, whose antialiasing and glyph hinting
        move pixels along edges and inside letters only, so fewer than 4% of the pixels may
        move by more than 96 of 255 (measured: at most 1.4%); a missing curve or an empty
        plot moves far more.
The first check is also run on a page made wrong on purpose (two cairo SVGs inlined without
their ids prefixed), which must fail it, so that the check itself is known to bite.
"""

import html
import os
import re
import shutil
import subprocess
import sys

from PIL import Image, ImageChops

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--hide-scrollbars", "--force-device-scale-factor=1", "--disable-extensions",
         "--no-first-run", "--font-render-hinting=none"]
EXAMPLES = [None, "fig1c_fingers.json", "turned_halves.json", "fig1f_fish_tail.json",
            "target_shape.json", "fig4c_grip_and_lift.json"]
DIFF_LEVEL = 96      # against the PNG: a pixel differs when a channel moves by more than this
DIFF_SHARE = 0.04    # ... and the plot matches when fewer than this share of pixels differ
SAME_LEVEL = 32      # against the browser's own drawing of the SVG file
SAME_SHARE = 0.002

failures = []


def fail(what):
    failures.append(what)
    print("FAIL " + what)


def chromium(args, timeout=120):
    r = subprocess.run([CHROMIUM] + FLAGS + args, capture_output=True, timeout=timeout)
    return r


def dump_dom(path):
    r = chromium(["--dump-dom", "file://" + path])
    if r.returncode != 0:
        raise RuntimeError("chromium --dump-dom %s: exit %d: %s"
                           % (path, r.returncode, r.stderr.decode()[-500:]))
    return r.stdout.decode()


def screenshot(page, png, width, height):
    if os.path.exists(png):
        os.remove(png)
    r = chromium(["--window-size=%d,%d" % (width, height), "--screenshot=" + png,
                  "file://" + page])
    if r.returncode != 0 or not os.path.exists(png):
        raise RuntimeError("chromium --screenshot %s: exit %d: %s"
                           % (page, r.returncode, r.stderr.decode()[-500:]))
    return Image.open(png).convert("RGB")


def check_ids(dom, label):
    ids = re.findall(r'\bid="([^"]+)"', dom)
    seen, twice = set(), set()
    for i in ids:
        (twice if i in seen else seen).add(i)
    if twice:
        fail("%s: %d ids defined more than once (e.g. %s)" % (label, len(twice),
                                                              sorted(twice)[:3]))
    refs = set(re.findall(r'href="#([^"]+)"', dom)) | set(re.findall(r"url\(#([^)]+)\)", dom))
    missing = refs - seen
    if missing:
        fail("%s: %d references to no id (e.g. %s)" % (label, len(missing), sorted(missing)[:3]))
    return len(ids), len(refs)


def differs(a, b, level=DIFF_LEVEL):
    """The share of pixels whose largest channel difference exceeds level."""
    d = ImageChops.difference(a, b).convert("RGB")
    m = Image.eval(d.split()[0], lambda x: 0)
    for band in d.split():
        m = ImageChops.lighter(m, band)
    hist = m.histogram()
    return sum(hist[level + 1:]) / float(a.size[0] * a.size[1])


def standalone(report_dir, source, width, height, png):
    """The SVG file drawn by the browser alone, at width x height."""
    page = os.path.join(report_dir, ".standalone.html")
    with open(page, "w", encoding="utf-8") as f:
        f.write('<!doctype html><html><body style="margin:0"><img src="%s" style="display:block;'
                'width:%dpx;height:%dpx"></body></html>'
                % (html.escape(os.path.join(report_dir, source)), width, height))
    shot = screenshot(page, png, width, height)
    os.remove(page)
    return shot.crop((0, 0, width, height))


def alone(report_text, source, width, height):
    """The report with every element hidden but one figure, its SVG at the PNG's size."""
    style = ("<style>body{margin:0!important;padding:0!important}"
             "body > *{display:none!important}"
             'figure[data-source="%s"]{display:block!important;margin:0!important}'
             'figure[data-source="%s"] figcaption{display:none!important}'
             'figure[data-source="%s"] svg{width:%dpx!important;height:%dpx!important;'
             "max-width:none!important;display:block}</style>"
             % (source, source, source, width, height))
    return report_text.replace("</head>", style + "</head>", 1)


def compare_figures(report_dir, label, screens):
    path = os.path.join(report_dir, "report.html")
    text = open(path, encoding="utf-8").read()
    sources = re.findall(r'<figure data-source="([^"]+)">', text)
    if not sources:
        fail("%s: no embedded plot" % label)
    worst = worst_same = 0.0
    for k, source in enumerate(sources):
        png = os.path.join(report_dir, source[:-4] + ".png")
        if not os.path.exists(png):
            fail("%s: %s has no PNG beside it" % (label, source))
            continue
        ref = Image.open(png).convert("RGB")
        page = os.path.join(report_dir, ".alone_%d.html" % k)
        with open(page, "w", encoding="utf-8") as f:
            f.write(alone(text, html.escape(source), ref.size[0], ref.size[1]))
        shot = screenshot(page, os.path.join(screens, "%s_%s.png"
                                             % (label, source.replace("/", "_")[:-4])),
                          ref.size[0], ref.size[1])
        os.remove(page)
        shot = shot.crop((0, 0) + ref.size)
        own = standalone(report_dir, source, ref.size[0], ref.size[1],
                         os.path.join(screens, ".standalone.png"))
        same = differs(shot, own, SAME_LEVEL)
        share = differs(shot, ref)
        worst = max(worst, share)
        worst_same = max(worst_same, same)
        if same >= SAME_SHARE:
            fail("%s: %s in the page is not the browser's own drawing of the file: %.2f%% of "
                 "its pixels differ (at most %.1f%%)" % (label, source, 100 * same,
                                                         100 * SAME_SHARE))
        if share >= DIFF_SHARE:
            fail("%s: %s in the page differs from its PNG in %.1f%% of its pixels (at most "
                 "%.0f%%)" % (label, source, 100 * share, 100 * DIFF_SHARE))
    return len(sources), worst, worst_same


def negative_control(report_dir, screens):
    """Two cairo SVGs inlined as they are (their ids alike): the check must see it."""
    a = open(os.path.join(report_dir, "cast", "section.svg"), encoding="utf-8").read()
    b = open(os.path.join(report_dir, "bend", "kappa.svg"), encoding="utf-8").read()
    body = lambda t: t[t.index("<svg"):]
    page_text = ("<!doctype html><html><head><meta charset=\"utf-8\"></head><body>"
                 '<figure data-source="cast/section.svg">%s</figure>'
                 '<figure data-source="bend/kappa.svg">%s</figure></body></html>'
                 % (body(a), body(b)))
    ref = Image.open(os.path.join(report_dir, "bend", "kappa.png")).convert("RGB")
    page = os.path.join(report_dir, ".control.html")
    with open(page, "w", encoding="utf-8") as f:
        f.write(alone(page_text, "bend/kappa.svg", ref.size[0], ref.size[1]))
    shot = screenshot(page, os.path.join(screens, "control_unprefixed_kappa.png"),
                      ref.size[0], ref.size[1])
    os.remove(page)
    own = standalone(report_dir, "bend/kappa.svg", ref.size[0], ref.size[1],
                     os.path.join(screens, ".standalone.png"))
    share = differs(shot.crop((0, 0) + ref.size), own, SAME_LEVEL)
    dup = len(re.findall(r'\bid="', page_text)) - len(set(re.findall(r'\bid="([^"]+)"',
                                                                       page_text)))
    if share < SAME_SHARE or dup == 0:
        fail("negative control: a page whose SVGs share ids (%d twice) differs from the "
             "browser's own drawing in only %.2f%%: the check would not see a garbled plot"
             % (dup, 100 * share))
    return share, dup


def main():
    tool, out = sys.argv[1], os.path.abspath(sys.argv[2])
    src = os.environ.get("BC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
    if not os.path.exists(CHROMIUM):
        print("FAIL chromium is not installed (scripts/install-deps installs Debian's chromium)")
        return 1
    screens = os.path.join(out, "screens")
    os.makedirs(screens, exist_ok=True)
    first = None
    for ex in EXAMPLES:
        label = ex[:-5] if ex else "default"
        d = os.path.join(out, label)
        shutil.rmtree(d, ignore_errors=True)
        args = [tool, "run"] + ([os.path.join(src, "examples", ex)] if ex else []) + ["--out", d]
        r = subprocess.run(args, capture_output=True, timeout=600)
        if r.returncode != 0:
            fail("%s: bubblecast run exit %d: %s" % (label, r.returncode, r.stderr.decode()[-300:]))
            continue
        page = os.path.join(d, "report.html")
        dom = dump_dom(page)
        ids, refs = check_ids(dom, label)
        # the recipe (a design's goal) is HTML, its table a table, not Markdown's text
        if os.path.exists(os.path.join(d, "design", "recipe.md")):
            recipe = dom.split('class="recipe"', 1)[1] if 'class="recipe"' in dom else ""
            if "<table>" not in recipe.split("</div>", 1)[0] or "| ---" in recipe:
                fail("%s: the recipe is not rendered as HTML with its table" % label)
        if re.search(r"\bum\b", re.sub(r"<[^>]+>", " ", dom.split("<h2>Cast and section", 1)[-1]
                                                        .split("<figure", 1)[0])):
            fail("%s: the cast's table writes um for micrometres" % label)
        full = screenshot(page, os.path.join(screens, label + ".png"), 1200, 4000)
        n, worst, worst_same = compare_figures(d, label, screens)
        print("ok %s: %d ids once each, %d references resolved, %d plots as the browser draws "
              "their files (worst %.3f%% of pixels off) and as their PNGs (worst %.2f%%), "
              "screenshot %dx%d" % (label, ids, refs, n, 100 * worst_same, 100 * worst,
                                    full.size[0], full.size[1]))
        first = first or d
    if first:
        share, dup = negative_control(first, screens)
        if share >= SAME_SHARE:
            print("ok negative control: %d ids twice, the borrowed plot %.2f%% off (caught)"
                  % (dup, 100 * share))
    print("%d failures; screenshots in %s" % (len(failures), screens))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
