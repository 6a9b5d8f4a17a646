"""A motion's video as a person plays it: `bubblecast rod --motion` writes motion.webm (and,
asked, motion.mp4), a page shows it in a <video> element, and headless Chromium loads it,
reads its size and duration, seeks to its middle and reports what it reached; the page's
screenshot (OUT/screens/*.png) shows the decoded frame, which must be the plot (mostly
white, with dark axes and text), not a blank or broken-video box.

usage: video_browser.py BUBBLECAST OUT_DIR
"""
import os
import re
import shutil
import subprocess
import sys

from PIL import Image

CHROMIUM = ["chromium", "--headless", "--no-sandbox", "--disable-gpu",
            "--disable-background-networking", "--window-size=800,700"]


def budget(attempt):
    """The page's virtual time, longer at each try: on a busy machine the media pipeline,
    which decodes in real time beside it, needs more of it."""
    return ["--virtual-time-budget=%d" % (8000 * (attempt + 1))]

PAGE = """<!doctype html><html><body style="margin:0;background:#808080">
<video id="v" src="%s" width="640" height="560" muted preload="auto"></video>
<p id="s" style="font:16px sans-serif">loading</p>
<script>
const v = document.getElementById('v'), s = document.getElementById('s');
let loaded = '';
v.addEventListener('loadeddata', () => {
  loaded = 'loaded ' + v.videoWidth + 'x' + v.videoHeight + ' duration ' + v.duration.toFixed(4);
  s.textContent = loaded;
  v.currentTime = v.duration / 2;
});
v.addEventListener('seeked', () => { s.textContent = loaded + ' seeked ' + v.currentTime.toFixed(4); });
v.addEventListener('error', () => { s.textContent = 'error ' + (v.error ? v.error.code : '?'); });
</script></body></html>
"""

passed = failed = 0


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
        print("ok   " + name, file=sys.stderr)
    else:
        failed += 1
        print("FAIL %s %s" % (name, detail), file=sys.stderr)


def main():
    cli, out = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(os.path.join(out, "screens"))
    # 26 frames over 1 s: 25 frames a second, a 1.04 s video
    for fmt in ("webm", "mp4"):
        d = os.path.join(out, fmt)
        r = subprocess.run([cli, "rod", "--scenario", "free", "--motion", "1s", "--pressure",
                            "0:20kPa:26", "--video", fmt, "--progress", "none", "--out", d],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        check("%s: the motion runs" % fmt, r.returncode == 0, r.stderr)
        if r.returncode:
            continue
        page = os.path.join(d, "index.html")
        with open(page, "w") as f:
            f.write(PAGE % ("motion." + fmt))
        # the media pipeline decodes in real time beside the page's virtual time: on a busy
        # machine the seek may not be done when the page is dumped, so up to five tries
        for attempt in range(5):
            dom = subprocess.run(CHROMIUM + budget(attempt) + ["--dump-dom", "file://" + page],
                                 capture_output=True, text=True, timeout=120).stdout
            m = re.search(r'id="s"[^>]*>([^<]*)<', dom)
            status = m.group(1) if m else ""
            m = re.match(r"loaded (\d+)x(\d+) duration ([0-9.]+) seeked ([0-9.]+)", status)
            if m or status.startswith("error"):
                break
        check("%s: Chromium plays it (%s)" % (fmt, status), m is not None, dom[-300:])
        if m:
            check("%s: 640 x 560" % fmt, (m.group(1), m.group(2)) == ("640", "560"))
            check("%s: 26 frames at 25 a second: 1.04 s" % fmt, abs(float(m.group(3)) - 1.04) < 0.041,
                  m.group(3))
            check("%s: seeked to the middle" % fmt, abs(float(m.group(4)) - 0.52) < 0.041, m.group(4))
        shot = os.path.join(out, "screens", "motion_%s.png" % fmt)
        white = dark = 0
        for attempt in range(5):  # the frame decoded before the dump, as above
            if os.path.exists(shot):
                os.remove(shot)
            subprocess.run(CHROMIUM + budget(attempt) + ["--screenshot=" + shot, "file://" + page],
                           capture_output=True, timeout=120)
            if not os.path.exists(shot):
                continue
            im = Image.open(shot).convert("RGB").crop((0, 0, 640, 560))
            px = list(im.getdata())
            white = sum(1 for p in px if min(p) > 245) / len(px)
            dark = sum(1 for p in px if max(p) < 80) / len(px)
            if white > 0.6 and dark > 0.005:
                break
        check("%s: a screenshot" % fmt, os.path.exists(shot))
        # the plot: a white field (about 80%) with black axes, ticks and text (over 1%); a
        # blank page would be all grey, a broken video a small icon on grey
        check("%s: the screenshot shows the plot (white %.2f, dark %.3f)" % (fmt, white, dark),
              white > 0.6 and dark > 0.005)
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
