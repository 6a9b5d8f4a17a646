"""The studio (`bubblecast serve`) as a person uses it: the page in headless Chromium, driven
through chromium-driver (W3C WebDriver, a minimal client over urllib), its sliders moved, and
every number it shows set against what the command line prints for the same design.

    /usr/bin/python3 tests/studio_browser.py BUBBLECAST OUT_DIR

`bubblecast serve examples/two_recipes.json --port 0` is started and its one line,
`bubblecast studio: http://HOST:PORT/`, read; then
  * the page renders the actuator (window.studio.updates >= 1) with no script error;
  * the pressure slider moved (its value set, an 'input' event sent): the tip angle the page
    shows (#tip-angle's data-rad) and the rod's tip, natural curvature and centerline are the
    JSON `bubblecast rod DESIGN` prints for the request the page made (its URL's query as the
    command's options, its body as the design file), to 1e-9 relative;
  * a fast drag (five pressures at once): the last one's shape is shown, the others
    superseded (aborted by the page, or 409 from the server) without an error;
  * the radius slider moved: the section view is redrawn for the new radius, its h_f is the
    CLI's `cast` for the page's new design, and the tip angle changed and is the CLI's again;
  * the material changed (VPS-16): a softer elastomer, a larger tip angle, the CLI's;
  * the waiting time of the design's second recipe (a mold segment) moved: the tip angle is
    the CLI's for that design;
  * Play: the motion's 41 frames arrive, each with its time and centerline, and play;
  * a screenshot of the 3D view is not blank: its pixels vary and the tube's orange is there
    (OUT_DIR/*.png, test artifacts);
  * no message of level SEVERE in the browser's console, beyond the 409s of requests a newer
    one superseded;
  * bad designs POSTed by the page: HTTP 400 with the message the CLI gives for the same file
    (a JSON syntax error, a negative radius);
  * the server listens on 127.0.0.1 alone by default, as the kernel's table of listening
    sockets (/proc/net/tcp, tcp6) says: checked there rather than by sending traffic to the
    machine's other addresses; `--host 127.0.0.2` (and `--host ::1`, where the machine has
    IPv6's loopback) listens there and not on 127.0.0.1, and its printed URL answers.
Exit 77 (skipped) when the tool has no `serve` command.
"""

import base64
import io
import json
import math
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.parse
import urllib.request

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
CHROME_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
               "--enable-unsafe-swiftshader", "--use-angle=swiftshader", "--window-size=1280,900",
               "--hide-scrollbars", "--force-device-scale-factor=1"]
REL = 1e-9
SKIP = 77
TUBE_SHARE = 0.003   # at least this share of the 3D view's pixels are the tube's colour

failures = []
passed = []


def fail(what):
    failures.append(what)
    print("FAIL " + what, flush=True)


def ok(what):
    passed.append(what)
    print("ok " + what, flush=True)


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class WebDriverError(RuntimeError):
    pass


