"""The Python package against the CLI. The CLI is the binary in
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
    assert len(folder["files"]) == 3 + 5 * 12  # index.html and 12 figures at each of 5 C_T
    exe = os.environ.get("COAX_BEMT_CLI")
    args = ["run", "harrington-1", "--quiet", "--out", str(tmp_path / "from-cli")]
    cmd = [exe, *args] if exe else ["cargo", "run", "--release", "--quiet", "--", *args]
    subprocess.run(cmd, cwd=REPO, check=True, capture_output=True)
    for name in folder["files"]:
        assert (out / name).read_bytes() == (tmp_path / "from-cli" / name).read_bytes(), name
    with pytest.raises(OSError, match="cannot write"):
        coax_bemt.Case.builtin("harrington-1").write_report(out / "sweep.csv" / "inside")


def test_the_vortex_coupling_is_selectable_from_python():
    # the two-way vortex-theory coupling by the case's keys.
    case = coax_bemt.Case.builtin("ramasamy").with_changes(coupling={"model": "vortex"})
    v = case.trim(ct=0.014, z_over_d=0.25)
    p = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25)
    assert abs(v["upper"]["ct"] + v["lower"]["ct"] - 0.014) < 1e-8
    assert abs(v["lower"]["ct"] / v["upper"]["ct"] - p["lower"]["ct"] / p["upper"]["ct"]) > 0.01


# results as objects, arrays and DataFrames; climb_ratio;
# errors naming the user's keys; the case parsed once.

def test_results_are_objects_with_attributes_and_arrays():
    r = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25)
    assert isinstance(r, coax_bemt.TrimResult)
    assert r.theta_upper_deg == r["theta_upper_deg"]
    assert r.upper.cp == r["upper"]["cp"]
    assert isinstance(r.sections.lower.inflow, np.ndarray)
    d = r.to_dict()
    assert type(d) is dict and type(d["sections"]["lower"]["inflow"]) is list
    json.dumps(d)  # plain JSON types
    with pytest.raises(AttributeError, match="theta_upper_deg"):
        r.theta_upper
    s = coax_bemt.single("ramasamy", ct=0.007)
    assert isinstance(s, coax_bemt.SingleResult) and abs(s.ct - 0.007) < 1e-8


def test_a_sweep_has_arrays_per_thrust_and_a_dataframe():
    s = coax_bemt.sweep("ramasamy")
    assert isinstance(s, coax_bemt.SweepResult)
    assert s.thrusts == [0.014, 0.007]
    high = s.at(0.014)
    assert len(high.points) == 16
    z = high.z_over_d
    assert isinstance(z, np.ndarray) and z.shape == (16,) and z[0] == 0.02
    ct = high.column("upper.ct") + high.column("lower.ct")
    assert np.allclose(ct, 0.014, atol=1e-8)
    df = s.to_dataframe()
    assert len(df) == 32
    for col in ["z_over_d", "ct_required", "upper_ct", "lower_cp", "fm_coax_eq23"]:
        assert col in df.columns, col
    assert np.allclose(df[df.ct_required == 0.014]["upper_ct"].to_numpy(), high.column("upper.ct"))


def test_climb_ratio_is_an_argument():
    hover = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25)
    climb = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25, climb_ratio=0.02)
    assert climb.climb_ratio == 0.02 and hover.climb_ratio == 0.0
    # Climbing at the same thrust needs more power and more collective.
    assert climb.upper.cp > hover.upper.cp and climb.theta_upper_deg > hover.theta_upper_deg
    want = cli("trim", "ramasamy", "--ct", "0.014", "--z-over-d", "0.25", "--json")
    assert_agree(hover, want)
    with pytest.raises(coax_bemt.InputError, match="climb_ratio"):
        coax_bemt.trim("ramasamy", climb_ratio=-0.1)
    sw = coax_bemt.sweep("harrington-1", climb_ratio=0.01)
    assert all(p.climb_ratio == 0.01 for p in sw.points)


def test_dimensional_results_in_python():
    case = coax_bemt.Case.builtin("ramasamy").with_changes(operating={"diameter_m": 1.322, "rpm": 800})
    r = case.trim(ct=0.014, z_over_d=0.25)
    assert abs(r.dimensional.rpm - 800) < 1e-9
    assert r.dimensional.thrust_n > 0 and r.upper.torque_n_m > 0
    assert "dimensional_thrust_n" in case.sweep().to_dataframe().columns


def test_dict_errors_name_the_users_keys():
    d = coax_bemt.Case.builtin("ramasamy").to_dict()
    d["rotor"]["bladez"] = 3
    with pytest.raises(coax_bemt.InputError) as e:
        coax_bemt.Case.from_dict(d)
    assert "rotor.bladez" in str(e.value) and "line 1" not in str(e.value)
    d = coax_bemt.Case.builtin("ramasamy").to_dict()
    d["rotor"]["airfoil"]["lift_slope"] = "steep"
    with pytest.raises(coax_bemt.InputError) as e:
        coax_bemt.Case.from_dict(d)
    assert "rotor.airfoil" in str(e.value) and "column" not in str(e.value)


def test_validity_warnings_are_python_warnings():
    with pytest.warns(coax_bemt.CoaxBemtWarning, match="without stall"):
        r = coax_bemt.trim("ramasamy", ct=0.03, z_over_d=0.25)
    assert r.warnings


def test_the_case_is_parsed_once(tmp_path):
    # A case with a polar file: once the Case is made, the file is not read
    # again (it is gone, and the solve still runs).
    polar = tmp_path / "polar.dat"
    lines = ["flat plate", "1", "0"] + [f"{a} {2 * np.pi * np.radians(a):.6f} {0.01 + 0.5 * np.radians(a) ** 2:.6f}" for a in range(-20, 21)]
    polar.write_text("\n".join(lines) + "\n")
    text = coax_bemt.Case.builtin("ramasamy").to_dict()
    text["rotor"]["airfoil"] = {"kind": "table", "file": "polar.dat"}
    case = coax_bemt.Case.from_dict(text, base_dir=str(tmp_path))
    first = case.trim(ct=0.01, z_over_d=0.25)
    polar.unlink()
    again = case.trim(ct=0.01, z_over_d=0.25)
    assert again.theta_upper_deg == first.theta_upper_deg


def test_every_public_function_has_a_full_docstring():
    for f in [coax_bemt.trim, coax_bemt.sweep, coax_bemt.single, coax_bemt.Case.trim,
              coax_bemt.Case.sweep, coax_bemt.Case.single, coax_bemt.Case.from_dict]:
        doc = f.__doc__ or ""
        assert len(doc.split()) >= 15, f.__name__
    assert "InputError" in coax_bemt.Case.trim.__doc__ and "climb_ratio" in coax_bemt.Case.trim.__doc__
    for cls in [coax_bemt.TrimResult, coax_bemt.RotorResult, coax_bemt.SweepResult]:
        assert len(cls.__doc__.split()) >= 30, cls.__name__


def test_a_drone_trimmed_by_speed_from_python_is_the_clis():
    case = coax_bemt.Case.from_toml(REPO / "examples" / "drone-speeds.toml")
    r = case.trim()
    want = cli("trim", "examples/drone-speeds.toml", "--json")
    assert_agree(r, want)
    # 60 N with equal torques, each rotor at its own speed.
    assert abs(r.upper.thrust_n + r.lower.thrust_n - 60.0) < 1e-6
    assert abs(r.upper.torque_n_m / r.lower.torque_n_m - 1.0) < 1e-8
    assert r.lower.rpm > r.upper.rpm
    s = coax_bemt.Case.from_toml(REPO / "examples" / "drone-speed-sweep.toml").sweep()
    assert len(s.points) == 9 and not s.failures
    assert_agree(s.to_dict(), cli("sweep", "examples/drone-speed-sweep.toml", "--json"))
