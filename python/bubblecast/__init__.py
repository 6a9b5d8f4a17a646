"""bubblecast from Python: a ctypes binding over libbubblecast.

ctypes (the standard library's) rather than cffi: no compiled module to build or install,
and a CDLL call releases the interpreter's lock for its whole duration, so Python threads
run experiments on all the cores. Everything goes through the library's flat interface
(include/bubblecast/api.h); nothing runs the command line, nothing is parsed from printed
text, and the process's standard streams are never touched.

* The models' functions, element-wise over NumPy arrays: ``film_thickness`` (Eq. 1),
  ``viscosity``, ``membrane_from_wait`` (Eq. 2) and ``wait_for_membrane``,
  ``scaling_curvature`` (Eq. 3), ``cast`` (the whole cast: its numbers and the wall's
  profile h(psi)), ``resolve`` (a design with every field filled in).
* The experiments (the library's experiment layer): ``cast_report``, ``bend``, ``rod``
  (scenarios, motion, networks; an observer, loads per node), ``program`` (the design
  programs of a goal) and ``run`` (the whole chain). Each returns a ``Result``: the
  library's JSON of the result as a dict whose numeric lists are NumPy arrays (what
  ``bubblecast ... --format json`` prints, bit for bit), with ``.arrays`` (the rod's
  observables read straight from the result) and ``.status``.

A design is a path (str, bytes or os.PathLike) to a design file, a dict with a design
file's keys (units as strings: ``{"cast": {"wait": "5min"}}``; NumPy numbers and arrays
are taken as numbers and lists), a JSON text (str or bytes opening with "{"), or None for
the bundled default design.

Arguments are checked before anything runs, and a refusal names the argument:
TypeError for the wrong kind of value, ValueError for a value no call can take.

* A real number is an int, a float or a NumPy integer or float; not bool, not None, not
  a string ("1.6mm" is for the commands: the model functions take SI numbers), not
  complex. NaN, inf and values out of range go through to the library, which refuses
  them naming the field (``radius = nan m: must be finite and > 0``).
* An array argument is a real number (a float back) or a one-dimensional list, tuple or
  NumPy array of them (an array back); NumPy arrays of bool, str or object are refused,
  as are lists holding None or True. An empty array gives an empty array back, the other
  arguments and the design still checked.
* A string (a design's text or file name, a command's word) must not hold a NUL, which C
  would cut it at, nor a lone surrogate; a dict design holds only JSON values, finite
  numbers, string keys, e.g. ``design['cast']['radius'] = nan: not a finite number``.

Failures of a valid call raise ``bubblecast.Error`` with the library's message (the field,
its value, its unit and the allowed range) and the command's exit code.

The library is looked for in $BUBBLECAST_LIB_DIR, next to this package (an installed
copy), in the system's library path (``cmake --install``), then in build/release of the
source tree this package sits in.
"""

import ctypes
import json
import math
import numbers
import os

import numpy as np

