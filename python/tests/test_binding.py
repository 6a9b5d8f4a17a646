"""The Python binding against closed forms and against the command line, bit for bit.

Run: BUBBLECAST_LIB_DIR=build/release /usr/bin/python3 -m pytest python/tests
(CTest runs it as python_binding, with the build's libraries and tool.)
"""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "python"))

import bubblecast as bc  # noqa: E402

CLI = os.environ.get("BC_CLI", os.path.join(SOURCE, "build", "release", "bubblecast"))
EXAMPLES = os.path.join(SOURCE, "examples")
VPS16 = {"material": "VPS-16", "cast": {"radius": "1.6mm"}}

# What differs between two runs of the same input: wall time and memory, nothing else.
VOLATILE = {"seconds", "bytes", "command_line", "elapsed", "peak_rss"}


def cli_json(*args):
    """The tool's JSON for `bubblecast args... --format json`, by a subprocess."""
    p = subprocess.run([CLI, *args, "--format", "json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def assert_same(a, b, path="$"):
    """Equal to the last bit (NumPy arrays against JSON lists), volatile keys aside."""
    if isinstance(a, dict):
        assert isinstance(b, dict), path
        keys = (set(a) | set(b)) - VOLATILE
        for k in sorted(keys):
            assert k in a and k in b, "%s.%s present on one side only" % (path, k)
            assert_same(a[k], b[k], path + "." + k)
    elif isinstance(a, np.ndarray):
        bb = np.asarray(b, dtype=np.float64)
        assert a.shape == bb.shape, path
        assert np.array_equal(a, bb, equal_nan=True), "%s differs: %r vs %r" % (path, a, bb)
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, "%s[%d]" % (path, i))
    elif isinstance(a, float) and isinstance(b, (int, float)) and not isinstance(b, bool):
        assert a == b or (math.isnan(a) and math.isnan(b)), "%s: %r vs %r" % (path, a, b)
    else:
        assert a == b, "%s: %r vs %r" % (path, a, b)


def test_version_is_the_tools():
    p = subprocess.run([CLI, "--version"], capture_output=True, text=True)
    assert p.stdout.strip() == "bubblecast " + bc.version()


def test_film_thickness_is_eq1():
    ca = np.logspace(-3, 1, 41)
    R, beta = 2.4e-3, 2.65
    c = 1.34 * ca ** (2.0 / 3.0)
    h = bc.film_thickness(ca, R, beta)
    assert isinstance(h, np.ndarray) and h.shape == ca.shape and h.dtype == np.float64
    np.testing.assert_allclose(h, R * c / (1 + beta * c), rtol=1e-14, atol=0)
    assert isinstance(bc.film_thickness(3.0, R), float)


def test_eq2_closed_form_and_inverse():
    d = bc.resolve(VPS16)
    m = d["material"]
    R, g = d["cast"]["radius"], d["cast"]["gravity"]
    mu0, tc, n, rho = m["mu0"], m["cure_time"], m["exponent"], m["density"]
    wait = np.linspace(0.0, 0.7 * tc, 15)  # beyond, the membrane outgrows the 1.6 mm tube
    h = bc.membrane_from_wait(wait, VPS16)
    closed = np.sqrt(3 * mu0 * R * (n + 1) * tc ** n / (2 * rho * g * (tc - wait) ** (n + 1)))
    np.testing.assert_allclose(h, closed, rtol=1e-13, atol=0)
    back = bc.wait_for_membrane(h, VPS16)
    np.testing.assert_allclose(back, wait, rtol=0, atol=1e-9 * tc)
    with pytest.raises(bc.Error) as e:
        bc.membrane_from_wait(0.9 * tc, VPS16)
    assert "not thinner than the tube's radius" in str(e.value)


def test_viscosity_power_law():
    m = bc.resolve(None)["material"]
    t = np.linspace(0, 0.95 * m["cure_time"], 11)
    np.testing.assert_allclose(bc.viscosity(t),
                               m["mu0"] * (1 - t / m["cure_time"]) ** (-m["exponent"]),
                               rtol=1e-14)


def test_scaling_law_is_eq3_and_the_clis():
    h_f = 165e-6
    p = np.linspace(0, 30e3, 31)
    k, flags = bc.scaling_curvature(p, h_f, VPS16)
    d = bc.resolve(VPS16)
    R, G = d["cast"]["radius"], d["material"]["shear_modulus"]
    # kappa R = C ((P / G) (R / h_f)^((alpha - 1) / alpha))^alpha, C = 0.52, alpha = 3.72
    # (the paper's Eq. 3, Jones et al., Nature 599, 229, 2021)
    np.testing.assert_allclose(k * R, 0.52 * ((p / G) * (R / h_f) ** (2.72 / 3.72)) ** 3.72,
                               rtol=1e-13)
    assert "outside_fit" in flags
    cli = cli_json("bend", "--hf", "165um", "--material", "VPS-16", "--radius", "1.6mm",
                   "--model", "scaling", "--pressure", "0:30kPa:31")
    assert_same(k, cli["scaling"]["kappa"])


def test_cast_equals_the_cli_bit_for_bit():
    for design in (None, os.path.join(EXAMPLES, "reference.json")):
        c = bc.cast(design)
        cli = cli_json("cast", *([design] if design else []))
        for key in ("radius", "ca", "speed", "flow_rate", "h_i", "h_f", "h_f_eq2", "bond",
                    "capillary_length", "deposited_area"):
            assert c[key] == cli[key], key
        assert c["viscosity"] == cli["viscosity_at_injection"]
        assert_same(c["psi"], cli["profile"]["psi"])
        assert_same(c["h"], cli["profile"]["h"])
        assert c["flags"] == cli["flags"]
        # the apex film is the membrane, and the wall thickens towards the bath
        assert c["h"][0] == pytest.approx(c["h_f"], rel=1e-12)
        assert c["h"][-1] > c["h"][0]


def args_nop(args):
    """The arguments without the pressure (a pump prescribes the volume)."""
    return {k: v for k, v in args.items() if k != "pressure"}


def test_commands_are_the_clis():
    args = dict(hf="165um", material="VPS-16", radius="1.6mm", pressure="0:30kPa:7")
    py = bc.bend(model="all", **args)
    cli = cli_json("bend", "--model", "all", "--hf", "165um", "--material", "VPS-16",
                   "--radius", "1.6mm", "--pressure", "0:30kPa:7")
    assert_same(py, cli)
    assert py["energy"]["kappa"].dtype == np.float64

    # a syringe pump through the pressure maximum, and a stiffening elastomer that snaps
    py = bc.bend(model="fem,energy", control="volume", volume="1:4:7", **args_nop(args))
    cli = cli_json("bend", "--model", "fem,energy", "--control", "volume", "--volume", "1:4:7",
                   "--hf", "165um", "--material", "VPS-16", "--radius", "1.6mm")
    assert_same(py, cli)
    assert "past_limit" in py["fem"]["point_flags"][-1]
    gent = {"material": {"base": "VPS-16", "elastic": {"model": "gent", "jm": 50}},
            "cast": {"radius": "1.6mm"}}
    py = bc.bend(gent, model="fem", pressure="0:60kPa:7", hf="165um")
    assert py["fem"]["snap_through"]["found"]
    assert any("snap_through" in f for f in py["fem"]["point_flags"])

    py = bc.rod("hang", material="VPS-16", radius="1.6mm", hf="0.17mm", length="320mm",
                pressure="0:30kPa:16")
    cli = cli_json("rod", "--scenario", "hang", "--material", "VPS-16", "--radius", "1.6mm",
                   "--hf", "0.17mm", "--length", "320mm", "--pressure", "0:30kPa:16")
    assert_same(py, cli)
    assert py["tip"].shape == (len(py["pressure"]), 3)

    fingers = os.path.join(EXAMPLES, "fig1c_fingers.json")
    py = bc.program(fingers, samples=500)
    cli = cli_json("design", fingers, "--samples", "500")
    assert_same(py, cli)


def test_a_design_as_a_dict_is_its_file(tmp_path):
    design = {"material": "VPS-16", "cast": {"radius": "1.6mm", "wait": "5min"}}
    path = tmp_path / "d.json"
    path.write_text(json.dumps(design))
    assert_same(bc.cast(design), bc.cast(str(path)))
    assert_same(bc.cast_report(design), cli_json("cast", str(path)))


@pytest.mark.parametrize("example", [None, "fig1c_fingers.json", "turned_halves.json"])
def test_run_is_the_chain_the_command_line_writes(tmp_path, example):
    # bc.run() is the library's chain; bubblecast run writes each stage's JSON from the same
    # results: every stage's result equal, to the last bit
    design = os.path.join(EXAMPLES, example) if example else None
    r = bc.run(design)
    out = tmp_path / "r"
    subprocess.run([CLI, "run"] + ([design] if design else []) + ["--out", str(out)],
                   check=True, capture_output=True)
    with open(out / "run.json") as f:
        written = json.load(f)
    mine = {s["stage"]: s for s in r["stages"]}
    theirs = {s["stage"]: s for s in written["results"]["stages"]}
    assert set(mine) == set(theirs)
    for stage, s in theirs.items():
        assert s["status"] == 0 and mine[stage]["status"] == "BC_OK", (stage, mine[stage])
        assert_same(mine[stage]["result"], s["result"])
    assert mine["cast"]["result"]["h_f"] == bc.cast(design)["h_f"]


def test_errors_name_the_field(tmp_path):
    with pytest.raises(bc.Error) as e:
        bc.cast({"cast": {"radus": "2mm"}})
    assert "cast.radus" in str(e.value) and "radius" in str(e.value)
    typo = tmp_path / "typo.json"
    typo.write_text('{"cast": {"radus": "2mm"}}')
    with pytest.raises(bc.Error) as e:
        bc.cast(str(typo))
    assert str(typo) in str(e.value) and "cast.radus" in str(e.value)  # the file named
    with pytest.raises(FileNotFoundError):
        bc.cast(str(tmp_path / "none.json"))
    with pytest.raises(bc.Error) as e:
        bc.membrane_from_wait([100.0, 2000.0])
    assert "wait[1]" in str(e.value) and "2000 s" in str(e.value)
    with pytest.raises(bc.Error) as e:
        bc.rod("free", length="-1mm")
    assert e.value.code == 2 and "--length -1mm: must be in (0, 100] m" in str(e.value)
    with pytest.raises(ValueError):
        bc.film_thickness(np.ones((2, 2)), 1e-3)
    with pytest.raises(TypeError):
        bc.film_thickness([1 + 2j], 1e-3)
    with pytest.raises(bc.Error) as e:
        bc.wait_for_membrane(3e-3, VPS16)  # thicker than the tube
    assert "must be in (0, 0.0016) m" in str(e.value)
    with pytest.raises(bc.Error) as e:
        bc.scaling_curvature([1e300], 165e-6, VPS16)
    assert "overflows" in str(e.value)
    assert bc.film_thickness([], 1e-3).shape == (0,)


def test_numbers_are_the_same_under_a_comma_locale(tmp_path):
    # A host that sets a locale with a decimal comma (de_DE) must get the same numbers: the
    # library reads and writes its text in the C locale of the calling thread.
    import locale
    import re
    import shutil
    import subprocess
    if not shutil.which("localedef"):
        pytest.skip("localedef (Debian's locales) is not installed")
    made = subprocess.run(["localedef", "-i", "de_DE", "-f", "UTF-8", str(tmp_path / "de_DE.UTF-8")],
                          capture_output=True)
    if not (tmp_path / "de_DE.UTF-8").exists():
        pytest.skip("localedef could not make de_DE.UTF-8: %s" % made.stderr.decode()[:200])
    args = dict(hf="165um", length="60mm", pressure="0:15kPa:4")
    before = bc.rod("block", **args)
    old_path, old = os.environ.get("LOCPATH"), locale.setlocale(locale.LC_ALL)
    os.environ["LOCPATH"] = str(tmp_path)
    try:
        locale.setlocale(locale.LC_ALL, "de_DE.UTF-8")
        assert locale.format_string("%.1f", 1.5) == "1,5"  # the locale is in force
        after = bc.rod("block", **args)
        parsed = bc.rod("block", hf="0.165mm", length="0.06", pressure="0:15000:4")
    finally:
        locale.setlocale(locale.LC_ALL, old)
        if old_path is None:
            os.environ.pop("LOCPATH", None)
        else:
            os.environ["LOCPATH"] = old_path
    for r in (after, parsed):
        assert_same(r, before)


def test_fit_bend_matches_the_tool(tmp_path):
    """fit_bend fits a table as `bubblecast fit-bend --format json` does, from its file or
    its text, and refuses a bad option with the tool's message."""
    table = os.path.join(SOURCE, "tests", "data", "bend_synthetic.csv")
    r = bc.fit_bend(table, radius="1.6mm", material="VPS-16")
    out = subprocess.run([CLI, "fit-bend", table, "--radius", "1.6mm", "--material", "VPS-16",
                          "--format", "json"], capture_output=True, text=True, check=True)
    tool = json.loads(out.stdout)
    assert r["prefactor"] == tool["prefactor"] and r["exponent"] == tool["exponent"]
    assert r["used"] == 30 and abs(r["exponent"] - 3.72) < 3 * r["exponent_se"]
    text = open(table).read()
    assert bc.fit_bend(text, radius=1.6e-3, material="VPS-16")["exponent"] == r["exponent"]
    with pytest.raises(bc.Error) as e:
        bc.fit_bend(table, radius="1.6mm")
    assert e.value.code == 2 and "no shear modulus" in str(e.value)


def test_measure_matches_the_tool(tmp_path):
    """measure reads a photograph as `bubblecast measure` does, and refuses a missing scale
    with the tool's message."""
    from PIL import Image, ImageDraw
    pic = str(tmp_path / "section.png")
    im = Image.new("L", (600, 600), 230)
    d = ImageDraw.Draw(im)
    d.ellipse((60, 60, 540, 540), fill=40)
    d.ellipse((150, 80, 450, 380), fill=230)
    im.save(pic)
    r = bc.measure("section", pic, scale="200px/mm")
    out = subprocess.run([CLI, "measure", "section", pic, "--scale", "200px/mm", "--format",
                          "json"], capture_output=True, text=True, check=True)
    tool = json.loads(out.stdout)
    assert r["h_f"] == tool["h_f"] and r["radius"] == tool["radius"]
    assert abs(r["radius"] - 1.2e-3) < 2e-5  # the disc's 480 px across at 200 px/mm
    with pytest.raises(bc.Error) as e:
        bc.measure("section", pic)
    assert e.value.code == 2 and "--scale is needed" in str(e.value)
