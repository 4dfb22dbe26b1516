"""The optimized coaxial rotor of docs/DESIGN.md, in one command:

    python python/examples/optimize_coax.py [--out DIR] [--no-fd] [--wake-edge area|midpoint]

OpenMDAO's ScipyOptimizeDriver (SLSQP) minimizes the pair's power C_P at
C_T,req = 0.012 in hover, torque-balanced (the trim enforces both to the
Newton tolerance), over each rotor's linear twist, taper ratio and chord
scale and the separation Z/d, within the bounds below, with the total blade
area held (chord scales summing to 2: the pair's solidity fixed up to the
taper's small effect on the thrust-weighted solidity). It runs once with
the library's exact gradients and once with OpenMDAO's finite differences,
prints start and optimum side by side, the iterations, the wall time and
the KKT residual, and writes the objective against iteration as an SVG.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

import numpy as np
import openmdao.api as om

import coax_bemt
from coax_bemt.openmdao import CoaxialTrimComp

CT_REQUIRED = 0.012
# The case optimized; main's --wake-edge sets its [coupling] wake_edge.
CASE = coax_bemt.Case.builtin("ramasamy")
BOUNDS = {
    "upper_twist_deg": (-20.0, 0.0),
    "lower_twist_deg": (-20.0, 0.0),
    "upper_taper": (0.4, 1.0),
    "lower_taper": (0.4, 1.0),
    "upper_chord_scale": (0.7, 1.3),
    "lower_chord_scale": (0.7, 1.3),
    "z_over_d": (0.1, 0.6),
}
OUTPUTS = ["cp", "ct", "fm_coax_eq23", "theta_upper_deg", "theta_lower_deg", "upper_ct", "lower_ct",
           "upper_cp", "lower_cp"]


def problem(exact: bool, recorder_path: str | None = None) -> om.Problem:
    p = om.Problem(reports=False)
    names = {"upper_ct": "upper.ct", "lower_ct": "lower.ct", "upper_cp": "upper.cp", "lower_cp": "lower.cp"}
    comp = CoaxialTrimComp(case=CASE, num_nodes=1, outputs=[names.get(o, o) for o in OUTPUTS])
    p.model.add_subsystem("rotor", comp, promotes=["*"])
    p.model.add_subsystem("area", om.ExecComp("total = upper_chord_scale + lower_chord_scale"), promotes=["*"])
    p.model.set_input_defaults("ct_required", np.array([CT_REQUIRED]))
    p.model.set_input_defaults("z_over_d", np.array([0.25]))
    p.model.set_input_defaults("climb_ratio", np.array([0.0]))
    for name, (lo, hi) in BOUNDS.items():
        p.model.add_design_var(name, lower=lo, upper=hi)
    p.model.add_objective("cp", scaler=1e3)
    p.model.add_constraint("total", equals=2.0)
    p.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", tol=1e-10, maxiter=200, disp=False)
    if not exact:
        p.model.approx_totals(method="fd", step=1e-6, form="central")
    if recorder_path:
        p.driver.add_recorder(om.SqliteRecorder(recorder_path))
        p.driver.recording_options["includes"] = ["cp"]
    p.setup()
    return p


def state(p: om.Problem) -> dict:
    v = {k: float(np.asarray(p.get_val(k)).ravel()[0]) for k in list(BOUNDS) + OUTPUTS}
    v["upper_share"] = v["upper_ct"] / v["ct"]
    return v


def kkt_residual(p: om.Problem) -> float:
    """‖∇C_P − μ ∇(area)‖ over the design variables not on a bound, μ the
    least-squares multiplier of the area constraint (scaled objective)."""
    totals = p.compute_totals(of=["cp", "total"], wrt=list(BOUNDS), return_format="flat_dict")
    g = np.array([float(np.ravel(totals[("cp", n)])[0]) for n in BOUNDS])
    a = np.array([float(np.ravel(totals[("total", n)])[0]) for n in BOUNDS])
    x = np.array([float(np.ravel(p.get_val(n))[0]) for n in BOUNDS])
    lo = np.array([b[0] for b in BOUNDS.values()])
    hi = np.array([b[1] for b in BOUNDS.values()])
    free = (x > lo + 1e-6) & (x < hi - 1e-6)
    if not free.any():
        return 0.0
    mu = (a[free] @ g[free]) / max(a[free] @ a[free], 1e-300)
    return float(np.linalg.norm(g[free] - mu * a[free]))


def run(exact: bool, recorder_path: str | None = None) -> dict:
    p = problem(exact, recorder_path)
    p.run_model()
    start = state(p)
    t0 = time.perf_counter()
    failed = p.run_driver()
    wall = time.perf_counter() - t0
    res = p.driver.result if hasattr(p.driver, "result") else None
    out = {
        "exact_gradients": exact,
        "success": bool(getattr(res, "success", not failed.success if hasattr(failed, "success") else not failed)),
        "iterations": int(p.driver.iter_count),
        "wall_s": wall,
        "start": start,
        "optimum": state(p),
        "kkt_residual": kkt_residual(p),
    }
    if recorder_path:
        cr = om.CaseReader(recorder_path)
        out["history"] = [float(np.ravel(cr.get_case(c).get_val("cp"))[0]) for c in cr.list_cases("driver", out_stream=None)]
    p.cleanup()
    return out


def svg_plot(histories: dict, path: str) -> None:
    """The objective C_P against driver iteration, one polyline a run."""
    w, h, m = 640, 400, 60
    allv = [v for hs in histories.values() for v in hs]
    lo, hi = min(allv), max(allv)
    span = (hi - lo) or 1.0
    n = max(len(hs) for hs in histories.values())
    colors = ["#1f77b4", "#d62728"]
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
             f'<rect width="{w}" height="{h}" fill="white"/>',
             f'<line x1="{m}" y1="{h - m}" x2="{w - m}" y2="{h - m}" stroke="black"/>',
             f'<line x1="{m}" y1="{m}" x2="{m}" y2="{h - m}" stroke="black"/>',
             f'<text x="{w / 2}" y="{h - 20}" text-anchor="middle">driver iteration</text>',
             f'<text x="15" y="{h / 2}" transform="rotate(-90 15 {h / 2})" text-anchor="middle">C_P of the pair</text>',
             f'<text x="{m - 5}" y="{m + 4}" text-anchor="end">{hi:.6f}</text>',
             f'<text x="{m - 5}" y="{h - m + 4}" text-anchor="end">{lo:.6f}</text>']
    for k, (label, hs) in enumerate(histories.items()):
        pts = " ".join(f"{m + (w - 2 * m) * i / max(n - 1, 1):.1f},{h - m - (h - 2 * m) * (v - lo) / span:.1f}"
                       for i, v in enumerate(hs))
        parts.append(f'<polyline fill="none" stroke="{colors[k % 2]}" stroke-width="2" points="{pts}"/>')
        parts.append(f'<text x="{w - m - 200}" y="{m + 18 * k}" fill="{colors[k % 2]}">{label} ({len(hs)} iterations)</text>')
    parts.append("</svg>")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(parts) + "\n")


def table(exact: dict, fd: dict | None) -> str:
    rows = list(BOUNDS) + ["theta_upper_deg", "theta_lower_deg", "upper_share", "cp", "fm_coax_eq23"]
    head = "| quantity | start | optimum (exact gradients) |" + (" optimum (finite differences) |" if fd else "")
    lines = [head, "|---|---|---|" + ("---|" if fd else "")]
    for r in rows:
        line = f"| {r} | {exact['start'][r]:.6g} | {exact['optimum'][r]:.6g} |"
        if fd:
            line += f" {fd['optimum'][r]:.6g} |"
        lines.append(line)
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="target/design-optimization")
    ap.add_argument("--no-fd", action="store_true", help="skip the finite-difference run")
    ap.add_argument("--wake-edge", choices=["area", "midpoint"],
                    help="[coupling] wake_edge of the case (default: the case's, \"area\")")
    args = ap.parse_args(argv)
    global CASE
    if args.wake_edge:
        CASE = CASE.with_changes(coupling={"wake_edge": args.wake_edge})
    os.makedirs(args.out, exist_ok=True)
    exact = run(True, os.path.join(args.out, "exact.sql"))
    fd = None if args.no_fd else run(False, os.path.join(args.out, "fd.sql"))
    print(table(exact, fd))
    for r in [exact] + ([fd] if fd else []):
        kind = "exact gradients" if r["exact_gradients"] else "finite differences"
        print(f"{kind}: success {r['success']}, {r['iterations']} iterations, {r['wall_s']:.2f} s, "
              f"KKT residual {r['kkt_residual']:.2e}, FM eq. 23 {r['start']['fm_coax_eq23']:.4f} -> "
              f"{r['optimum']['fm_coax_eq23']:.4f}")
    hist = {"exact gradients": exact["history"]}
    if fd:
        hist["finite differences"] = fd["history"]
    svg_plot(hist, os.path.join(args.out, "objective.svg"))
    with open(os.path.join(args.out, "results.json"), "w", encoding="utf-8") as f:
        json.dump({"exact": exact, "fd": fd}, f, indent=1)
    return 0 if exact["success"] else 1


if __name__ == "__main__":
    sys.exit(main())