__all__ = [
    "Error", "version", "resolve", "film_thickness", "viscosity", "membrane_from_wait",
    "wait_for_membrane", "scaling_curvature", "cast", "cast_report", "bend",
    "rod", "program", "run", "fit_bend", "fit_elastic", "measure", "sweep", "FLAGS", "Result",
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
    yield here
    for d in ("/usr/local/lib", "/usr/local/lib/x86_64-linux-gnu", "/usr/lib/x86_64-linux-gnu",
              os.path.join(os.path.expanduser("~"), ".local", "lib")):
        yield d
    yield os.path.join(here, "..", "..", "build", "release")


def _load(name):
    tried = []
    for d in _library_dirs():
        path = os.path.join(d, name)
        tried.append(path)
        if os.path.exists(path):
            return ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
    try:  # the dynamic loader's own search: LD_LIBRARY_PATH, ld.so.cache (an installed copy)
        return ctypes.CDLL(name, mode=ctypes.RTLD_GLOBAL)
    except OSError:
        tried.append(name + " (the loader's search path)")
    raise ImportError("bubblecast: %s not found (tried %s); build it with "
                      "'cmake --preset release && cmake --build --preset release', or set "
                      "BUBBLECAST_LIB_DIR" % (name, ", ".join(tried)))


_lib = _load("libbubblecast.so")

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
_OBSERVER = ctypes.CFUNCTYPE(_i, _i, _i, _i, _d, _d, _i, _dp, _i, ctypes.c_void_p)
_proto(_lib, "bc_api_rod_run", _i, _cp, _cp, _dp, _i, _OBSERVER, ctypes.c_void_p,
       ctypes.POINTER(ctypes.c_void_p))
_LOAD = ctypes.CFUNCTYPE(_i, _d, _i, _dp, _dp, ctypes.c_void_p)
_proto(_lib, "bc_api_rod_run_loaded", _i, _cp, _cp, _dp, _i, _LOAD, ctypes.c_void_p, _OBSERVER,
       ctypes.c_void_p, ctypes.POINTER(ctypes.c_void_p))
_proto(_lib, "bc_api_bend_run", _i, _cp, _cp, _d, _d, _i, _d, ctypes.POINTER(ctypes.c_void_p))
_proto(_lib, "bc_api_bend_run_options", _i, _cp, _cp, ctypes.POINTER(ctypes.c_void_p))
_proto(_lib, "bc_api_result_destroy", None, ctypes.c_void_p)
_proto(_lib, "bc_api_result_json", _i, ctypes.c_void_p, ctypes.POINTER(ctypes.c_void_p))
_proto(_lib, "bc_api_result_message", _cp, ctypes.c_void_p)
_proto(_lib, "bc_api_result_points", _i, ctypes.c_void_p)
_proto(_lib, "bc_api_rod_column", _i, ctypes.c_void_p, _cp, _dp, _i)
_proto(_lib, "bc_api_cast_run", _i, _cp, ctypes.POINTER(ctypes.c_void_p))
_proto(_lib, "bc_api_fit_bend_run", _i, _cp, _cp, ctypes.POINTER(ctypes.c_void_p))
_proto(_lib, "bc_api_fit_elastic_run", _i, _cp, _cp, ctypes.POINTER(ctypes.c_void_p))
_proto(_lib, "bc_api_measure_run", _i, _cp, _cp, _cp, ctypes.POINTER(ctypes.c_void_p))
_proto(_lib, "bc_api_program_run", _i, _cp, _cp, _i, ctypes.c_long, _i, _OBSERVER,
       ctypes.c_void_p, ctypes.POINTER(ctypes.c_void_p))
_proto(_lib, "bc_api_chain_run", _i, _cp, _OBSERVER, ctypes.c_void_p,
       ctypes.POINTER(ctypes.c_void_p))
_proto(_lib, "bc_api_sweep_run", _i, _cp, _cp, _OBSERVER, ctypes.c_void_p,
       ctypes.POINTER(ctypes.c_void_p))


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


# Arguments are checked here, before anything crosses into C: ctypes would otherwise turn
# None into NaN, True into 1, cut a string at a NUL and let NumPy read strings as numbers.
# Every refusal is a TypeError (the wrong kind of value) or a ValueError (the right kind, a
# value no design can hold), its message opening with the argument's name.

def _kind(x):
    return type(x).__name__


def _short(x):
    r = repr(x)
    return r if len(r) <= 40 else r[:37] + "..."


def _got(x):
    """'NoneType', "str ('1.6mm')", 'bool (True)': what a refused value was."""
    if x is None:
        return "NoneType"
    if isinstance(x, (str, bytes, bool, np.bool_)):
        return "%s (%s)" % (_kind(x), _short(x))
    return _kind(x)


def _real(x, name):
    """A real number as a float: ints, floats and NumPy's real scalars, not bool nor str."""
    if isinstance(x, (bool, np.bool_)):
        raise TypeError("%s: expected a real number, got %s" % (name, _got(x)))
    if isinstance(x, np.ndarray) and x.ndim == 0 and x.dtype.kind in "iuf":
        return float(x)
    if isinstance(x, (numbers.Real, np.integer, np.floating)):
        try:
            return float(x)
        except OverflowError:
            raise ValueError("%s: an integer of %d digits, beyond a double's range"
                             % (name, len(str(abs(int(x)))))) from None
    raise TypeError("%s: expected a real number, got %s" % (name, _got(x)))


_KINDS = {"b": "bool", "O": "object", "U": "str", "S": "bytes", "c": "complex",
          "M": "datetime64", "m": "timedelta64", "V": "void"}


def _array(x, name):
    """A real number or a one-dimensional array of them as float64 (0-d for a number)."""
    if isinstance(x, (list, tuple)):
        vals = list(x)
        for i, v in enumerate(vals):
            if type(v) is float:
                continue
            if isinstance(v, (list, tuple)) or (isinstance(v, np.ndarray) and v.ndim > 0):
                raise ValueError("%s: a number or a one-dimensional array, not nested "
                                 "sequences (%s[%d] is a %s)" % (name, name, i, _kind(v)))
            vals[i] = _real(v, "%s[%d]" % (name, i))
        a = np.array(vals, dtype=np.float64)
    elif isinstance(x, np.ndarray):
        a = x
    elif isinstance(x, (bool, np.bool_, str, bytes, dict, set, frozenset)) or x is None:
        raise TypeError("%s: expected a real number or array, got %s" % (name, _got(x)))
    elif isinstance(x, (numbers.Number, np.number)):
        a = np.array(_real(x, name))
    else:  # another array-like (a range, an array.array, a pandas Series...)
        a = np.asarray(x)
        if a.dtype.kind == "O" and a.ndim == 0:
            raise TypeError("%s: expected a real number or array, got %s" % (name, _got(x)))
    if a.ndim > 1:
        raise ValueError("%s: a number or a one-dimensional array, not shape %s"
                         % (name, a.shape))
    if a.dtype.kind not in "iuf":
        what = _KINDS.get(a.dtype.kind, str(a.dtype))
        msg = "%s: expected a real array, got an array of %s" % (name, what)
        if a.dtype.kind == "O":
            for i, v in enumerate(a.flat):
                try:
                    _real(v, name)
                except (TypeError, ValueError):
                    msg += " (%s[%d] is %s)" % (name, i, _got(v))
                    break
        raise TypeError(msg)
    if a.size > _INT_MAX:
        raise ValueError("%s: %d elements, at most %d in one call" % (name, a.size, _INT_MAX))
    return a.astype(np.float64, copy=False)


def _text_check(s, name):
    """A str that C can take whole: no NUL (C would cut it there), valid Unicode."""
    i = s.find("\0")
    if i >= 0:
        raise ValueError("%s: contains a NUL character at index %d" % (name, i))
    try:
        s.encode("utf-8")
    except UnicodeEncodeError as e:
        raise ValueError("%s: not valid Unicode (a lone surrogate %r at index %d)"
                         % (name, s[e.start], e.start)) from None
    return s


def _bytes_check(b, name):
    i = b.find(b"\0")
    if i >= 0:
        raise ValueError("%s: contains a NUL character at index %d" % (name, i))
    return b


def _path_bytes(p, name):
    """A path (str, bytes, os.PathLike) as the bytes the system calls take."""
    if not isinstance(p, (str, bytes, os.PathLike)):
        raise TypeError("%s: expected a path (str or os.PathLike), got %s" % (name, _got(p)))
    p = os.fspath(p)
    if isinstance(p, bytes):
        return _bytes_check(p, name)
    i = p.find("\0")
    if i >= 0:
        raise ValueError("%s: contains a NUL character at index %d" % (name, i))
    try:
        return os.fsencode(p)  # undecodable names come back as they were (surrogateescape)
    except UnicodeEncodeError as e:
        raise ValueError("%s: not a valid file name (a lone surrogate %r at index %d)"
                         % (name, p[e.start], e.start)) from None


def _path(p, name):
    return os.fsdecode(_path_bytes(p, name))


def _json_value(x, path, seen):
    """x as plain JSON values (NumPy's scalars and arrays as numbers and lists), refusing
    what a design file cannot hold, with the path of the offending value."""
    if x is None or isinstance(x, bool):
        return x
    if isinstance(x, np.bool_):
        return bool(x)
    if isinstance(x, str):
        return _text_check(x, path)
    if isinstance(x, (int, np.integer)):
        x = int(x)
        try:
            float(x)
        except OverflowError:
            raise ValueError("%s: an integer of %d digits, beyond a double's range"
                             % (path, len(str(abs(x))))) from None
        return x
    if isinstance(x, (float, np.floating)):
        x = float(x)
        if not math.isfinite(x):
            raise ValueError("%s = %r: not a finite number" % (path, x))
        return x
    if isinstance(x, (dict, list, tuple, np.ndarray)):
        if id(x) in seen:
            raise ValueError("%s: holds itself (a circular reference)" % path)
        seen.add(id(x))
        try:
            if isinstance(x, dict):
                out = {}
                for k, v in x.items():
                    if not isinstance(k, str):
                        raise TypeError("%s: key %s is not a string (%s)"
                                        % (path, _short(k), _kind(k)))
                    _text_check(k, "%s: key %s" % (path, _short(k)))
                    out[k] = _json_value(v, "%s[%r]" % (path, k), seen)
                return out
            if isinstance(x, np.ndarray):
                if x.dtype.kind not in "iufbUO":
                    raise TypeError("%s: an array of %s, not JSON"
                                    % (path, _KINDS.get(x.dtype.kind, str(x.dtype))))
                x = x.tolist()
                if not isinstance(x, list):
                    return _json_value(x, path, seen)
            return [_json_value(v, "%s[%d]" % (path, i), seen) for i, v in enumerate(x)]
        finally:
            seen.discard(id(x))
    raise TypeError("%s: expected a JSON value (dict, list, str, number, bool or None), "
                    "got %s" % (path, _got(x)))


def _design(design):
    """A design argument as ("json", text) or ("path", file name), both bytes, or None
    for the default design."""
    if design is None:
        return None
    if isinstance(design, dict):
        clean = _json_value(design, "design", set())
        try:
            return "json", json.dumps(clean, allow_nan=False, ensure_ascii=False).encode()
        except ValueError as e:  # _json_value refused non-finite numbers already
            raise ValueError("design: %s" % e) from None
    if isinstance(design, str) and design.lstrip().startswith("{"):
        return "json", _text_check(design, "design").encode()
    if isinstance(design, bytes) and design.lstrip().startswith(b"{"):
        return "json", _bytes_check(design, "design")
    if isinstance(design, (str, bytes, os.PathLike)):
        path = _path_bytes(design, "design")
        if not path:
            raise ValueError("design: an empty file name (None is the default design)")
        return "path", path
    raise TypeError("design: expected a path, a dict, a JSON text or None, got %s"
                    % _got(design))


def _design_text(design):
    """The design as the flat interface takes it: JSON text, "@path", or None."""
    d = _design(design)
    if d is None:
        return None
    kind, value = d
    if kind == "json":
        return value
    if not os.path.isfile(value):
        raise FileNotFoundError("design: no file %s" % os.fsdecode(value))
    return b"@" + value  # read by the library, its messages naming the file


_INT_MAX = 2 ** 31 - 1


def _elementwise(fn, x, name, *lead, tail=()):
    """fn(*lead, n, in, out, *tail) over x: an array back, or a float for a number. An
    empty array gives an empty array (the other arguments are still checked)."""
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
    radius, beta = _real(radius, "radius"), _real(beta, "beta")
    return _elementwise(_lib.bc_api_film_thickness, ca, "ca", radius, beta)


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
    h_f = _real(h_f, "h_f")
    kappa = _elementwise(_lib.bc_api_scaling_curvature, pressure, "pressure",
                         _design_text(design), h_f, tail=(ctypes.byref(bits),))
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


def _word(v, name):
    """One word of a command line: a str, a path, or a real number (not bool nor None)."""
    if isinstance(v, str):
        return _text_check(v, name)
    if isinstance(v, (bytes, os.PathLike)):
        return _path(v, name)
    if isinstance(v, (bool, np.bool_)) or v is None or not isinstance(
            v, (numbers.Real, np.integer, np.floating)):
        raise TypeError("%s: expected a string, a path or a real number, got %s"
                        % (name, _got(v)))
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return repr(_real(v, name))  # the shortest text that reads back as the same double


def _option(key, value):
    """--key value for a keyword option: True a bare flag, False and None nothing, a list
    or a one-dimensional array its elements joined by commas."""
    _text_check(key, "option %r" % key)
    flag = "--" + key.replace("_", "-")
    name = "%s (%s)" % (key, flag)
    if value is True or value is np.True_:
        return [flag]
    if value is False or value is np.False_ or value is None:
        return []
    if isinstance(value, np.ndarray):
        if value.ndim != 1:
            raise ValueError("%s: a list or a one-dimensional array, not shape %s"
                             % (name, value.shape))
        if value.dtype.kind not in "iufUO":
            raise TypeError("%s: expected strings or real numbers, got an array of %s"
                            % (name, _KINDS.get(value.dtype.kind, str(value.dtype))))
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        if not value:
            raise ValueError("%s: an empty list" % name)
        return [flag, ",".join(_word(v, "%s[%d] (%s)" % (key, i, flag))
                               for i, v in enumerate(value))]
    return [flag, _word(value, name)]


# The casting options every experiment takes, and where a design file holds them.
_CAST_KEYS = {"radius": "radius", "ca": "ca", "speed": "speed", "flow_rate": "flow_rate",
              "film": "film", "inject_at": "inject_at", "wait": "wait", "beta": "beta",
              "points": "profile_points"}
# The rod's statics: the observables returned as arrays, when the scenario has them.
_ROD_COLUMNS = ("pressure", "kappa_n", "elongation", "tip_x", "tip_y", "tip_z", "tip_angle",
                "force", "force_linear", "contraction", "depth", "dimensionless_pressure", "lift",
                "stable", "negative_modes")
_MOTION_COLUMNS = ("time", "pressure", "kappa_n", "tip_x", "tip_y", "tip_z", "kinetic_energy",
                   "potential_energy")


def _design_with(design, options):
    """The design's JSON text with the casting options (material, radius, ca, ...) laid
    over it, and the options left for the experiment."""
    rest, cast, material = {}, {}, None
    for k, v in options.items():
        words = _option(k, v)  # checked as the command line's word
        if not words:
            continue
        if k in _CAST_KEYS or k == "material":
            v = True if len(words) == 1 else words[1]
        if k == "material":
            material = v
        elif k in _CAST_KEYS:
            cast[_CAST_KEYS[k]] = v
        else:
            rest[k] = v
    text = _design_text(design)
    if material is None and not cast:
        return text, rest
    d = resolve(design) if design is not None else {}
    if material is not None:
        d["material"] = _json_value(material, "material", set())
    if cast:
        c = d.setdefault("cast", {})
        if "ca" in cast or "speed" in cast or "flow_rate" in cast:
            for k in ("ca", "speed", "flow_rate"):
                c.pop(k, None)
        for k, v in cast.items():
            c[k] = _json_value(v, "cast." + k, set())
    return json.dumps(d, allow_nan=False).encode(), rest


def _options_text(options):
    """The options as the library's experiment takes them: each value checked and written
    as its command-line word (a flag true), so that a keyword means what the option means."""
    out = {}
    for k, v in options.items():
        words = _option(k, v)
        if len(words) == 1:
            out[k] = True
        elif len(words) == 2:
            out[k] = words[1]
    return json.dumps(out).encode()


class _Load:
    """A Python load behind the C callback: load(value, xyz) -> forces, value the parameter
    (kappa_n [1/m], or the time [s] in a motion), xyz and the forces (N + 1, 3) arrays in m
    and N; an exception, or forces of the wrong shape, stops the run."""

    def __init__(self, fn):
        self.fn, self.error = fn, None
        self.c = _LOAD(self._call)

    def _call(self, value, nodes, xyz, force, user):
        try:
            x = np.ctypeslib.as_array(xyz, shape=(nodes, 3)).copy()
            f = np.asarray(self.fn(value, x), dtype=np.float64)
            if f.shape != (nodes, 3):
                raise ValueError("load: returned shape %s, not (%d, 3) (a force per node)"
                                 % (f.shape, nodes))
            np.ctypeslib.as_array(force, shape=(nodes, 3))[:] = f
            return 0
        except BaseException as e:
            self.error = e
            return 1


class _Observer:
    """A Python observer behind the C callback: observer(event) with event a dict (kind,
    done, total, value, pressure, xyz as an (n, 3) array, stable); a true return stops."""

    _KINDS = ("step", "equilibrium", "frame", "sample")

    def __init__(self, fn):
        self.fn, self.error = fn, None
        self.c = _OBSERVER(self._call)

    def _call(self, kind, done, total, value, pressure, nodes, xyz, stable, user):
        try:
            state = (np.ctypeslib.as_array(xyz, shape=(nodes, 3)).copy()
                     if nodes > 0 and xyz else None)
            event = {"kind": self._KINDS[kind] if 0 <= kind < 4 else kind, "done": done,
                     "total": total, "value": value, "pressure": pressure, "xyz": state,
                     "stable": None if stable < 0 else bool(stable)}
            return 1 if self.fn(event) else 0
        except BaseException as e:  # told after the run, which stops here
            self.error = e
            return 1


class Result(dict):
    """An experiment's result: the library's JSON as a dict (what the command line prints
    with --format json), with .arrays, the observables as NumPy arrays read from the result
    itself, and .status, the run's status ("BC_OK", "BC_LIMIT_POINT", "BC_CANCELLED")."""

    arrays = None
    status = "BC_OK"


# A library status as the command line's exit code: 2 bad input, 1 a failed computation.
_BAD_INPUT = {-1, -4, -5, -7}


def _raise(message, status):
    raise Error(message, 2 if status in _BAD_INPUT else 1)


def _result(handle, rod_columns):
    """The library's JSON of the result as a dict, with the observables as arrays read
    straight from the result (no text in between)."""
    p = ctypes.c_void_p()
    _check(_lib.bc_api_result_json(handle, ctypes.byref(p)))
    try:
        data = Result(_numeric(json.loads(ctypes.string_at(p).decode())))
    finally:
        _lib.bc_api_free(p)
    if rod_columns:
        n = _lib.bc_api_result_points(handle)
        arrays = {}
        for key in rod_columns:
            out = np.empty(max(n, 1))
            got = _lib.bc_api_rod_column(handle, key.encode(), out.ctypes.data_as(_dp), n)
            if got >= 0:
                arrays[key] = out[:got]
        _lib.bc_clear_error()
        data.arrays = arrays
    return data


def _refuse_files(options, what):
    """The binding returns results: files and printing are the command line's."""
    extra = {k for k in ("out", "format", "progress", "help")
             if options.get(k) is not None and options.get(k) is not False}
    if extra:
        k = sorted(extra)[0]
        raise ValueError("%s: %s returns its result; the files, formats and progress are "
                         "bubblecast's (`bubblecast %s --%s ...`)" % (k, what, what, k))


def _handle_result(s, handle, columns=None, callbacks=()):
    """The result behind a handle, or the failure as an Error, or the exception a callback
    (observer, load) raised; the handle freed."""
    try:
        for cb in callbacks:
            if cb is not None and cb.error is not None:
                raise cb.error
        if not handle.value:
            _raise(_lib.bc_last_error().decode(), s)
        if s < 0:
            _raise(_lib.bc_api_result_message(handle).decode() or _lib.bc_last_error().decode(),
                   s)
        r = _result(handle, columns)
        r.status = _lib.bc_status_name(s).decode()
        return r
    finally:
        _lib.bc_api_result_destroy(handle)


def cast_report(design=None, **options):
    """The cast experiment: the film, the bath, the section (h_i, h_f, areas, stiffness) and
    the wall's profile, as `bubblecast cast --format json` prints it. Casting options
    (material, radius, ca, speed, wait, ...) are laid over the design."""
    _refuse_files(options, "cast")
    text, rest = _design_with(design, options)
    if rest:
        raise ValueError("%s: not a casting option (material, radius, ca, speed, flow_rate, "
                         "film, inject_at, wait, beta, points)" % sorted(rest)[0])
    handle = ctypes.c_void_p()
    return _handle_result(_lib.bc_api_cast_run(text, ctypes.byref(handle)), handle)


def fit_bend(table, **options):
    """The paper's scaling law (Eq. 3) fitted to measured curvatures, as `bubblecast fit-bend
    --format json` prints it: C and alpha with their standard errors and correlation (or G
    with fit="shear_modulus"), the rows used and left out, the residuals. table: a CSV file's
    path, or its text (columns pressure_kPa, kappa_1_per_m, and h_f_um, radius_mm,
    shear_modulus_kPa unless given once: hf="165um", radius="1.6mm", material="VPS-16" or
    shear_modulus="172kPa"); range="0.01:1" the kappa R fitted."""
    _refuse_files(options, "fit-bend")
    if isinstance(table, os.PathLike):
        table = os.fspath(table)
    if not isinstance(table, str):
        raise TypeError("table: a CSV file's path or its text")
    if "\n" not in table:
        if not os.path.exists(table):
            raise FileNotFoundError(table)
        table = "@" + table
    opts = json.dumps({k: v for k, v in options.items() if v is not None})
    handle = ctypes.c_void_p()
    s = _lib.bc_api_fit_bend_run(table.encode(), opts.encode(), ctypes.byref(handle))
    return _handle_result(s, handle)


def fit_elastic(table, **options):
    """Hyperelastic laws fitted to a uniaxial tensile test, as `bubblecast fit-elastic
    --format json` prints it: each law (neo-hookean, mooney-rivlin, gent, ogden1, ogden) with
    its parameters and standard errors, the small-strain G it implies, its residual and AIC,
    ranked; "elastic" the best law as a design's material takes it. table: a CSV file's path,
    or its text (a stretch, strain or extension column and a stress or force column, as a
    testing machine exports them); model="gent" (or "all", "neo-hookean,gent"),
    stretch_max=3, stretch_min=1, gauge_length="25mm" (an extension column), area="4mm^2"
    (a force column)."""
    _refuse_files(options, "fit-elastic")
    if isinstance(table, os.PathLike):
        table = os.fspath(table)
    if not isinstance(table, str):
        raise TypeError("table: a CSV file's path or its text")
    if "\n" not in table:
        if not os.path.exists(table):
            raise FileNotFoundError(table)
        table = "@" + table
    opts = {}
    for k, v in options.items():
        if v is None:
            continue
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (str, int, float, np.integer,
                                                                   np.floating)):
            raise TypeError("%s: expected a number or a string with its unit, got %s"
                            % (k, _got(v)))
        if not isinstance(v, str) and not math.isfinite(float(v)):
            raise ValueError("%s = %r: not a finite number" % (k, v))
        opts[k] = _text_check(v, k) if isinstance(v, str) else float(v)
    handle = ctypes.c_void_p()
    s = _lib.bc_api_fit_elastic_run(_text_check(table, "table").encode(),
                                    json.dumps(opts).encode(), ctypes.byref(handle))
    return _handle_result(s, handle)


