"""bubblecast from Python: a ctypes binding over libbubblecast and libbubblecast_cli.

Two layers, both over the shared libraries built by CMake (no compiled extension):

* The models' functions, element-wise over NumPy arrays, straight from libbubblecast
  (its flat interface, include/bubblecast/api.h): ``film_thickness`` (Eq. 1),
  ``viscosity``, ``membrane_from_wait`` (Eq. 2) and ``wait_for_membrane``,
  ``scaling_curvature`` (Eq. 3), ``cast`` (the whole cast: its numbers and the wall's
  profile h(psi)), ``resolve`` (a design with every field filled in).
* The tool's commands in-process (libbubblecast_cli): ``command`` and its shorthands
  ``cast_report``, ``bend``, ``rod``, ``program`` and ``run``. They run the same code as
  the ``bubblecast`` executable and return its JSON as a dict whose numeric lists are
  NumPy arrays: a Python call gives bit for bit what the command line gives.

A design is a path to a design file, a dict with a design file's keys (units as strings:
``{"cast": {"wait": "5min"}}``), a JSON text, or None for the bundled default design.
Failures raise ``bubblecast.Error`` with the library's message (the field, its value, its
unit and the allowed range) and the command's exit code.

The libraries are looked for in $BUBBLECAST_LIB_DIR, then in build/release of the source
tree this package sits in.
"""

import ctypes
import json
import os
import tempfile
import threading

import numpy as np

__all__ = [
    "Error", "version", "resolve", "film_thickness", "viscosity", "membrane_from_wait",
    "wait_for_membrane", "scaling_curvature", "cast", "command", "cast_report", "bend",
    "rod", "program", "run", "FLAGS",
]


class Error(RuntimeError):
    """A failed call: .code is the status (library) or exit code (command)."""

    def __init__(self, message, code):
        super().__init__(message)
        self.code = code


def _library_dirs():
    env = os.environ.get("BUBBLECAST_LIB_DIR")
    if env:
        yield env
    here = os.path.dirname(os.path.abspath(__file__))
    yield os.path.join(here, "..", "..", "build", "release")


def _load(name):
    tried = []
    for d in _library_dirs():
        path = os.path.join(d, name)
        tried.append(path)
        if os.path.exists(path):
            return ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
    raise ImportError("bubblecast: %s not found (tried %s); build it with "
                      "'cmake --preset release && cmake --build --preset release', or set "
                      "BUBBLECAST_LIB_DIR" % (name, ", ".join(tried)))


_lib = _load("libbubblecast.so")
_cli = _load("libbubblecast_cli.so")

_dp = ctypes.POINTER(ctypes.c_double)
_cp = ctypes.c_char_p
_i, _d, _u = ctypes.c_int, ctypes.c_double, ctypes.c_uint


def _proto(lib, name, res, *args):
    f = getattr(lib, name)
    f.restype = res
    f.argtypes = list(args)
    return f


_proto(_lib, "bc_api_version", _cp)
_proto(_lib, "bc_last_error", _cp)
_proto(_lib, "bc_status_name", _cp, _i)
_proto(_lib, "bc_flag_key", _cp, _i)
_proto(_lib, "bc_flag_count", _i)
_proto(_lib, "bc_api_free", None, ctypes.c_void_p)
_proto(_lib, "bc_api_design_resolve", _i, _cp, ctypes.POINTER(ctypes.c_void_p))
_proto(_lib, "bc_api_film_thickness", _i, _d, _d, _i, _dp, _dp)
_proto(_lib, "bc_api_viscosity", _i, _cp, _i, _dp, _dp)
_proto(_lib, "bc_api_eq2", _i, _cp, _i, _dp, _dp)
_proto(_lib, "bc_api_wait_for_membrane", _i, _cp, _i, _dp, _dp)
_proto(_lib, "bc_api_scaling_curvature", _i, _cp, _d, _i, _dp, _dp, ctypes.POINTER(_u))
_proto(_lib, "bc_api_cast_value_name", _cp, _i)
_proto(_lib, "bc_api_cast", _i, _cp, _dp, _i, _dp, _dp, ctypes.POINTER(_i),
       ctypes.POINTER(_u))
_proto(_cli, "bc_cli_call", _i, _i, ctypes.POINTER(_cp), ctypes.POINTER(ctypes.c_void_p),
       ctypes.POINTER(ctypes.c_void_p))
_proto(_cli, "bc_cli_free", None, ctypes.c_void_p)

# Commands redirect the process's standard streams while they run: one at a time.
_lock = threading.Lock()

