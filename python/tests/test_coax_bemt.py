"""The Python package against the CLI (issue 8). The CLI is the binary in
COAX_BEMT_CLI, else `cargo run --release` from the repository."""

import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import coax_bemt

REPO = pathlib.Path(__file__).resolve().parents[2]


def cli(*args):
    exe = os.environ.get("COAX_BEMT_CLI")
    cmd = [exe, *args] if exe else ["cargo", "run", "--release", "--quiet", "--", *args]
    out = subprocess.run(cmd, cwd=REPO, check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def leaves(v, path=""):
    """Every number in a JSON tree (lists and arrays alike), by path."""
    if isinstance(v, dict):
        for k, x in v.items():
            yield from leaves(x, f"{path}.{k}")
    elif isinstance(v, (list, np.ndarray)):
        for i, x in enumerate(list(v)):
            yield from leaves(x, f"{path}[{i}]")
    elif isinstance(v, (int, float)) and not isinstance(v, bool):
        yield path, float(v)


def assert_agree(a, b, rel=1e-12):
    la, lb = dict(leaves(a)), dict(leaves(b))
    assert la.keys() == lb.keys()
    assert len(la) > 10
    for k, x in la.items():
        assert math.isclose(x, lb[k], rel_tol=rel, abs_tol=1e-300), f"{k}: {x} vs {lb[k]}"


def test_trim_agrees_with_the_cli_to_1e_12():
    r = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25)
    want = cli("trim", "ramasamy", "--ct", "0.014", "--z-over-d", "0.25", "--json")
    assert_agree(r, want)
    # The trim holds: torque balance and total thrust.
    assert abs(r["upper"]["cp"] - r["lower"]["cp"]) < 1e-8
    assert abs(r["upper"]["ct"] + r["lower"]["ct"] - 0.014) < 1e-8


def test_radial_distributions_are_numpy_arrays():
    r = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25)
    inflow = r["sections"]["lower"]["inflow"]
    assert isinstance(inflow, np.ndarray) and inflow.dtype == float and inflow.shape == (50,)
    dct = r["sections"]["upper"]["dct_dr"]
    r_ = r["sections"]["upper"]["r"]
    # C_T = ∫ dC_T/dr dr over equal annuli (midpoint rule).
    dr = r_[1] - r_[0]
    assert abs(dct.sum() * dr - r["upper"]["ct"]) < 1e-12


def test_a_case_from_a_dict_and_from_a_file(tmp_path):
    case = coax_bemt.Case.builtin("ramasamy").to_dict()
    case["operating"] = {"ct": 0.012, "z_over_d": [0.1, 0.5]}
    from_dict = coax_bemt.Case.from_dict(case)
    path = tmp_path / "case.toml"
    path.write_text(coax_bemt._native.builtin_toml("ramasamy").replace("ct = [0.014, 0.007]", "ct = 0.012"))
    from_file = coax_bemt.Case.from_toml(path)
    a = from_dict.trim(z_over_d=0.5)
    b = coax_bemt.trim(str(path), ct=0.012, z_over_d=0.5)
    assert_agree(a, b)
    assert_agree(b, cli("trim", str(path), "--ct", "0.012", "--z-over-d", "0.5", "--json"))
    assert from_file.name == "ramasamy"


def test_sweep_and_single():
    case = coax_bemt.Case.builtin("ramasamy").with_changes(operating={"ct": 0.014, "z_over_d": [0.1, 1.0]})
    s = case.sweep()
    assert len(s["points"]) == 2 and s["failures"] == []
    one = coax_bemt.single("ramasamy", pitch_deg=8.0)
    assert_agree(one, cli("single", "ramasamy", "--pitch-deg", "8", "--json"))
    assert isinstance(one["sections"]["r"], np.ndarray)


def test_solver_choice_from_python():
    case = coax_bemt.Case.builtin("ramasamy").with_changes(trim={"solver": "broyden"})
    ref = case.trim(ct=0.014, z_over_d=0.25)
    r = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25)
    assert r["solved_by"] == "newton" and ref["solved_by"] == "nested"
    assert abs(r["theta_upper_deg"] - ref["theta_upper_deg"]) < 1e-4


def test_errors_are_python_exceptions_with_the_librarys_message():
    good = coax_bemt.Case.builtin("ramasamy")
    with pytest.raises(coax_bemt.InputError, match="blades: must be ≥ 1"):
        good.with_changes(rotor={"blades": 0})
    with pytest.raises(coax_bemt.InputError, match="unknown field"):
        coax_bemt.Case.from_dict({"rotor": {"bladez": 3}, "operating": {"ct": 0.01, "z_over_d": 0.1}})
    with pytest.raises(ValueError, match="ct"):
        coax_bemt.trim("ramasamy", ct=-1.0, z_over_d=0.25)
    with pytest.raises(coax_bemt.InputError, match="neither a file nor a built-in"):
        coax_bemt.trim("no-such-case")
    # A point that cannot be solved (A = B = 0: the coupling does not
    # settle and Newton stops too): an exception, not a crash.
    degenerate = coax_bemt.Case.builtin("ramasamy").with_changes(coupling={"a": 0.0, "b": 0.0})
    with pytest.raises(coax_bemt.ConvergenceError, match="both solves failed"):
        degenerate.trim(ct=0.014, z_over_d=0.25)


def test_write_report_writes_the_folder_the_cli_writes(tmp_path):
    out = tmp_path / "from-python"
    folder = coax_bemt.write_report("harrington-1", out)
    assert folder["failures"] == []
    assert folder["files"][:2] == ["sweep.csv", "sweep.json"]
    assert sorted(folder["files"]) == sorted(p.name for p in out.iterdir())
    assert len(folder["files"]) == 2 + 5 * 12  # 12 figures at each of 5 C_T
    exe = os.environ.get("COAX_BEMT_CLI")
    args = ["run", "harrington-1", "--quiet", "--out", str(tmp_path / "from-cli")]
    cmd = [exe, *args] if exe else ["cargo", "run", "--release", "--quiet", "--", *args]
    subprocess.run(cmd, cwd=REPO, check=True, capture_output=True)
    for name in folder["files"]:
        assert (out / name).read_bytes() == (tmp_path / "from-cli" / name).read_bytes(), name
    with pytest.raises(OSError, match="cannot write"):
        coax_bemt.Case.builtin("harrington-1").write_report(out / "sweep.csv" / "inside")


def test_the_vortex_coupling_is_selectable_from_python():
    # Issue 16: the two-way vortex-theory coupling by the case's keys.
    case = coax_bemt.Case.builtin("ramasamy").with_changes(coupling={"model": "vortex"})
    v = case.trim(ct=0.014, z_over_d=0.25)
    p = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25)
    assert abs(v["upper"]["ct"] + v["lower"]["ct"] - 0.014) < 1e-8
    assert abs(v["lower"]["ct"] / v["upper"]["ct"] - p["lower"]["ct"] / p["upper"]["ct"]) > 0.01