def measure(what, image, **options):
    """A photograph measured, as `bubblecast measure WHAT IMAGE --format json` prints it:
    what "section" (a cut section: R, h_f, the wall's profile h(psi); options scale="200px/mm",
    top="thinnest" or "up", points=181) or "centerline" (a bent actuator: its length,
    curvature, tip angle; scale="20px/mm", clamp="left", hanging=True, window="2mm")."""
    _refuse_files(options, "measure")
    if isinstance(image, os.PathLike):
        image = os.fspath(image)
    if not isinstance(image, str):
        raise TypeError("image: the picture's file")
    if not os.path.exists(image):
        raise FileNotFoundError(image)
    opts = json.dumps({k: v for k, v in options.items() if v is not None and v is not False})
    handle = ctypes.c_void_p()
    s = _lib.bc_api_measure_run(str(what).encode(), image.encode(), opts.encode(),
                                ctypes.byref(handle))
    return _handle_result(s, handle)


def program(design, model=None, samples=None, seed=None, threads=None, observer=None,
            **options):
    """The design programs of a design file's goal (fingers that close in turn, a target
    shape, a gripper and a muscle): the recipe and its scatter, as `bubblecast design
    --format json` prints it. samples, seed and threads set the Monte Carlo; observer(event)
    hears its blocks and the shape optimisation's evaluations, and a true return stops."""
    _refuse_files(options, "design")
    for k, v in (("model", model), ("samples", samples), ("seed", seed), ("threads", threads)):
        _option(k, v)
    text, rest = _design_with(design, options)
    if rest:
        raise ValueError("%s: not an option of the design programs" % sorted(rest)[0])

    def whole(v, name, lo, hi, default):
        if v is None:
            return default
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
            raise TypeError("%s: expected a whole number, got %s" % (name, _got(v)))
        if not lo <= int(v) <= hi:
            raise ValueError("%s = %d: must be in [%d, %d]" % (name, int(v), lo, hi))
        return int(v)

    n = whole(samples, "samples", 1, 10 ** 7, 0)
    sd = whole(seed, "seed", 0, 2 ** 31 - 1, -1)
    nt = whole(threads, "threads", 0, 1024, 0)
    m = None if model is None else _text_check(model, "model").encode()
    obs = _Observer(observer) if observer is not None else None
    handle = ctypes.c_void_p()
    s = _lib.bc_api_program_run(text, m, n, sd, nt, obs.c if obs else _OBSERVER(), None,
                                ctypes.byref(handle))
    return _handle_result(s, handle, callbacks=(obs,))


