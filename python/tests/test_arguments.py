"""The binding's arguments: every public function refuses a value of the wrong kind before
anything reaches C (ctypes would turn None into NaN, True into 1, and cut a string at a
NUL), with a TypeError or a ValueError whose message opens with the argument's name.

Run: BUBBLECAST_LIB_DIR=build/release /usr/bin/python3 -m pytest python/tests
"""

import json
import os
import pathlib
import re
import subprocess
import sys
import textwrap

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "python"))

import bubblecast as bc  # noqa: E402

EXAMPLES = os.path.join(SOURCE, "examples")
FINGERS = os.path.join(EXAMPLES, "fig1c_fingers.json")


def refused(call, exc, name, what):
    """call() raises exc (and not the library's Error), its message opening with the
    argument's name (an index, a dict's keys, the option's flag or the value may follow)
    and saying what."""
    with pytest.raises(exc) as e:
        call()
    assert not isinstance(e.value, (bc.Error, json.JSONDecodeError))
    msg = str(e.value)
    assert re.match(re.escape(name) + r"(\[[^]]*\])*( \(--[\w-]+\))?( = \S+)?: ", msg), msg
    assert what in msg, msg
    return msg


# --- arrays: the element-wise model functions -------------------------------------------

ARRAY_ARGS = {  # entry point: (a call with the value under test, the argument's name)
    "film_thickness": (lambda v: bc.film_thickness(v, 1.6e-3), "ca"),
    "viscosity": (lambda v: bc.viscosity(v), "t"),
    "membrane_from_wait": (lambda v: bc.membrane_from_wait(v), "wait"),
    "wait_for_membrane": (lambda v: bc.wait_for_membrane(v), "h_f"),
    "scaling_curvature": (lambda v: bc.scaling_curvature(v, 165e-6), "pressure"),
}

BAD_ARRAYS = {
    "None": (None, TypeError, "expected a real number or array, got NoneType"),
    "True": (True, TypeError, "got bool (True)"),
    "numpy True": (np.True_, TypeError, "got bool"),
    "a string": ("0.01", TypeError, "got str ('0.01')"),
    "bytes": (b"0.01", TypeError, "got bytes"),
    "a dict": ({"value": 0.01}, TypeError, "got dict"),
    "a generator": ((v for v in [0.01]), TypeError, "got generator"),
    "None in a list": ([0.01, None], TypeError, "[1]: expected a real number, got NoneType"),
    "True in a list": ([0.01, True], TypeError, "[1]: expected a real number, got bool"),
    "a string in a list": ([0.01, "0.02"], TypeError, "[1]: expected a real number, got str"),
    "complex in a list": ([1 + 2j], TypeError, "[0]: expected a real number, got complex"),
    "an object array": (np.array([0.01, None], dtype=object), TypeError,
                        "expected a real array, got an array of object (")
                       ,
    "a bool array": (np.array([True, False]), TypeError, "got an array of bool"),
    "a string array": (np.array(["0.01", "0.02"]), TypeError, "got an array of str"),
    "a complex array": (np.array([1 + 2j]), TypeError, "got an array of complex"),
    "a date array": (np.array(["2021-11-10"], dtype="datetime64[D]"), TypeError,
                     "got an array of datetime64"),
    "a 2-d array": (np.full((2, 2), 0.01), ValueError, "not shape (2, 2)"),
    "nested lists": ([[0.01, 0.02]], ValueError, "not nested sequences"),
    "an int beyond a double": ([10 ** 400], ValueError, "beyond a double's range"),
}


@pytest.mark.parametrize("entry", sorted(ARRAY_ARGS))
@pytest.mark.parametrize("kind", sorted(BAD_ARRAYS))
def test_array_arguments_refuse_what_is_not_real_numbers(entry, kind):
    call, name = ARRAY_ARGS[entry]
    value, exc, what = BAD_ARRAYS[kind]
    refused(lambda: call(value), exc, name, what)


# --- real numbers: the scalars of the model functions ------------------------------------

REAL_ARGS = {
    "film_thickness radius": (lambda v: bc.film_thickness(0.01, v), "radius"),
    "film_thickness beta": (lambda v: bc.film_thickness(0.01, 1.6e-3, v), "beta"),
    "scaling_curvature h_f": (lambda v: bc.scaling_curvature([1e3], v), "h_f"),
}

