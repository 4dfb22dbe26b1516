"""Sensitivities, batches, the OpenMDAO component, the optimization example
and the studies."""

import json
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import coax_bemt
from coax_bemt import study

REPO = pathlib.Path(__file__).resolve().parents[2]


def cli(*args):
    exe = os.environ.get("COAX_BEMT_CLI")
    cmd = [exe, *args] if exe else ["cargo", "run", "--release", "--quiet", "--", *args]
    out = subprocess.run(cmd, cwd=REPO, check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def close(a, b, rel=1e-12):
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


def test_trim_sensitivities_are_the_clis():
    r = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25, sensitivities="all")
    c = cli("trim", "ramasamy", "--ct", "0.014", "--z-over-d", "0.25", "--json", "--sensitivities")
    assert r["non_differentiable"] == c["non_differentiable"] == []
    assert set(r["sensitivities"]) == set(c["sensitivities"])
    for o, row in c["sensitivities"].items():
        assert set(row) == set(r["sensitivities"][o])
        for p, v in row.items():
            assert close(v, r["sensitivities"][o][p]), (o, p)
    some = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25, sensitivities=["lower.twist_deg"])
    assert list(some["sensitivities"]["cp"]) == ["lower.twist_deg"]
    assert close(some["sensitivities"]["cp"]["lower.twist_deg"], c["sensitivities"]["cp"]["lower.twist_deg"])
    with pytest.raises(coax_bemt.InputError, match="upper.tip_radius"):
        coax_bemt.trim("ramasamy", sensitivities=["upper.tip_radius"])


def test_batch_is_the_single_trims_and_their_sensitivities():
    z = np.linspace(0.1, 1.0, 7)
    ct = np.array([0.012] * 4 + [0.014] * 3)
    params = ["ct_required", "z_over_d", "upper.twist_deg", "lower.taper"]
    b = coax_bemt.trim_batch("ramasamy", ct, z, design={"upper.twist_deg": -6.0}, sensitivities=params, threads=2)
    assert b.values.shape == (7, len(b.outputs)) and b.sensitivities.shape == (7, len(b.outputs), 4)
    assert b.ok.all(), b.errors
    case = coax_bemt.Case.builtin("ramasamy").with_changes(upper={"twist_deg": -6.0})
    for i in range(7):
        one = case.trim(ct=float(ct[i]), z_over_d=float(z[i]), sensitivities=params)
        # Warm-started in the batch, cold alone: the same root to the
        # Newton tolerance.
        assert abs(b.value("cp")[i] - (one["upper"]["cp"] + one["lower"]["cp"])) < 1e-10
        assert abs(b.value("theta_upper_deg")[i] - one["theta_upper_deg"]) < 1e-7
        for p in params:
            d, e = b.derivative("cp", p)[i], one["sensitivities"]["cp"][p]
            assert abs(d - e) <= 1e-6 * abs(e) + 1e-12, (i, p, d, e)


def test_chord_scale_derivatives_are_with_respect_to_the_designs_value():
    # Away from 1 (the optimization example's optimum has 0.974 and 1.026):
    # d/d(chord_scale) of the design's value, against central differences.
    design = {"upper.chord_scale": 0.9, "lower.chord_scale": 1.15, "lower.twist_deg": -8.0}
    names = ["upper.chord_scale", "lower.chord_scale"]
    assert {k: v for k, v in coax_bemt.design_parameters("ramasamy", design).items() if k in names} == \
        {"upper.chord_scale": 0.9, "lower.chord_scale": 1.15}

    def cp(d):
        return coax_bemt.trim_batch("ramasamy", 0.012, 0.3, design=d, sensitivities=names, newton_tolerance=1e-14)

    b = cp(design)
    for p in names:
        h = 1e-4
        fd = (cp({**design, p: design[p] + h}).value("cp")[0] - cp({**design, p: design[p] - h}).value("cp")[0]) / (2 * h)
        assert abs(b.derivative("cp", p)[0] - fd) <= 1e-6 * abs(fd), (p, b.derivative("cp", p)[0], fd)


def test_a_point_that_cannot_be_trimmed_does_not_stop_the_batch():
    b = coax_bemt.trim_batch("ramasamy", [0.012, 0.012, 0.012], [0.25, -1.0, 0.5])
    assert b.ok.tolist() == [True, False, True]
    assert "z_over_d" in b.errors[1] and np.isnan(b.values[1]).all()