def run(design=None, observer=None):
    """The whole chain of a design as `bubblecast run` runs it: the cast, the bend, the free
    rod from 0 to 30 kPa and the programs of the goal. Returns {"stages": [...]}, each stage
    with its status, its message if it failed, and its result (the stage's own JSON, as in
    run.json); the report and the files are bubblecast's (`bubblecast run design --out DIR`)."""
    text = _design_text(design)
    obs = _Observer(observer) if observer is not None else None
    handle = ctypes.c_void_p()
    s = _lib.bc_api_chain_run(text, obs.c if obs else _OBSERVER(), None, ctypes.byref(handle))
    if s < 0 and handle.value:
        s = 0  # a stage that failed is in the stages, with its message
    return _handle_result(s, handle, callbacks=(obs,))


_BEND_OPTIONS = ("model", "pressure", "hf", "length", "control", "volume", "section",
                 "thickness", "prefactor", "exponent")


def bend(design=None, model=None, pressure=None, hf=None, **options):
    """The bend experiment in the library: kappa(P) by the scaling law, the energy model
    and the FEM (model="all"), e.g. bend(hf="165um", material="VPS-16", radius="1.6mm",
    pressure="0:30kPa:31"); a syringe pump's volume program with control="volume",
    volume="1:3:21" (the energy model and the FEM). The casting options go into the design;
    the others are the command line's (bubblecast bend --help), values as typed there."""
    for k, v in (("model", model), ("pressure", pressure), ("hf", hf)):
        if v is not None:
            options[k] = v
    _refuse_files(options, "bend")
    text, rest = _design_with(design, options)
    unknown = sorted(k for k in rest if k not in _BEND_OPTIONS)
    if unknown:
        raise ValueError("%s: not an option of the bend experiment (%s and the casting "
                         "options)" % (unknown[0], ", ".join(_BEND_OPTIONS)))
    handle = ctypes.c_void_p()
    s = _lib.bc_api_bend_run_options(text, _options_text(rest), ctypes.byref(handle))
    return _handle_result(s, handle)