BAD_REALS = {
    "None": (None, TypeError, "expected a real number, got NoneType"),
    "True": (True, TypeError, "got bool (True)"),
    "False": (False, TypeError, "got bool (False)"),
    "numpy True": (np.True_, TypeError, "got bool"),
    "a string with a unit": ("1.6mm", TypeError, "got str ('1.6mm')"),
    "bytes": (b"0.0016", TypeError, "got bytes"),
    "a list": ([1.6e-3], TypeError, "got list"),
    "an array": (np.array([1.6e-3]), TypeError, "got ndarray"),
    "complex": (1.6e-3 + 0j, TypeError, "got complex"),
    "a dict": ({"radius": 1.6e-3}, TypeError, "got dict"),
    "an int beyond a double": (10 ** 400, ValueError, "an integer of 401 digits"),
}


@pytest.mark.parametrize("entry", sorted(REAL_ARGS))
@pytest.mark.parametrize("kind", sorted(BAD_REALS))
def test_real_arguments_refuse_what_is_not_a_real_number(entry, kind):
    call, name = REAL_ARGS[entry]
    value, exc, what = BAD_REALS[kind]
    refused(lambda: call(value), exc, name, what)


def test_a_bad_scalar_is_refused_even_with_an_empty_array():
    refused(lambda: bc.film_thickness([], None), TypeError, "radius", "got NoneType")
    refused(lambda: bc.scaling_curvature([], True), TypeError, "h_f", "got bool")


# --- designs: every function that takes one ----------------------------------------------

DESIGN_ARGS = {
    "resolve": lambda d, tmp: bc.resolve(d),
    "cast": lambda d, tmp: bc.cast(d),
    "viscosity": lambda d, tmp: bc.viscosity(60.0, d),
    "membrane_from_wait": lambda d, tmp: bc.membrane_from_wait(60.0, d),
    "wait_for_membrane": lambda d, tmp: bc.wait_for_membrane(1e-4, d),
    "scaling_curvature": lambda d, tmp: bc.scaling_curvature([1e3], 1e-4, d),
    "cast_report": lambda d, tmp: bc.cast_report(d),
    "bend": lambda d, tmp: bc.bend(d),
    "rod": lambda d, tmp: bc.rod("free", d),
    "program": lambda d, tmp: bc.program(d),
    "run": lambda d, tmp: bc.run(d),
}

CIRCULAR = {"cast": {"radius": "2mm"}}
CIRCULAR["self"] = CIRCULAR

REFERENCE = os.path.join(EXAMPLES, "reference.json")

BAD_DESIGNS = {
    "an int": (5, TypeError, "expected a path, a dict, a JSON text or None, got int"),
    "a float": (2.5, TypeError, "got float"),
    "True": (True, TypeError, "got bool"),
    "a list": ([{"cast": {}}], TypeError, "got list"),
    "NUL in a JSON text": ('{"cast": {}}\0{"x": 1}', ValueError,
                           "contains a NUL character at index 12"),
    "NUL in JSON bytes": (b'{"cast": {}}\0{"x": 1}', ValueError,
                          "contains a NUL character at index 12"),
    "an empty file name": ("", ValueError, "an empty file name"),
    "NUL in a path": (REFERENCE + "\0.txt", ValueError,
                      "contains a NUL character at index %d" % len(REFERENCE)),
    "NUL in a pathlib path": (pathlib.Path(REFERENCE + "\0.txt"), ValueError,
                              "contains a NUL character"),
    "a lone surrogate in a JSON text": ('{"description": "VPS\ud800"}', ValueError,
                                        "not valid Unicode"),
    "NaN in a dict": ({"cast": {"radius": float("nan")}}, ValueError,
                      "design['cast']['radius'] = nan: not a finite number"),
    "inf in a dict's list": ({"mold": {"up": [0, 0, float("inf")]}}, ValueError,
                             "design['mold']['up'][2] = inf: not a finite number"),
    "NumPy -inf in a dict": ({"cast": {"ca": np.float64("-inf")}}, ValueError,
                             "design['cast']['ca'] = -inf: not a finite number"),
    "NaN in a NumPy array in a dict": ({"mold": {"up": np.array([0.0, np.nan, 1.0])}},
                                       ValueError, "design['mold']['up'][1] = nan"),
    "NUL in a dict's string": ({"description": "VPS-32\0 cast"}, ValueError,
                               "design['description']: contains a NUL character at index 6"),
    "a lone surrogate in a dict's string": ({"description": "VPS\udce9"}, ValueError,
                                            "design['description']: not valid Unicode"),
    "a key that is not a string": ({"cast": {1: "2mm"}}, TypeError,
                                   "design['cast']: key 1 is not a string"),
    "a set in a dict": ({"cast": {"radius": {"2mm"}}}, TypeError,
                        "design['cast']['radius']: expected a JSON value"),
    "an int beyond a double in a dict": ({"cast": {"ca": 10 ** 400}}, ValueError,
                                         "design['cast']['ca']: an integer of 401 digits"),
    "a dict holding itself": (CIRCULAR, ValueError, "design['self']: holds itself"),
}