FLAGS = [_lib.bc_flag_key(i).decode() for i in range(_lib.bc_flag_count())]

# The cast's numbers, by name, as the library lists them; a profile's samples at the most.
_CAST_VALUES = 0
while _lib.bc_api_cast_value_name(_CAST_VALUES) is not None:
    _CAST_VALUES += 1
_PROFILE_MAX = 4097  # BC_PROFILE_MAX_POINTS, the largest cast.profile_points


def version():
    """The library's version string."""
    return _lib.bc_api_version().decode()


def _flags(bits):
    return [FLAGS[i] for i in range(len(FLAGS)) if bits & (1 << i)]


def _check(status):
    if status < 0:
        raise Error(_lib.bc_last_error().decode(), status)
    return status


def _design_text(design):
    """The JSON text of a design argument (bytes), or None for the default."""
    if design is None:
        return None
    if isinstance(design, dict):
        return json.dumps(design).encode()
    if isinstance(design, (str, os.PathLike)):
        s = os.fspath(design)
        if s.lstrip().startswith("{"):
            return s.encode()
        if not os.path.isfile(s):
            raise FileNotFoundError("design: no file %s" % s)
        return ("@" + s).encode()  # read by the library, its messages naming the file
    raise TypeError("design: a path, a dict, a JSON text or None, not %r" % type(design))


_INT_MAX = 2 ** 31 - 1


def _array(x, name):
    if np.iscomplexobj(x):
        raise TypeError("%s: real numbers, not complex" % name)
    a = np.asarray(x, dtype=np.float64)
    if a.size > _INT_MAX:
        raise ValueError("%s: %d elements, at most %d in one call" % (name, a.size, _INT_MAX))
    if a.ndim > 1:
        raise ValueError("%s: a number or a one-dimensional array, not shape %s"
                         % (name, a.shape))
    return a


def _elementwise(fn, x, name, *lead, tail=()):
    """fn(*lead, n, in, out, *tail) over x: an array back, or a float for a number."""
    a = _array(x, name)
    flat = np.ascontiguousarray(np.atleast_1d(a))
    out = np.empty_like(flat)
    _check(fn(*lead, flat.size, flat.ctypes.data_as(_dp), out.ctypes.data_as(_dp), *tail))
    return out if a.ndim else float(out[0])


def resolve(design=None):
    """The design with every field filled in (SI numbers), as run.json holds it."""
    p = ctypes.c_void_p()
    _check(_lib.bc_api_design_resolve(_design_text(design), ctypes.byref(p)))
    try:
        return json.loads(ctypes.string_at(p).decode())
    finally:
        _lib.bc_api_free(p)


def film_thickness(ca, radius, beta=2.65):
    """Eq. 1: the film h_i [m] a bubble at capillary number ca leaves in a tube of radius [m]."""
    return _elementwise(_lib.bc_api_film_thickness, ca, "ca", float(radius), float(beta))


def viscosity(t, design=None):
    """The design material's curing viscosity mu(t) [Pa s], t [s] from mixing."""
    return _elementwise(_lib.bc_api_viscosity, t, "t", _design_text(design))


def membrane_from_wait(wait, design=None):
    """Eq. 2: the membrane h_f [m] drained from the waiting time [s] to the cure."""
    return _elementwise(_lib.bc_api_eq2, wait, "wait", _design_text(design))


def wait_for_membrane(h_f, design=None):
    """Eq. 2 inverted: the waiting time [s] that leaves the membrane h_f [m]."""
    return _elementwise(_lib.bc_api_wait_for_membrane, h_f, "h_f", _design_text(design))


def scaling_curvature(pressure, h_f, design=None):
    """Eq. 3: kappa [1/m] at pressure [Pa] of a membrane h_f [m], the design's radius and
    shear modulus. Returns (kappa, flags)."""
    bits = _u(0)
    kappa = _elementwise(_lib.bc_api_scaling_curvature, pressure, "pressure",
                         _design_text(design), float(h_f), tail=(ctypes.byref(bits),))
    return kappa, _flags(bits.value)


def cast(design=None):
    """The cast of a design: a dict of its numbers [SI] (radius, ca, speed, flow_rate,
    viscosity, h_i, h_f, h_f_eq2, bond, capillary_length, deposited_area), the wall's
    profile as arrays psi [rad] and h [m], and its flags."""
    text = _design_text(design)
    n_values = _CAST_VALUES
    values = np.empty(n_values)
    cap = _PROFILE_MAX
    psi, h = np.empty(cap), np.empty(cap)
    count, bits = _i(0), _u(0)
    _check(_lib.bc_api_cast(text, values.ctypes.data_as(_dp), cap, psi.ctypes.data_as(_dp),
                            h.ctypes.data_as(_dp), ctypes.byref(count), ctypes.byref(bits)))
    out = {_lib.bc_api_cast_value_name(k).decode(): float(values[k]) for k in range(n_values)}
    out["psi"] = psi[:count.value].copy()
    out["h"] = h[:count.value].copy()
    out["flags"] = _flags(bits.value)
    return out