class WebDriver:
    """The few W3C WebDriver commands the studio's test and benchmark need."""

    def __init__(self, log_dir=None):
        port = free_port()
        self.log = open(os.path.join(log_dir, "chromedriver.log"), "wb") if log_dir else None
        self.proc = subprocess.Popen([CHROMEDRIVER, "--port=%d" % port],
                                     stdout=self.log or subprocess.DEVNULL,
                                     stderr=subprocess.STDOUT if self.log else subprocess.DEVNULL)
        self.base = "http://127.0.0.1:%d" % port
        self.sid = None
        deadline = time.time() + 30
        while True:
            try:
                if self.request("GET", "/status")["value"].get("ready"):
                    break
            except (OSError, WebDriverError):
                pass
            if time.time() > deadline or self.proc.poll() is not None:
                self.quit()
                raise WebDriverError("chromedriver did not start")
            time.sleep(0.1)
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": CHROMIUM, "args": CHROME_ARGS},
            "goog:loggingPrefs": {"browser": "ALL"}}}}
        self.sid = self.request("POST", "/session", caps, timeout=120)["value"]["sessionId"]

    def request(self, method, path, body=None, timeout=60):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                return json.loads(r.read())
        except urllib.error.HTTPError as e:
            try:
                v = json.loads(e.read())["value"]
                raise WebDriverError("%s %s: %s: %s" % (method, path, v.get("error"),
                                                        v.get("message", "")[:500]))
            except (ValueError, KeyError):
                raise WebDriverError("%s %s: HTTP %d" % (method, path, e.code))

    def cmd(self, method, path, body=None, timeout=60):
        return self.request(method, "/session/%s%s" % (self.sid, path), body, timeout)["value"]

    def get(self, url):
        self.cmd("POST", "/url", {"url": url}, timeout=120)

    def js(self, script, *args):
        """Runs script as a function body; a promise it returns is awaited."""
        return self.cmd("POST", "/execute/sync", {"script": script, "args": list(args)},
                        timeout=120)

    def wait(self, script, timeout=60, what="a condition"):
        deadline = time.time() + timeout
        while True:
            v = self.js(script)
            if v:
                return v
            if time.time() > deadline:
                raise WebDriverError("timed out after %g s waiting for %s" % (timeout, what))
            time.sleep(0.05)

    def screenshot(self, element_css=None):
        if element_css:
            e = self.cmd("POST", "/element", {"using": "css selector", "value": element_css})
            eid = list(e.values())[0]
            return base64.b64decode(self.cmd("GET", "/element/%s/screenshot" % eid))
        return base64.b64decode(self.cmd("GET", "/screenshot"))

    def click(self, css):
        e = self.cmd("POST", "/element", {"using": "css selector", "value": css})
        self.cmd("POST", "/element/%s/click" % list(e.values())[0], {})

    def console(self):
        """The browser's console messages since the last call (chromedriver's log)."""
        try:
            return self.cmd("POST", "/se/log", {"type": "browser"})
        except WebDriverError:
            return None

    def quit(self):
        if self.sid:
            try:
                self.request("DELETE", "/session/" + self.sid, timeout=30)
            except (OSError, WebDriverError):
                pass
            self.sid = None
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
        if self.log:
            self.log.close()


class Server:
    """`bubblecast serve ARGS --port 0`, its URL read from its one line."""

    def __init__(self, tool, args, log_path):
        self.log = open(log_path, "wb")
        self.proc = subprocess.Popen([tool, "serve"] + args, stdout=subprocess.PIPE,
                                     stderr=self.log)
        line = b""
        deadline = time.time() + 30
        os.set_blocking(self.proc.stdout.fileno(), False)
        while not line.endswith(b"\n"):
            chunk = self.proc.stdout.read()
            if chunk:
                line += chunk
            elif self.proc.poll() is not None or time.time() > deadline:
                self.stop()
                raise RuntimeError("bubblecast serve %s: no URL line (exit %s): %r"
                                   % (" ".join(args), self.proc.returncode, line))
            else:
                time.sleep(0.02)
        self.line = line.decode()
        prefix = "bubblecast studio: "
        if not self.line.startswith(prefix):
            self.stop()
            raise RuntimeError("bubblecast serve: unexpected first line %r" % self.line)
        self.url = self.line[len(prefix):].strip()
        u = urllib.parse.urlparse(self.url)
        self.host, self.port = u.hostname, u.port

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()
        return self.proc.returncode


def serve_available(tool):
    r = subprocess.run([tool, "serve", "--help"], capture_output=True, timeout=30)
    return r.returncode == 0


def cli_json(tool, argv):
    r = subprocess.run([tool] + argv + ["--format", "json"], capture_output=True, timeout=300)
    if r.returncode != 0:
        raise RuntimeError("bubblecast %s: exit %d: %s" % (" ".join(argv), r.returncode,
                                                          r.stderr.decode()[-400:]))
    return json.loads(r.stdout)


def cli_for_request(tool, url, body, work):
    """The command line the page's request stands for: /api/CMD?k=v as `bubblecast CMD
    DESIGN --k v`, the body as DESIGN."""
    u = urllib.parse.urlparse(url)
    cmd = u.path.rsplit("/", 1)[1]
    design = os.path.join(work, "request.json")
    with open(design, "w", encoding="utf-8") as f:
        f.write(body)
    argv = [cmd, design]
    for k, v in urllib.parse.parse_qsl(u.query, keep_blank_values=True):
        argv += ["--" + k.replace("_", "-"), v]
    return argv, cli_json(tool, argv)


def close(a, b, rel=REL):
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


