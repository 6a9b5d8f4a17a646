"""The experiments through the binding (bubblecast.rod, bubblecast.bend): an observer that
stops a run, the caller's node loads, threads that give the serial bits, and the arrays
read from the result against the result's JSON.

Run: BUBBLECAST_LIB_DIR=build/release /usr/bin/python3 -m pytest python/tests
"""

import concurrent.futures as cf
import math
import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))

import bubblecast as bc  # noqa: E402

VPS16 = dict(material="VPS-16", radius="1.6mm")
# The paper's muscle (Fig. 4d-e), hanging under its weight.
HANG = dict(VPS16, hf="0.17mm", length="320mm", pressure="0:30kPa:31")
# A free rod moving from rest under a pressure ramp.
MOTION = dict(VPS16, hf="0.17mm", length="50mm", nodes=40, motion="0.5s",
              pressure="0:10kPa:11", viscosity=1e-3)
WALL = {"seconds", "time_s"}


def identical(a, b, path="$"):
    """Bit for bit, the wall times aside."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) - WALL == set(b) - WALL, path
        for k in set(a) - WALL:
            identical(a[k], b[k], path + "." + k)
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.shape == b.shape, path
        assert a.tobytes() == b.tobytes(), path
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            identical(x, y, "%s[%d]" % (path, i))
    elif isinstance(a, float):
        assert isinstance(b, float) and (a == b or (math.isnan(a) and math.isnan(b))), path
    else:
        assert a == b, "%s: %r vs %r" % (path, a, b)


class Stopper:
    """An observer that keeps the events and asks to stop after k of them (0: never)."""

    def __init__(self, k=0):
        self.k, self.events = k, []

    def __call__(self, event):
        self.events.append(event)
        return self.k > 0 and len(self.events) >= self.k


# --- observers --------------------------------------------------------------------------


def test_observer_stops_a_hang_sweep():
    obs = Stopper(6)
    r = bc.rod("hang", observer=obs, **HANG)
    assert r.status == "BC_CANCELLED"
    assert len(obs.events) == 6
    assert all(e["kind"] == "equilibrium" and e["total"] == 31 for e in obs.events)
    assert [e["done"] for e in obs.events] == [1, 2, 3, 4, 5, 6]
    assert [e["pressure"] for e in obs.events] == [0.0, 1000.0, 2000.0, 3000.0, 4000.0, 5000.0]
    # the result holds the six equilibria done, the serial run's first six
    assert len(r["pressure"]) == 6 and len(r["contraction"]) == 6
    full = bc.rod("hang", **HANG)
    assert full.status == "BC_OK"
    assert r["contraction"].tobytes() == full["contraction"][:6].tobytes()
    # and each event's centerline: N + 1 nodes from the clamp, its last the tip recorded
    for e, tip in zip(obs.events, r["tip"]):
        assert e["xyz"].shape == (101, 3) and np.all(np.isfinite(e["xyz"]))
        assert np.all(e["xyz"][0] == 0)
        assert e["xyz"][-1].tobytes() == tip.tobytes()


def test_observer_stops_a_motion():
    obs = Stopper(3)
    r = bc.rod("free", observer=obs, **MOTION)
    assert r.status == "BC_CANCELLED"
    assert len(obs.events) == 3 and all(e["kind"] == "frame" for e in obs.events)
    assert [e["value"] for e in obs.events] == [0.0, 0.05, 0.1]
    assert len(r["time"]) == 3 and len(r["tip"]) == 3
    assert all(e["xyz"].shape == (41, 3) for e in obs.events)


def test_an_observer_changes_nothing():
    obs = Stopper()
    a = bc.rod("hang", observer=obs, **HANG)
    b = bc.rod("hang", **HANG)
    assert len(obs.events) == 31
    identical(dict(a), dict(b))
    identical(a.arrays, b.arrays)


def test_an_observers_exception_stops_the_run_and_is_raised():
    seen = []

    def fails(event):
        seen.append(event)
        raise ZeroDivisionError("the caller's mistake")

    with pytest.raises(ZeroDivisionError, match="the caller's mistake"):
        bc.rod("hang", observer=fails, **HANG)
    assert len(seen) == 1


# --- node loads ---------------------------------------------------------------------------

CANTILEVER = dict(VPS16, length="50mm", bending_stiffness=1.5e-6, nodes=100,
                  natural_curvature="0:30:7")


def test_node_force_of_the_wrong_size_is_refused():
    # an (M, 3) array of the wrong M: the library says how many the rod takes
    for shape in ((100, 3), (102, 3)):
        with pytest.raises(bc.Error, match=r"node_force: \d+ values: the rod of 100 segments "
                                           r"takes 3 \(N \+ 1\) = 303") as e:
            bc.rod("free", node_force=np.zeros(shape), **CANTILEVER)
        assert e.value.code == 2
    # not a force per node at all: refused by its shape before the library
    for shape in ((101, 2), (7,)):
        with pytest.raises(ValueError, match="node_force: shape"):
            bc.rod("free", node_force=np.zeros(shape), **CANTILEVER)


def test_node_force_not_finite_is_refused():
    f = np.zeros((101, 3))
    f[40, 1] = np.nan
    with pytest.raises(bc.Error, match=r"node_force\[121\]") as e:
        bc.rod("free", node_force=f, **CANTILEVER)
    assert e.value.code == 2
    with pytest.raises((TypeError, ValueError)):
        bc.rod("free", node_force=[["a", "b", "c"]] * 101, **CANTILEVER)


def test_node_force_transposed_is_refused():
    # a (3, N + 1) array would be read as x, y, z of the first nodes: refused by its shape
    for bad in (np.zeros((3, 101)), np.zeros(303), np.zeros((0, 3))):
        with pytest.raises(ValueError, match="node_force"):
            bc.rod("free", node_force=bad, **CANTILEVER)


def test_node_force_is_the_weight():
    """q ds at each node (half at the ends) is the weight q per length: the same tips."""
    q, h = 0.01, 0.05 / 100
    f = np.zeros((101, 3))
    f[:, 1] = -q * h
    f[0, 1] = f[-1, 1] = -q * h / 2
    a = bc.rod("free", node_force=f, **CANTILEVER)
    b = bc.rod("free", gravity=True, weight_per_length=q, **CANTILEVER)
    c = bc.rod("free", **CANTILEVER)
    np.testing.assert_allclose(a["tip"], b["tip"], rtol=0, atol=1e-9 * 0.05)
    assert c["tip"][0][1] - a["tip"][0][1] > 1e-3  # the load acts: mm down
    zero = bc.rod("free", node_force=np.zeros((101, 3)), **CANTILEVER)
    identical(zero["tip"], c["tip"])


# --- threads ------------------------------------------------------------------------------


def _experiment(k):
    if k == 0:
        return bc.rod("hang", **HANG)
    if k == 1:
        return bc.rod("block", material="VPS-32", radius="2mm", hf="200um", length="60mm",
                      pressure="0:15kPa:6")
    if k == 2:
        return bc.bend(model="energy", hf="165um", pressure="0:30kPa:31", **VPS16)
    return bc.rod("free", **MOTION)


def test_four_threads_give_the_serial_bits():
    serial = [_experiment(k) for k in range(4)]
    with cf.ThreadPoolExecutor(4) as ex:
        threaded = list(ex.map(_experiment, [0, 1, 2, 3, 3, 2, 1, 0]))
    for k, r in enumerate(threaded):
        s = serial[[0, 1, 2, 3, 3, 2, 1, 0][k]]
        assert r.status == s.status == "BC_OK"
        identical(dict(r), dict(s))
        if s.arrays is not None:
            identical(r.arrays, s.arrays)


# --- arrays against the JSON ---------------------------------------------------------------


def _json_column(r, key):
    if key in ("tip_x", "tip_y", "tip_z"):
        return np.asarray(r["tip"])[:, "xyz".index(key[-1])]
    if key == "stable":
        return np.asarray(r["stable"], dtype=np.float64)
    return np.asarray(r[key], dtype=np.float64)


@pytest.mark.parametrize("scenario,options", [
    ("hang", HANG),
    ("block", dict(material="VPS-32", radius="2mm", hf="200um", length="60mm",
                   pressure="0:15kPa:6")),
    ("lift", dict(HANG, mass="2g", pressure="0:20kPa:11")),
    ("pull", dict(VPS16, hf="0.17mm", length="320mm", pressure="20kPa",
                  elongation="0:20mm:6")),
])
def test_arrays_are_the_json_lists(scenario, options):
    """Each observable read from the result is its JSON list (the equilibria at the values;
    the folds are the JSON's "folds"), bit for bit."""
    r = bc.rod(scenario, **options)
    assert r.status == "BC_OK"
    n = len(r["kappa_n"])
    checked = 0
    for key, col in r.arrays.items():
        assert col.dtype == np.float64 and col.shape == (n,), key
        if key in r or key.startswith("tip_"):
            want = _json_column(r, key)
            assert np.array_equal(col, want, equal_nan=True), key
            checked += 1
    assert checked >= 7
    assert {"tip_x", "tip_y", "tip_z", "stable", "kappa_n", "pressure"} <= set(r.arrays)


def test_motion_arrays_are_the_json_lists():
    r = bc.rod("free", **MOTION)
    assert set(r.arrays) == {"time", "pressure", "kappa_n", "tip_x", "tip_y", "tip_z",
                             "kinetic_energy", "potential_energy"}
    for key, col in r.arrays.items():
        want = _json_column(r, key)
        assert col.shape == want.shape == (11,)
        assert col.tobytes() == want.tobytes(), key


def test_bend_models_are_the_command_lines_words():
    for bad in ("fem2", "energi", "scaling,"):
        with pytest.raises(bc.Error, match="is not a model") as e:
            bc.bend(model=bad, hf="165um", pressure="0:20kPa:3", **VPS16)
        assert e.value.code == 2
    r = bc.bend(model="scaling,energy", hf="165um", pressure="0:20kPa:3", **VPS16)
    assert "scaling" in r and "energy" in r and "fem" not in r