def _numeric(x):
    """JSON lists of numbers (nested, rectangular) as float arrays; the rest as it is."""
    if isinstance(x, dict):
        return {k: _numeric(v) for k, v in x.items()}
    if isinstance(x, list):
        if x and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in x):
            return np.array(x, dtype=np.float64)
        if x and all(isinstance(v, list) for v in x):
            try:
                a = np.array(x, dtype=np.float64)
                if a.dtype == np.float64 and a.ndim > 1:
                    return a
            except (ValueError, TypeError):
                pass
        return [_numeric(v) for v in x]
    return x


def _option(key, value):
    flag = "--" + key.replace("_", "-")
    if value is True:
        return [flag]
    if value is False or value is None:
        return []
    if isinstance(value, (list, tuple, np.ndarray)):
        value = ",".join(str(v) for v in value)
    return [flag, str(value)]


# Commands that print no JSON (they write files, or text).
_TEXT_COMMANDS = {"figures", "init", "run"}


def command(name, *args, design=None, json_output=None, **options):
    """Run the tool's command `name` in-process, as `bubblecast name args... --options`:
    keyword options become --key value (underscores as dashes; True a bare flag), a design
    is written to a temporary file and passed last. Returns its JSON output as a dict with
    NumPy arrays (json_output=True, --format json added; the default but for figures, init
    and run) or its text. Raises Error with what the command printed on its standard error
    when it exits non-zero."""
    if json_output is None:
        json_output = name not in _TEXT_COMMANDS
    argv = [name] + [str(a) for a in args]
    for k, v in options.items():
        argv += _option(k, v)
    if json_output:
        argv += ["--format", "json"]
    tmp = None
    try:
        if design is not None:
            if isinstance(design, (str, os.PathLike)) and not \
                    os.fspath(design).lstrip().startswith("{"):
                argv.append(os.fspath(design))
            else:
                fd, tmp = tempfile.mkstemp(suffix=".json", prefix="bubblecast-")
                with os.fdopen(fd, "wb") as f:
                    f.write(_design_text(design))
                argv.append(tmp)
        # argv[argc] is NULL, as in a C main
        arr = (_cp * (len(argv) + 1))(*[a.encode() for a in argv], None)
        out, err = ctypes.c_void_p(), ctypes.c_void_p()
        with _lock:
            code = _cli.bc_cli_call(len(argv), arr, ctypes.byref(out), ctypes.byref(err))
        try:
            text = ctypes.string_at(out).decode(errors="replace") if out.value else ""
            etext = ctypes.string_at(err).decode(errors="replace") if err.value else ""
        finally:
            _cli.bc_cli_free(out)
            _cli.bc_cli_free(err)
    finally:
        if tmp:
            os.unlink(tmp)
    if code != 0:
        raise Error(etext.strip() or "bubblecast %s: exit code %d" % (name, code), code)
    if not json_output:
        return text
    return _numeric(json.loads(text))


def cast_report(design=None, **options):
    """`bubblecast cast`: the cast and its section (h_i, h_f, areas, stiffness, profile)."""
    return command("cast", design=design, **options)


def bend(design=None, **options):
    """`bubblecast bend`: kappa(P) by the scaling law, the energy model and the FEM
    (model="all"), e.g. bend(hf="165um", material="VPS-16", radius="1.6mm",
    pressure="0:30kPa:31")."""
    return command("bend", design=design, **options)


def rod(scenario="free", design=None, **options):
    """`bubblecast rod --scenario ...`: free bending, blocking force, hanging muscles,
    pulling, lifting (and motion with motion="1s")."""
    return command("rod", design=design, scenario=scenario, **options)


def program(design, **options):
    """`bubblecast design`: the inverse design of a design file's goal (fingers, a target
    shape, a gripper and a muscle): the recipe, its scatter."""
    return command("design", design=design, **options)


def run(design=None, out="out/run"):
    """`bubblecast run`: the whole chain into the directory out (run.json, report.html);
    returns run.json."""
    command("run", design=design, out=out, json_output=False)
    with open(os.path.join(out, "run.json")) as f:
        return _numeric(json.load(f))