def compare_rod(label, page, cli):
    """The numbers the page drew against the CLI's: tip angles, tips, kappa_n, centerlines."""
    worst, n = 0.0, 0

    def walk(a, b, where):
        nonlocal worst, n
        if isinstance(a, list) and isinstance(b, list):
            if len(a) != len(b):
                raise ValueError("%s: %d values against the CLI's %d" % (where, len(a), len(b)))
            for i, (x, y) in enumerate(zip(a, b)):
                walk(x, y, "%s[%d]" % (where, i))
        else:
            scale = max(abs(a), abs(b), 1e-12)
            d = abs(a - b) / scale
            worst = max(worst, d)
            n += 1
            if d > REL:
                raise ValueError("%s: %r against the CLI's %r" % (where, a, b))

    try:
        for key in ("tip_angle", "tip", "kappa_n", "pressure"):
            walk(page[key], cli[key], key)
        walk([s["centerline"] for s in page["shapes"]], [s["centerline"] for s in cli["shapes"]],
             "shapes.centerline")
    except (KeyError, TypeError, ValueError) as e:
        fail("%s: the page's rod is not the CLI's: %s" % (label, e))
        return None
    return n, worst


def set_slider(wd, sid, value):
    """Moves a slider as a person does: the value, then an 'input' event."""
    return wd.js("const s = document.getElementById(arguments[0]); s.value = arguments[1];"
                 "s.dispatchEvent(new Event('input', {bubbles: true})); return s.value;",
                 sid, str(value))


def choose(wd, sid, value):
    """Picks an option of a select as a person does: the value, then a 'change' event."""
    return wd.js("const s = document.getElementById(arguments[0]); s.value = arguments[1];"
                 "s.dispatchEvent(new Event('change', {bubbles: true})); return s.value;",
                 sid, str(value))


def move_and_check(wd, tool, work, sid, value, label):
    before = wd.js("return window.studio.updates")
    got = (choose if sid == "material" else set_slider)(wd, sid, value)
    wd.wait("return window.studio.updates > %d" % before, 60,
            "the 3D view after %s = %s" % (sid, value))
    # the rod shown belongs to the latest input: its request carries the slider's state
    st = wd.js("return {rad: document.getElementById('tip-angle').dataset.rad,"
               " url: window.studio.lastRequest, body: window.studio.lastRequestBody,"
               " rod: window.studio.rod, ms: window.studio.lastUpdateMs}")
    argv, cli = cli_for_request(tool, st["url"], st["body"], work)
    rad = float(st["rad"])
    want = cli["tip_angle"][-1]
    if not close(rad, want):
        fail("%s: #tip-angle data-rad = %r, the CLI's tip_angle = %r" % (label, rad, want))
    r = compare_rod(label, st["rod"], cli)
    if r:
        ok("%s: %s = %s, tip angle %.12g rad (%.3f deg) = the CLI's `bubblecast %s`; %d numbers "
           "of the rod within %.1e (worst %.1e), update %.0f ms"
           % (label, sid, got, rad, math.degrees(rad), " ".join(argv[:1] + argv[2:]), r[0], REL,
              r[1], st["ms"]))
    return rad, st


def screenshot_checks(wd, out):
    from PIL import Image
    full = wd.screenshot()
    with open(os.path.join(out, "studio.png"), "wb") as f:
        f.write(full)
    shot = wd.screenshot("#view3d canvas")
    with open(os.path.join(out, "view3d.png"), "wb") as f:
        f.write(shot)
    im = Image.open(io.BytesIO(shot)).convert("RGB")
    var, share = pixel_stats(im)
    if var < 50 or share < TUBE_SHARE:
        fail("the 3D view looks blank: pixel variance %.1f, tube-coloured pixels %.2f%%"
             % (var, 100 * share))
    else:
        ok("3D view screenshot %dx%d: pixel variance %.0f, %.1f%% of its pixels the tube's "
           "orange (view3d.png, studio.png)" % (im.size[0], im.size[1], var, 100 * share))
    # the control: the same view without the tube must fail the colour check
    wd.js("const v = window.studio.view3d; v.tube.visible = v.cap.visible = false; v.render();")
    bare = wd.screenshot("#view3d canvas")
    wd.js("const v = window.studio.view3d; v.tube.visible = v.cap.visible = true; v.render();")
    with open(os.path.join(out, "control_no_tube.png"), "wb") as f:
        f.write(bare)
    _, bare_share = pixel_stats(Image.open(io.BytesIO(bare)).convert("RGB"))
    if bare_share >= TUBE_SHARE:
        fail("control: the view without its tube still has %.2f%% tube-coloured pixels: the "
             "check would not see a missing tube" % (100 * bare_share))
    else:
        ok("control: without the tube %.3f%% of the pixels are its orange (caught)"
           % (100 * bare_share))