_proto(_lib, "bc_io_parse_quantity", _i, _cp, _cp, _dp)


def _quantity(v, dimension, name):
    if isinstance(v, str):
        x = ctypes.c_double()
        s = _lib.bc_io_parse_quantity(_text_check(v, name).encode(), dimension.encode(),
                                      ctypes.byref(x))
        if s < 0:
            _raise("%s: %s" % (name, _lib.bc_last_error().decode()), s)
        return x.value
    return float(_real(v, name))


def rod(scenario="free", design=None, observer=None, node_force=None, load=None, **options):
    """The rod experiment in the library: free bending, blocking force, hanging muscles,
    pulling, lifting (and motion with motion="1s"), e.g. rod("hang", material="VPS-16",
    radius="1.6mm", hf="0.17mm", length="320mm", pressure="0:30kPa:31").

    The computation runs without the interpreter's lock: threads run rods at once.
    observer(event) is called at each equilibrium of a sweep and each frame of a motion
    (event["xyz"] the centerline, (N + 1, 3) in m); a true return stops the run, which then
    returns what it computed (result["status"] "BC_CANCELLED"). node_force: dead loads at
    the N + 1 nodes, an (N + 1, 3) array in N; load(value, xyz) a callable giving such an
    array from the nodes' positions, called once per value or continuation step (statics)
    and per time step (motion), explicitly (at the last converged state). Returns the library's JSON as a dict (the
    command line's --format json, bit for bit) with result["arrays"] the observables as
    NumPy arrays. Options the library's experiment does not take (out, format, progress, a
    measured profile, a program table) run the command instead."""
    if not isinstance(scenario, str):
        raise TypeError("scenario: expected a scenario name (str), got %s" % _got(scenario))
    _refuse_files(options, "rod")
    prog = options.get("program")
    if "profile" in options or (prog is not None and prog not in ("ramp", "step", "sine")):
        raise ValueError("%s: a table from a file is bubblecast's (`bubblecast rod --%s "
                         "FILE`)" % (("profile", "profile") if "profile" in options
                                     else ("program", "program")))
    text, rest = _design_with(design, options)
    rest["scenario"] = scenario
    otext = _options_text(rest)
    forces, count = None, 0
    if node_force is not None:
        forces = np.ascontiguousarray(node_force, dtype=np.float64)
        if forces.ndim != 2 or forces.shape[1] != 3 or forces.shape[0] < 3:
            raise ValueError("node_force: shape %s: a force per node, an (N + 1, 3) array in N"
                             % (forces.shape,))
        forces = forces.ravel()
        count = forces.size
    obs = _Observer(observer) if observer is not None else None
    if load is not None and not callable(load):
        raise TypeError("load: expected a callable load(value, xyz) -> forces, got %s"
                        % _got(load))
    ld = _Load(load) if load is not None else None
    handle = ctypes.c_void_p()
    s = _lib.bc_api_rod_run_loaded(text, otext,
                                   forces.ctypes.data_as(_dp) if forces is not None else None,
                                   count, ld.c if ld else _LOAD(), None,
                                   obs.c if obs else _OBSERVER(), None, ctypes.byref(handle))
    return _handle_result(s, handle, _ROD_COLUMNS if "motion" not in rest else _MOTION_COLUMNS,
                          (obs, ld))