om = pytest.importorskip("openmdao.api")


def test_openmdao_partials_are_exact():
    from coax_bemt.openmdao import CoaxialTrimComp

    p = om.Problem(reports=False)
    dvs = ["upper.twist_deg", "upper.taper", "lower.chord_scale"]
    outs = ["cp", "fm_coax_eq23", "theta_upper_deg", "upper.ct"]
    p.model.add_subsystem("rotor", CoaxialTrimComp(case="ramasamy", num_nodes=3, design_variables=dvs,
                                                   outputs=outs), promotes=["*"])
    p.setup(force_alloc_complex=False)
    p.set_val("ct_required", [0.010, 0.012, 0.014])
    p.set_val("z_over_d", [0.2, 0.4, 0.8])
    p.set_val("climb_ratio", [0.01, 0.02, 0.03])
    p.set_val("upper_twist_deg", -5.0)
    p.run_model()
    data = p.check_partials(method="fd", form="central", step=1e-5, step_calc="rel_avg", out_stream=None,
                            compact_print=True)
    worst = 0.0
    for comp, partials in data.items():
        for (of, wrt), d in partials.items():
            exact, fd = np.asarray(d["J_fwd"]), np.asarray(d["J_fd"])
            scale = np.maximum(np.abs(fd), np.abs(exact))
            mask = scale > 1e-6 * np.abs(scale).max()  # the sparse pattern's structural zeros aside
            if mask.any():
                rel = np.abs(exact - fd)[mask] / scale[mask]
                worst = max(worst, rel.max())
                assert rel.max() <= 1e-6, (of, wrt, rel.max())
    print("worst relative partial error", worst)


def test_openmdao_raises_analysis_error_on_an_untrimmable_point():
    from coax_bemt.openmdao import CoaxialTrimComp

    p = om.Problem(reports=False)
    p.model.add_subsystem("rotor", CoaxialTrimComp(case="ramasamy", num_nodes=2), promotes=["*"])
    p.setup()
    p.set_val("z_over_d", [0.25, -0.5])
    with pytest.raises(om.AnalysisError, match="node 1"):
        p.run_model()


def test_the_optimization_example_converges_trimmed_within_bounds(tmp_path):
    sys.path.insert(0, str(REPO / "python" / "examples"))
    import optimize_coax

    r = optimize_coax.run(True, str(tmp_path / "exact.sql"))
    assert r["success"], r
    opt = r["optimum"]
    # The trim's torque balance and thrust, to 1e-8.
    assert abs(opt["upper_cp"] - opt["lower_cp"]) < 1e-8
    assert abs(opt["ct"] - optimize_coax.CT_REQUIRED) < 1e-8
    for name, (lo, hi) in optimize_coax.BOUNDS.items():
        assert lo - 1e-12 <= opt[name] <= hi + 1e-12, name
    assert abs(opt["upper_chord_scale"] + opt["lower_chord_scale"] - 2.0) < 1e-8
    assert opt["fm_coax_eq23"] > r["start"]["fm_coax_eq23"]
    print("FM", r["start"]["fm_coax_eq23"], "->", opt["fm_coax_eq23"], "in", r["iterations"], "iterations,",
          f"{r['wall_s']:.2f} s, KKT {r['kkt_residual']:.2e}")


def test_a_200_point_study_is_the_same_serially_and_on_dask():
    distributed = pytest.importorskip("distributed")
    samples = study.latin_hypercube({"upper.twist_deg": (-12.0, 0.0), "z_over_d": (0.1, 1.0),
                                     "ct_required": (0.008, 0.014)}, 200, seed=7)
    serial = study.run("ramasamy", samples, sensitivities=["upper.twist_deg"], chunk_size=40)
    assert len(serial) == 200 and (serial["error"] == "").all()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        on_dask = study.run("ramasamy", samples, sensitivities=["upper.twist_deg"], chunk_size=40, engine=client)
    import pandas.testing

    pandas.testing.assert_frame_equal(serial, on_dask, check_exact=True)
    g = study.grid({"z_over_d": [0.2, 0.5], "ct_required": [0.01, 0.012]})
    assert list(zip(g["z_over_d"], g["ct_required"])) == [(0.2, 0.01), (0.2, 0.012), (0.5, 0.01), (0.5, 0.012)]