def pixel_stats(im):
    """The mean variance of the channels, and the share of pixels of the tube's orange
    (#e0761c as lit: red well above blue, green between)."""
    from PIL import ImageStat
    var = sum(ImageStat.Stat(im).var) / 3
    tube = sum(1 for r, g, b in im.getdata() if r > 120 and r - b > 90 and b < g < r)
    return var, tube / float(im.size[0] * im.size[1])


def console_errors(wd):
    entries = wd.console()
    if entries is None:
        return None
    bad = []
    for e in entries:
        if e.get("level") != "SEVERE":
            continue
        m = e.get("message", "")
        if "status of 409" in m:
            continue            # a request superseded by a newer one, as designed
        bad.append(m)
    return bad


def bad_design_checks(wd, tool, work):
    cases = [("a JSON syntax error", '{"material": "VPS-32", "cast": {"radius": 2.4mm}}'),
             ("a negative radius", '{"material": "VPS-32", "cast": {"radius": "-2mm"}}')]
    for label, body in cases:
        r = wd.js("return fetch('/api/rod?scenario=free&pressure=20kPa', {method: 'POST',"
                  " body: arguments[0], headers: {'Content-Type': 'application/json'}})"
                  ".then(async r => ({status: r.status, text: await r.text()}))", body)
        path = os.path.join(work, "bad.json")
        with open(path, "w", encoding="utf-8") as f:
            f.write(body)
        c = subprocess.run([tool, "rod", path, "--scenario", "free", "--pressure", "20kPa",
                            "--format", "json"], capture_output=True, timeout=60)
        cli = c.stderr.decode().strip().splitlines()[-1] if c.stderr else ""
        # the CLI names the file (`bubblecast: error: FILE: message`, `FILE:1:44: ...`); the
        # server its request: what follows the file's name is the message
        cli_msg = cli.split(path + ":", 1)[1].strip() if (path + ":") in cli else cli
        try:
            err = json.loads(r["text"]).get("error", "")
        except ValueError:
            err = None
        if c.returncode != 2:
            fail("%s: the CLI exits %d, not 2" % (label, c.returncode))
        if r["status"] != 400 or err is None:
            fail("%s: the server answers HTTP %s %r, not 400 with an error" % (label, r["status"],
                                                                              r["text"][:200]))
        elif not cli_msg or cli_msg not in err:
            fail("%s: the server's error %r does not say the CLI's %r" % (label, err, cli_msg))
        else:
            ok("%s: HTTP 400 {\"error\": %r}, the CLI's message (exit 2)" % (label, err))
    # the page shows an error in its message box, not an alert: a wait past the cure time
    before = wd.js("return window.studio.updates")
    wd.js("document.getElementById('tau_w').max = '2000';")
    set_slider(wd, "tau_w", 1500)
    wd.wait("const e = document.getElementById('error'); return !e.hidden && e.textContent",
            60, "the error box")
    msg = wd.js("return document.getElementById('error').textContent")
    if "wait" not in msg:
        fail("the error box says %r, not the field at fault" % msg)
    else:
        ok("a slider's bad value shows the server's message in the page: %r" % msg[:120])
    set_slider(wd, "tau_w", 300)
    wd.wait("return window.studio.updates > %d && document.getElementById('error').hidden"
            % before, 60, "the error box to clear")


def listening(port):
    """The local addresses of the sockets listening on port (the kernel's tables)."""
    found = []
    for table, width in (("/proc/net/tcp", 8), ("/proc/net/tcp6", 32)):
        try:
            lines = open(table).read().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            f = line.split()
            addr, p = f[1].split(":")
            if f[3] == "0A" and int(p, 16) == port:
                if width == 8:
                    found.append(socket.inet_ntoa(bytes.fromhex(addr)[::-1]))
                else:
                    raw = bytes.fromhex(addr)
                    raw = b"".join(raw[i:i + 4][::-1] for i in range(0, 16, 4))
                    found.append(socket.inet_ntop(socket.AF_INET6, raw))
    return found


