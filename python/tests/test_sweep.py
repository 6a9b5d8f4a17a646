"""The sweep through the Python binding: the same rows as `bubblecast sweep`, bit for bit; a
stopped sweep resumed to the same table; the optimum; refusals as the command's.

Run: BUBBLECAST_LIB_DIR=build/release /usr/bin/python3 -m pytest python/tests
"""

import csv
import json
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "python"))

import bubblecast as bc  # noqa: E402

CLI = os.environ.get("BC_CLI", os.path.join(SOURCE, "build", "release", "bubblecast"))

# Blocking forces (Jones et al., Nature 599, 229, 2021, Fig. 3d) over two elastomers and the
# length: 12 recipes by Latin hypercube, a second each.
SPEC = {"base": {"material": "VPS-16", "cast": {"radius": "1.6mm", "ca": 3}},
        "command": "rod",
        "options": {"scenario": "block", "pressure": "0:15kPa:4", "length": "60mm",
                    "hf": "165um"},
        "vary": {"material": ["VPS-16", "VPS-32"],
                 "options.length": {"from": "20mm", "to": "80mm"}},
        "method": "lhs", "samples": 12, "seed": 3, "outputs": ["force", "tip_angle"]}


def test_rows_as_the_command(tmp_path):
    r = bc.sweep(SPEC, tmp_path / "py", threads=2)
    assert r.status == "BC_OK"
    assert (r["samples"], r["computed"], r["held_before"]) == (12, 12, 0)
    assert r["ok"] + r["infeasible"] + r["invalid"] + r["failed"] == 12
    assert [x["sample"] for x in r["rows"]] == list(range(12))
    assert all(set(x) == {"sample", "material", "options_length_m", "force", "tip_angle",
                          "status", "message"} for x in r["rows"])
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(SPEC))
    subprocess.run([CLI, "sweep", str(spec), "--out", str(tmp_path / "cli"), "--progress",
                    "none"], check=True, capture_output=True)
    # the table the command wrote and the binding's, byte for byte (%.17g: every bit)
    assert (tmp_path / "cli" / "results.csv").read_bytes() == \
        (tmp_path / "py" / "results.csv").read_bytes()
    with open(tmp_path / "cli" / "results.csv") as f:
        table = list(csv.DictReader(f))
    for row, x in zip(table, r["rows"]):
        assert float(row["force"]) == x["force"] and row["material"] == x["material"]


def test_stopped_then_resumed(tmp_path):
    whole = bc.sweep(SPEC, tmp_path / "whole")
    heard = []
    part = bc.sweep(SPEC, tmp_path / "part",
                    observer=lambda e: heard.append(e["kind"]) or e["done"] >= 5)
    assert part.status == "BC_CANCELLED" and part["computed"] == 5 == len(part["rows"])
    assert heard and set(heard) == {"sample"}
    rest = bc.sweep(SPEC, tmp_path / "part", resume=True)
    assert rest.status == "BC_OK" and (rest["held_before"], rest["computed"]) == (5, 7)
    assert rest["rows"] == whole["rows"]


def test_optimum(tmp_path):
    spec = dict(SPEC, optimise={"maximise": "force", "evaluations": 20})
    r = bc.sweep(spec, tmp_path / "o")
    opt = r["optimum"]
    assert opt["feasible"] and opt["evaluations"] <= 20
    best = max(x["force"] for x in r["rows"] if x["status"] == "ok")
    assert opt["outputs"]["force"] >= best  # started from the sweep's best, never worse
    # the best design as a design file takes it, its recipe cast (the membrane as a wait)
    assert "material" in opt["design"] and "wait" in opt["design"]["cast"]


def test_refusals(tmp_path):
    bc.sweep(SPEC, tmp_path / "a")
    with pytest.raises(bc.Error, match="already holds a sweep") as e:
        bc.sweep(SPEC, tmp_path / "a")
    assert e.value.code == 2
    with pytest.raises(bc.Error, match="no sweep to resume"):
        bc.sweep(SPEC, tmp_path / "b", resume=True)
    with pytest.raises(bc.Error, match=r"samples = 0"):
        bc.sweep(dict(SPEC, samples=0), tmp_path / "c")
    with pytest.raises(ValueError, match="threads = 0"):
        bc.sweep(SPEC, tmp_path / "d", threads=0)
    with pytest.raises(TypeError, match="spec"):
        bc.sweep(42, tmp_path / "e")
    with pytest.raises(FileNotFoundError):
        bc.sweep(str(tmp_path / "no_such_spec.json"), tmp_path / "f")