@pytest.mark.parametrize("entry", sorted(DESIGN_ARGS))
@pytest.mark.parametrize("kind", sorted(BAD_DESIGNS))
def test_design_arguments_refuse_what_no_design_file_holds(entry, kind, tmp_path):
    value, exc, what = BAD_DESIGNS[kind]
    refused(lambda: DESIGN_ARGS[entry](value, tmp_path), exc, "design", what)
    assert not (tmp_path / "run").exists()  # refused before anything ran


# --- the commands' own arguments ----------------------------------------------------------

BAD_COMMAND_ARGS = {
    "rod's scenario None": (lambda: bc.rod(None), TypeError, "scenario",
                            "expected a scenario name (str), got NoneType"),
    "rod's scenario an int": (lambda: bc.rod(1), TypeError, "scenario", "got int"),
    "program's samples a float": (lambda: bc.program(FINGERS, samples=2.5), TypeError,
                                  "samples", "expected a whole number, got float"),
    "program's samples zero": (lambda: bc.program(FINGERS, samples=0), ValueError, "samples",
                               "must be in [1, 10000000]"),
    "out is the command line's": (lambda: bc.rod("free", out="x"), ValueError, "out",
                                  "bubblecast rod --out"),
    "format is the command line's": (lambda: bc.cast_report(format="csv"), ValueError,
                                     "format", "bubblecast cast --format"),
}


@pytest.mark.parametrize("kind", sorted(BAD_COMMAND_ARGS))
def test_command_arguments_are_checked(kind):
    call, exc, name, what = BAD_COMMAND_ARGS[kind]
    refused(call, exc, name, what)


OPTION_ARGS = {  # every function that takes **options, with the option hf
    "cast_report": lambda v: bc.cast_report(hf=v),
    "bend": lambda v: bc.bend(hf=v),
    "rod": lambda v: bc.rod("free", hf=v),
    "program": lambda v: bc.program(FINGERS, hf=v),
}

BAD_OPTIONS = {
    "a dict": ({"value": "165um"}, TypeError,
               "expected a string, a path or a real number, got dict"),
    "a set": ({"165um"}, TypeError, "got set"),
    "complex": (1.65e-4j, TypeError, "got complex"),
    "None in a list": (["165um", None], TypeError, "got NoneType"),
    "True in a list": ([True], TypeError, "got bool (True)"),
    "a nested list": ([["165um"]], TypeError, "got list"),
    "an empty list": ([], ValueError, "an empty list"),
    "a NUL": ("165\0um", ValueError, "contains a NUL character at index 3"),
    "a lone surrogate": ("165\udcb5m", ValueError, "not valid Unicode"),
    "a 2-d array": (np.full((2, 2), 1e-4), ValueError, "not shape (2, 2)"),
    "a bool array": (np.array([True]), TypeError, "got an array of bool"),
}


@pytest.mark.parametrize("entry", sorted(OPTION_ARGS))
@pytest.mark.parametrize("kind", sorted(BAD_OPTIONS))
def test_options_refuse_what_is_no_command_line_word(entry, kind):
    value, exc, what = BAD_OPTIONS[kind]
    msg = refused(lambda: OPTION_ARGS[entry](value), exc, "hf", what)
    assert "(--hf)" in msg


def test_a_nan_option_is_the_tools_refusal():
    # a float option goes through as its text; the tool names it and its value
    with pytest.raises(bc.Error) as e:
        bc.bend(hf=float("nan"))
    assert e.value.code == 2 and "hf" in str(e.value) and "nan" in str(e.value)


# --- what is accepted, and how ------------------------------------------------------------

def test_ints_and_numpy_numbers_are_reals():
    ref = bc.film_thickness(np.array([1.0, 2.0, 3.0]), 2.0, 3.0)
    for ca in ([1, 2, 3], (1, 2.0, 3), range(1, 4), np.array([1, 2, 3]),
               np.array([1, 2, 3], dtype=np.uint8), np.array([1, 2, 3], dtype=np.float32),
               [np.int64(1), np.float32(2), np.float64(3)]):
        h = bc.film_thickness(ca, np.int32(2), 3)
        assert h.dtype == np.float64 and np.array_equal(h, ref), repr(ca)
    for ca in (2, np.float64(2.0), np.int16(2), np.array(2.0)):
        h = bc.film_thickness(ca, 2.0, 3.0)
        assert isinstance(h, float) and h == ref[1], repr(ca)
    k_int, _ = bc.scaling_curvature([10000], np.float32(1.5e-4))
    k_float, _ = bc.scaling_curvature([1e4], float(np.float32(1.5e-4)))
    assert np.array_equal(k_int, k_float)