def host_checks(tool, server, out):
    addrs = listening(server.port)
    if server.host != "127.0.0.1" or addrs != ["127.0.0.1"]:
        fail("by default the server should listen on 127.0.0.1 alone: its URL says %s, the "
             "kernel lists %s" % (server.host, addrs))
    else:
        ok("by default it listens on 127.0.0.1 alone (port %d; the kernel lists %s)"
           % (server.port, addrs))
    hosts = ["127.0.0.2"]
    try:
        if any(l.split()[-1] == "lo" and l.split()[0] == "0" * 31 + "1"
               for l in open("/proc/net/if_inet6")):
            hosts.append("::1")
    except OSError:
        pass
    for host in hosts:
        other_host(tool, host, out)


def other_host(tool, host, out):
    """--host HOST: it listens there alone, and the page's URL it prints answers there."""
    other = Server(tool, ["--host", host, "--port", "0"],
                   os.path.join(out, "serve_%s.log" % host.replace(":", "_")))
    try:
        addrs = listening(other.port)
        try:
            with urllib.request.urlopen(other.url + "api/design", timeout=30) as r:
                there = r.status
        except urllib.error.HTTPError as e:
            there = "%d %s" % (e.code, e.read().decode()[:120].strip())
        try:
            socket.create_connection(("127.0.0.1", other.port), timeout=5).close()
            refused = False
        except OSError:
            refused = True
        if other.host != host or addrs != [host] or there != 200 or not refused:
            fail("--host %s: URL %s, listening on %s, GET /api/design there: %s, 127.0.0.1 "
                 "refused: %s" % (host, other.url, addrs, there, refused))
        else:
            ok("--host %s: listens there alone, its URL %s answers /api/design (200), "
               "127.0.0.1:%d refuses" % (host, other.url, other.port))
    finally:
        other.stop()