def sweep(spec, out, threads=1, resume=False, observer=None):
    """A sweep across the design space, as `bubblecast sweep SPEC --out DIR` runs it (its
    spec as docs/sweep.md describes: a base design, the command and its options, what varies
    and how, the outputs, an optional "optimise"). spec: a dict, the spec's JSON text, or a
    spec file's path; out: the results' directory (made if missing). Each row is committed
    to out/results.sqlite as it finishes, so that a killed sweep resumes with resume=True (no
    row lost or repeated); out/results.csv holds the table. threads: OpenMP threads over the
    rows (the rows do not depend on it). observer(event) hears each row (kind "sample"); a
    true return stops the sweep, its rows kept. Returns the summary (samples, held_before,
    computed, ok, infeasible, invalid, failed, seconds, store, table, and optimum for a spec
    that optimises) with "rows": every row held, in the order of samples, a dict each
    (sample, each varied value in SI or its label, each output, status, message)."""
    if isinstance(spec, dict):
        text = json.dumps(spec)
    elif isinstance(spec, (str, os.PathLike)):
        text = os.fspath(spec)
        if not text.lstrip().startswith("{"):
            if not os.path.exists(text):
                raise FileNotFoundError(text)
            text = "@" + text
    else:
        raise TypeError("spec: a dict, the spec's JSON text or a file's path, got %s"
                        % _got(spec))
    if not isinstance(out, (str, os.PathLike)) or not os.fspath(out):
        raise TypeError("out: the results' directory, got %s" % _got(out))
    out = os.fspath(out)
    if isinstance(threads, (bool, np.bool_)) or not isinstance(threads, (int, np.integer)):
        raise TypeError("threads: expected a whole number, got %s" % _got(threads))
    if not 1 <= int(threads) <= 1024:
        raise ValueError("threads = %d: must be in [1, 1024]" % int(threads))
    if not isinstance(resume, (bool, np.bool_)):
        raise TypeError("resume: expected True or False, got %s" % _got(resume))
    os.makedirs(out, exist_ok=True)
    opts = json.dumps({"out": _text_check(out, "out"), "threads": int(threads),
                       "resume": bool(resume)})
    obs = _Observer(observer) if observer is not None else None
    p = ctypes.c_void_p()
    s = _lib.bc_api_sweep_run(_text_check(text, "spec").encode(), opts.encode(),
                              obs.c if obs else _OBSERVER(), None, ctypes.byref(p))
    if obs is not None and obs.error is not None:
        if p.value:
            _lib.bc_api_free(p)
        raise obs.error
    if not p.value:
        _raise(_lib.bc_last_error().decode(), s)
    try:
        summary = Result(json.loads(ctypes.string_at(p).decode()))
    finally:
        _lib.bc_api_free(p)
    summary.status = _lib.bc_status_name(s).decode()
    import sqlite3
    con = sqlite3.connect("file:%s?mode=ro" % summary["store"], uri=True)
    try:
        con.row_factory = sqlite3.Row
        summary["rows"] = [dict(r) for r in con.execute("SELECT * FROM results ORDER BY sample")]
    finally:
        con.close()
    if s < 0:  # a failure with rows kept: said beside them
        summary["error"] = summary.get("message") or _lib.bc_last_error().decode()
    return summary