EMPTY = {
    "film_thickness": lambda a: bc.film_thickness(a, 1.6e-3),
    "viscosity": lambda a: bc.viscosity(a),
    "membrane_from_wait": lambda a: bc.membrane_from_wait(a),
    "wait_for_membrane": lambda a: bc.wait_for_membrane(a),
    "scaling_curvature": lambda a: bc.scaling_curvature(a, 165e-6)[0],
}


@pytest.mark.parametrize("entry", sorted(EMPTY))
@pytest.mark.parametrize("empty", [[], (), np.array([]), np.array([], dtype=np.int64)],
                         ids=["list", "tuple", "float array", "int array"])
def test_an_empty_array_gives_an_empty_array(entry, empty):
    out = EMPTY[entry](empty)
    assert isinstance(out, np.ndarray) and out.shape == (0,) and out.dtype == np.float64


def test_an_empty_array_still_checks_the_design_and_the_scalars():
    with pytest.raises(bc.Error) as e:
        bc.viscosity([], {"cast": {"radus": "2mm"}})
    assert "cast.radus" in str(e.value)
    with pytest.raises(bc.Error) as e:
        bc.film_thickness([], float("nan"))
    assert "radius = nan m" in str(e.value)
    assert bc.scaling_curvature([], 165e-6)[1] == []


def test_a_dict_design_takes_numpy_numbers_as_numbers():
    plain = {"material": "VPS-16", "cast": {"radius": 1.6e-3, "ca": 3, "wait": 300.0},
             "mold": {"up": [0, 0, 1], "pieces": [{"type": "arc", "radius": 0.025,
                                                   "angle": "180deg"}]}}
    numpy = {"material": "VPS-16",
             "cast": {"radius": np.float64(1.6e-3), "ca": np.int64(3),
                      "wait": np.float32(300.0)},
             "mold": {"up": np.array([0, 0, 1]),
                      "pieces": [{"type": "arc", "radius": np.float64(0.025),
                                  "angle": "180deg"}]}}
    assert bc.resolve(numpy) == bc.resolve(plain)


def test_a_design_in_bytes_is_its_text_and_a_pathlike_is_always_a_path(tmp_path):
    assert bc.resolve(b'  {"material": "VPS-16"}') == bc.resolve({"material": "VPS-16"})
    path = tmp_path / "d.json"
    path.write_text('{"material": "VPS-16"}')
    assert bc.resolve(path) == bc.resolve(os.fsencode(str(path)))
    with pytest.raises(FileNotFoundError):
        bc.resolve(tmp_path / '{"material": "VPS-16"}')


def test_a_design_file_named_like_an_option_is_a_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    pathlib.Path("-v.json").write_text('{"material": "VPS-16"}')
    assert bc.cast_report("-v.json")["h_f"] == bc.cast({"material": "VPS-16"})["h_f"]


def test_help_and_files_are_the_command_lines():
    # the binding returns results; help, files and formats belong to bubblecast itself
    for call in (lambda: bc.cast_report(help=True), lambda: bc.bend(help=True),
                 lambda: bc.rod(help=True), lambda: bc.program(FINGERS, out="x")):
        with pytest.raises(ValueError) as e:
            call()
        assert "bubblecast " in str(e.value)


# --- what the library must refuse, as a Python exception ----------------------------------

def test_a_spline_mold_turning_back_is_an_error_not_a_crash():
    # The spline's points run back along x; the library must refuse the piece, not take
    # the process down. A subprocess, so that a crash fails this test and no other.
    code = textwrap.dedent("""
        import sys
        sys.path.insert(0, %r)
        import bubblecast as bc
        try:
            bc.cast({"mold": {"pieces": [{"type": "spline", "points": [
                ["70mm", 0, 0], ["40mm", 0, 0], ["8mm", 0, 0], ["99mm", 0, 0]]}]}})
        except bc.Error as e:
            print(e)
            sys.exit(3)
        sys.exit(4)
    """ % os.path.join(SOURCE, "python"))
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 3, "exit %d (3: bubblecast.Error, 4: accepted, <0: a signal)\n%s" \
        % (p.returncode, p.stderr[-2000:])
    assert "mold.pieces[0]" in p.stdout, p.stdout


def test_a_description_that_is_not_utf8_is_refused(tmp_path):
    raw = b'{"description": "VPS-32 cast at 20 \xb0C", "material": "VPS-32"}'  # Latin-1
    path = tmp_path / "latin1.json"
    path.write_bytes(raw)
    for design in (raw, str(path)):
        with pytest.raises(bc.Error) as e:
            bc.resolve(design)
        assert "description" in str(e.value), str(e.value)
    with pytest.raises(bc.Error) as e:
        bc.cast_report(str(path))
    assert e.value.code == 2 and "description" in str(e.value), str(e.value)
