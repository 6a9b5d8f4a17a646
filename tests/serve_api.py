#!/usr/bin/env python3
"""The studio's JSON endpoints against the command line.

`bubblecast serve` runs the library's experiments on the design POSTed to it, with the
command's options as query parameters. Each endpoint must answer exactly what the command
prints with --format json for the same design and options (the wall-clock timings aside),
refuse a bad design or option with 400 and the command's own message, stop a request that a
newer one from the same page replaces (409), and listen on the loopback address unless told
otherwise.

usage: serve_api.py BUBBLECAST SOURCE_DIR WORK_DIR
"""
import http.client
import json
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time

CLI, SRC, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(WORK, exist_ok=True)
DESIGN = os.path.join(SRC, "examples", "reference.json")
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def start(*args):
    p = subprocess.Popen([CLI, "serve", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    line = p.stdout.readline()
    m = re.match(r"bubblecast studio: http://(\S+):(\d+)/$", line.strip())
    if not m:
        p.kill()
        sys.exit("serve printed no address: %r %s" % (line, p.stderr.read()))
    return p, m.group(1), int(m.group(2))


def request(port, method, path, body=None, headers=None, host="127.0.0.1"):
    c = http.client.HTTPConnection(host, port, timeout=300)
    h = {"Content-Type": "application/json"}
    h.update(headers or {})
    c.request(method, path, body=body, headers={k: v for k, v in h.items() if v is not None})
    r = c.getresponse()
    data = r.read().decode()
    c.close()
    return r.status, data


TIMING = re.compile(r'"(seconds|time_s)":\s*[-+0-9.eE]+')


def masked(text):
    """The JSON with its wall-clock timings blanked: the one part that differs run to run."""
    return TIMING.sub(r'"\1": 0', text)


def cli(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=600)
    return r.returncode, r.stdout, r.stderr


def cli_message(stderr):
    lines = [l for l in stderr.splitlines() if l.startswith("bubblecast: error: ")]
    return lines[-1][len("bubblecast: error: "):] if lines else stderr.strip()


proc, host, port = start(DESIGN, "--port", "0")
check(host == "127.0.0.1", "serve listens on 127.0.0.1 by default (printed %s)" % host)
# the kernel's table of listening sockets: this port bound to 127.0.0.1 only
listening = []
with open("/proc/net/tcp") as f:
    for row in f.read().splitlines()[1:]:
        local, state = row.split()[1], row.split()[3]
        if state == "0A" and int(local.split(":")[1], 16) == port:
            listening.append(local.split(":")[0])
check(listening == ["0100007F"], "the socket is bound to the loopback address only (%s)" % listening)

body = open(DESIGN).read()

# ---- every endpoint answers what the command prints -----------------------------------
cases = [
    ("/api/cast", ["cast", DESIGN]),
    ("/api/bend?pressure=0:40kPa:9&model=scaling,energy",
     ["bend", DESIGN, "--pressure", "0:40kPa:9", "--model", "scaling,energy"]),
    ("/api/rod?scenario=free&pressure=0:20kPa:5&shapes=2",
     ["rod", DESIGN, "--scenario", "free", "--pressure", "0:20kPa:5", "--shapes", "2"]),
    ("/api/rod?scenario=hang&pressure=0:30kPa:31",
     ["rod", DESIGN, "--scenario", "hang", "--pressure", "0:30kPa:31"]),
    ("/api/rod?scenario=block&pressure=12kPa&nodes=60&planar",
     ["rod", DESIGN, "--scenario", "block", "--pressure", "12kPa", "--nodes", "60", "--planar"]),
    ("/api/rod?scenario=free&motion=0.2s&pressure=0:10kPa:5&program=sine",
     ["rod", DESIGN, "--scenario", "free", "--motion", "0.2s", "--pressure", "0:10kPa:5",
      "--program", "sine"]),
    ("/api/run", ["run", DESIGN, "--out", os.path.join(WORK, "run")]),
]
for path, args in cases:
    status, text = request(port, "POST", path, body)
    rc, out, err = cli(*args, "--format", "json")
    same = status == 200 and rc == 0 and masked(text) == masked(out)
    check(same, "POST %s answers what `bubblecast %s --format json` prints (%d bytes; "
          "status %d, exit %d)" % (path, " ".join(a if a != DESIGN else "DESIGN" for a in args),
                                   len(text), status, rc))
    if not same and status == 200 and rc == 0:
        a, b = masked(text).splitlines(), masked(out).splitlines()
        k = next((i for i in range(min(len(a), len(b))) if a[i] != b[i]), min(len(a), len(b)))
        print("     first difference at line %d:\n     serve: %s\n     cli:   %s"
              % (k + 1, a[k] if k < len(a) else "", b[k] if k < len(b) else ""))

# the shapes the page draws: the last centerline ends at the tip the JSON reports
status, text = request(port, "POST", "/api/rod?scenario=free&pressure=20kPa&shapes=1", body)
j = json.loads(text)
check(status == 200 and len(j["shapes"]) == 1 and len(j["shapes"][0]["centerline"]) == 101 and
      j["shapes"][0]["centerline"][-1] == j["tip"][-1],
      "rod shapes=1: one centerline of 101 nodes ending at the tip")

# the design it started with, and the materials
status, text = request(port, "GET", "/api/design")
started = json.loads(text) if status == 200 else {}
status2, cast_of_started = request(port, "POST", "/api/cast", text)
rc, out, _ = cli("cast", DESIGN, "--format", "json")
check(status == 200 and status2 == 200 and masked(cast_of_started) == masked(out),
      "GET /api/design gives the design back, which casts as the file does")
status, text = request(port, "GET", "/api/materials")
rc, out, _ = cli("materials", "--format", "json")
check(status == 200 and text == out, "GET /api/materials answers `bubblecast materials --format json`")

# ---- bad requests: 400 with the command's message --------------------------------------
bad_file = os.path.join(WORK, "bad.json")
bad = [
    ("/api/rod?scenario=free&pressure=abc", body, ["rod", DESIGN, "--scenario", "free", "--pressure", "abc"]),
    ("/api/rod?scenario=free&colour=red", body, ["rod", DESIGN, "--scenario", "free", "--colour", "red"]),
    ("/api/rod?scenario=hang&gravity", body, ["rod", DESIGN, "--scenario", "hang", "--gravity"]),
    ("/api/rod?scenario=lift", body, ["rod", DESIGN, "--scenario", "lift"]),
    ("/api/rod?pressure=10kPa", body, ["rod", DESIGN, "--pressure", "10kPa"]),
    ("/api/rod?scenario=free&nodes=1", body, ["rod", DESIGN, "--scenario", "free", "--nodes", "1"]),
    ("/api/rod?scenario=free&length=-3cm", body, ["rod", DESIGN, "--scenario", "free", "--length", "-3cm"]),
    ("/api/rod?scenario=free&bend-angle=4", body, ["rod", DESIGN, "--scenario", "free", "--bend-angle", "4"]),
    ("/api/bend?model=magic", body, ["bend", DESIGN, "--model", "magic"]),
    ("/api/bend?pressure=10kPa:0:5", body, ["bend", DESIGN, "--pressure", "10kPa:0:5"]),
    ("/api/bend?section=uniform", body, ["bend", DESIGN, "--section", "uniform"]),
    ("/api/cast", '{"cast": {"radius": -0.001}}', ["cast", bad_file]),
    ("/api/cast", '{"cast": {"radius": "3 parsecs"}}', ["cast", bad_file]),
    ("/api/rod?scenario=free", '{"cast": {"radus": "2mm"}}', ["rod", bad_file, "--scenario", "free"]),
    ("/api/bend", '{"cast": ', ["bend", bad_file]),
    ("/api/run", '[1, 2]', ["run", bad_file, "--out", os.path.join(WORK, "badrun")]),
]
for path, b, args in bad:
    with open(bad_file, "w") as f:
        f.write(b)
    status, text = request(port, "POST", path, b)
    rc, _, err = cli(*args)
    message = json.loads(text).get("error", "") if text.startswith("{") else text
    expected = cli_message(err).replace(bad_file, "design")
    check(status == 400 and rc == 2 and message == expected,
          "POST %s %s: 400 with the command's message (%d: %s | cli: %s)"
          % (path, b[:30] if b is not body else "DESIGN", status, message, expected))

# ---- HTTP's own refusals ---------------------------------------------------------------
status, _ = request(port, "POST", "/api/rod?scenario=free", body, {"Content-Type": "text/plain"})
check(status == 415, "a body that is not declared JSON is refused (415: a form of another site)")
status, _ = request(port, "GET", "/api/rod")
check(status == 405, "GET on an experiment is refused (405)")
status, _ = request(port, "POST", "/api/sing", body)
check(status == 404, "an unknown endpoint is 404")
status, _ = request(port, "GET", "/studio/../../etc/passwd")
check(status == 404, "a path outside the page's files is 404")
status, _ = request(port, "GET", "/api/design", headers={"Host": "rebind.example:%d" % port})
check(status == 403, "a Host that is not this machine is refused (403: DNS rebinding)")
# a body over 4 MiB is refused from its header, before a byte of it is read
sock = socket.create_connection(("127.0.0.1", port), timeout=30)
sock.sendall(b"POST /api/rod?scenario=free HTTP/1.1\r\nHost: 127.0.0.1\r\n"
             b"Content-Type: application/json\r\nContent-Length: 5242880\r\n\r\n")
head = sock.recv(4096).decode("latin-1")
sock.close()
check(head.startswith("HTTP/1.1 413"), "a body over 4 MiB is refused from its header (413)")

# what the query itself gets wrong, as the command line does
for path, want in [("/api/rod?scenario=free&scenario=hang", "option --scenario given twice"),
                   ("/api/rod?scenario=free&pressure=%ff", "the query is not UTF-8"),
                   ("/api/rod?scenario=free&nodes=100000&pressure=0:30kPa:100",
                    "the studio runs at most")]:
    status, text = request(port, "POST", path, body)
    check(status == 400 and want in json.loads(text)["error"],
          "%s: 400, %s (%s)" % (path, want, text.strip()[:120]))
status, text = request(port, "POST", "/api/cast", '{"material": "@/etc/passwd"}')
check(status == 400 and "may name no files" in text, "a design sent names no file (%s)" % text.strip())
status, text = request(port, "POST", "/api/cast", '{"material": "VPS-32"}\u0000junk')
check(status == 400 and "NUL" in text, "a body with a NUL byte is refused")
status, text = request(port, "POST", "/api/cast", body, {"Content-Type": "Application/JSON; charset=utf-8"})
check(status == 200, "the media type is matched case-insensitively")
status, text = request(port, "POST", "/api/cast", body, {"Content-Type": "application/jsonx"})
check(status == 415, "application/jsonx is not JSON")
status, text = request(port, "POST", "/api/cast", body, {"X-Bubblecast-Client": "x" * 80})
check(status == 400, "a client id over 63 characters is refused")

# ---- a request replaced by a newer one from the same page stops -------------------------
slow = "/api/rod?scenario=free&motion=200s&pressure=0:30kPa:4000&nodes=200&program=sine&period=1s"
answers = {}


def run(name, path, client):
    answers[name] = request(port, "POST", path, body, {"X-Bubblecast-Client": client})


t0 = time.monotonic()
a = threading.Thread(target=run, args=("old", slow, "page-1"))
a.start()
time.sleep(1.0)
other = threading.Thread(target=run, args=("other", "/api/rod?scenario=free&pressure=5kPa", "page-2"))
other.start()
other.join()
check(a.is_alive(), "a request from another page does not stop it")
b = threading.Thread(target=run, args=("new", "/api/rod?scenario=free&pressure=5kPa", "page-1"))
b.start()
a.join()
b.join()
elapsed = time.monotonic() - t0
old_status, old_text = answers["old"]
check(old_status == 409 and json.loads(old_text).get("cancelled") is True,
      "the replaced request answers 409 cancelled (%d, after %.2f s)" % (old_status, elapsed))
check(answers["new"][0] == 200 and answers["other"][0] == 200, "the newer requests answer 200")

# ---- a page that hangs up stops its computation -----------------------------------------
def cpu_seconds(pid):
    f = open("/proc/%d/stat" % pid).read().rsplit(")", 1)[1].split()
    return (int(f[11]) + int(f[12])) / os.sysconf("SC_CLK_TCK")


payload = body.encode()
sock = socket.create_connection(("127.0.0.1", port), timeout=30)
sock.sendall(("POST %s HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
              "Content-Length: %d\r\n\r\n" % (slow, len(payload))).encode() + payload)
time.sleep(1.0)
busy0 = cpu_seconds(proc.pid)
time.sleep(1.0)
busy = cpu_seconds(proc.pid) - busy0
sock.close()
time.sleep(1.0)
idle0 = cpu_seconds(proc.pid)
time.sleep(2.0)
idle = cpu_seconds(proc.pid) - idle0
check(busy > 0.15 and idle < 0.2, "a page that hangs up stops its computation (CPU %.2f s in the "
      "second before, %.2f s in the 2 s after)" % (busy, idle))

# ---- the page's files, built into the tool ---------------------------------------------
status, text = request(port, "GET", "/")
if os.path.exists(os.path.join(SRC, "web", "studio", "index.html")):
    check(status == 200 and "<html" in text.lower(), "GET / serves the studio's page")
    if os.path.exists(os.path.join(SRC, "web", "package.json")):
        for name in ("three.module.js", "three.core.js", "OrbitControls.js"):
            status, text = request(port, "GET", "/vendor/" + name)
            check(status == 200 and len(text) > 1000, "GET /vendor/%s serves the pinned three.js" % name)

# SIGTERM in the middle of a computation: it stops at its next step, the studio exits
t = threading.Thread(target=run, args=("busy", slow, "page-9"))
t.start()
time.sleep(1.0)
t0 = time.monotonic()
proc.send_signal(signal.SIGTERM)
try:
    rc = proc.wait(timeout=10)
except subprocess.TimeoutExpired:
    proc.kill()
    rc = -1
t.join()
check(rc == 0 and time.monotonic() - t0 < 3,
      "SIGTERM stops the studio cleanly, a computation running (exit %d in %.2f s; it answered "
      "%s)" % (rc, time.monotonic() - t0, answers.get("busy", ("-",))[0]))

# ---- another address only when asked ---------------------------------------------------
p2, host2, port2 = start("--host", "0.0.0.0", "--port", "0")
err_line = ""
p2.send_signal(signal.SIGINT)
rc2 = p2.wait(timeout=10)
err_line = p2.stderr.read()
check(host2 == "0.0.0.0" and "anyone who reaches this address" in err_line and rc2 == 0,
      "--host 0.0.0.0 listens on every address, with a warning (SIGINT stops it)")

print("%d checks failed" % len(failures) if failures else "all checks passed")
sys.exit(1 if failures else 0)