def main():
    tool, out = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    src = os.environ.get("BC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
    if not serve_available(tool):
        print("skipped: %s has no serve command" % tool)
        return SKIP
    for need in (CHROMIUM, CHROMEDRIVER):
        if not os.path.exists(need):
            print("FAIL %s is not installed (Debian's chromium and chromium-driver)" % need)
            return 1
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    work = tempfile.mkdtemp(prefix="studio_browser.")
    design = os.path.join(src, "examples", "two_recipes.json")
    server = Server(tool, [design, "--port", "0"], os.path.join(out, "serve.log"))
    wd = None
    try:
        ok("server: %s" % server.line.strip())
        wd = WebDriver(out)
        wd.get(server.url)
        wd.wait("return window.studio && window.studio.updates >= 1", 60, "the first render")
        st = wd.js("return {fp: window.studio.firstPaintMs, errors: window.studio.errors,"
                   " design: window.studio.design}")
        ok("first render %.0f ms after navigation" % st["fp"])
        served = json.loads(urllib.request.urlopen(server.url + "api/design", timeout=30).read())
        if st["design"] != served:
            fail("the page's design is not /api/design's")

        move_and_check(wd, tool, work, "pressure", "27.5", "pressure")
        move_and_check(wd, tool, work, "pressure", "12", "pressure")

        # a fast drag: five values at once; the shape shown is the last one's, the others
        # superseded (aborted in the page or answered 409), none shown as an error
        n0 = wd.js("return [window.studio.updates, window.studio.superseded]")
        wd.js("const s = document.getElementById('pressure'); for (const v of arguments[0]) {"
              " s.value = v; s.dispatchEvent(new Event('input')); }",
              ["14", "16", "18", "20", "22.5"])
        wd.wait("return window.studio.updates > %d && /pressure=22.5kPa/.test("
                "window.studio.lastRequest)" % n0[0], 60, "the drag's last shape")
        time.sleep(0.5)
        st = wd.js("return {rad: document.getElementById('tip-angle').dataset.rad, url:"
                   " window.studio.lastRequest, body: window.studio.lastRequestBody, n:"
                   " window.studio.updates, sup: window.studio.superseded, err:"
                   " document.getElementById('error').hidden}")
        argv, cli = cli_for_request(tool, st["url"], st["body"], work)
        if (not close(float(st["rad"]), cli["tip_angle"][-1]) or "22.5kPa" not in argv
                or not st["err"] or st["sup"] - n0[1] < 1):
            fail("a fast drag: shows %s for %s (the CLI: %r), %d superseded, error box hidden: "
                 "%s" % (st["rad"], st["url"], cli["tip_angle"][-1], st["sup"] - n0[1],
                         st["err"]))
        else:
            ok("a fast drag over 5 pressures: %d shape(s) drawn, %d request(s) superseded, the "
               "last (22.5 kPa) shown = the CLI's" % (st["n"] - n0[0], st["sup"] - n0[1]))

        # the radius: a new cast, a new section, a new rod (at the drag's 22.5 kPa)
        rad0 = float(st["rad"])
        sec_before = wd.js("return window.studio.sectionUpdates")
        rad1, st = move_and_check(wd, tool, work, "radius", "1.8", "radius")
        wd.wait("return window.studio.sectionUpdates > %d && document.querySelector("
                "'#section svg').dataset.radius == String(window.studio.design.cast.radius)"
                % sec_before, 60, "the section view")
        sec = wd.js("const s = document.querySelector('#section svg'); return {r: s.dataset.radius,"
                    " hf: s.dataset.hF, shown: document.getElementById('h-f').textContent,"
                    " design: window.studio.design}")
        path = os.path.join(work, "page_design.json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(sec["design"], f)
        cast = cli_json(tool, ["cast", path])
        if not (close(float(sec["r"]), 1.8e-3) and close(float(sec["hf"]), cast["h_f"])):
            fail("section view: radius %s, h_f %s; the CLI's cast of the page's design: %r, %r"
                 % (sec["r"], sec["hf"], cast["radius"], cast["h_f"]))
        else:
            ok("section view redrawn: R = %s m, h_f = %s m (shown %s) = the CLI's cast"
               % (sec["r"], sec["hf"], sec["shown"]))
        if close(rad0, rad1, 1e-6):
            fail("the tip angle did not change with the radius: %r" % rad1)
        else:
            ok("R 2.4 -> 1.8 mm at 22.5 kPa: the tip angle %.3f -> %.3f deg"
               % (math.degrees(rad0), math.degrees(rad1)))

        # the second recipe's waiting time (the design's mold segment)
        if wd.js("return !document.getElementById('segment-row').hidden"):
            move_and_check(wd, tool, work, "segment_wait", "450", "segment wait")
        else:
            fail("the design's mold segment has no slider")

        # another elastomer: a softer one bends more at the same pressure
        soft, _ = move_and_check(wd, tool, work, "material", "VPS-16", "material")
        if not soft > rad1:
            fail("VPS-16 (G = 172 kPa) bends less than VPS-32 (368 kPa): %r <= %r" % (soft, rad1))
        move_and_check(wd, tool, work, "material", "VPS-32", "material")

        # the motion
        wd.click("#play")
        wd.wait("return window.studio.motion && /t = /.test("
                "document.getElementById('play-time').textContent)", 120, "the motion playing")
        m = wd.js("return {n: window.studio.motion.shapes.length, t: window.studio.motion.shapes"
                  ".map(s => s.time), nodes: window.studio.motion.shapes[0].centerline.length,"
                  " segs: window.studio.motion.rod.segments}")
        if m["n"] != 41 or m["t"] != sorted(m["t"]) or m["nodes"] != m["segs"] + 1:
            fail("motion: %d frames, times %s, %d nodes" % (m["n"], m["t"][:3], m["nodes"]))
        else:
            ok("Play: 41 frames from t = %g to %g s, %d nodes each, played"
               % (m["t"][0], m["t"][-1], m["nodes"]))
        wd.wait("return /0 to P/.test(document.getElementById('play-time').textContent)", 30,
                "the playback to end")

        screenshot_checks(wd, out)

        errs = wd.js("return window.studio.errors")
        logged = console_errors(wd)
        if errs or logged:
            fail("console errors: %s %s" % (errs, logged))
        else:
            ok("no script error, no SEVERE console message%s"
               % ("" if logged is not None else " (the console log was not available)"))

        bad_design_checks(wd, tool, work)
        host_checks(tool, server, out)
    except (RuntimeError, OSError, KeyError, TypeError) as e:
        fail("%s: %s" % (type(e).__name__, e))
    finally:
        if wd:
            wd.quit()
        rc = server.stop()
        shutil.rmtree(work, ignore_errors=True)
    print("screenshots in %s" % out)
    print("%d passed, %d failed" % (len(passed), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
