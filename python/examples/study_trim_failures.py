"""The 20 000-row design study of docs/DESIGN.md ("Design studies"): how
many rows of a Latin hypercube over the built-in `ramasamy` case fail to
trim, and why.

    python python/examples/study_trim_failures.py [--rows N] [--engine processes|serial]
                                                  [--wake-edge area|midpoint]

Samples: `study.latin_hypercube` with seed 3 over upper and lower linear
twist in [-15, 0] deg/R, Z/d in [0.05, 1] and C_T,req in [0.004, 0.014]
(keys in that order, so the rows are reproducible); `--rows` takes the
first N rows of the 20 000 (a deterministic subset); `--wake-edge` sets
`[coupling] wake_edge` (default: the case's, "area"). Prints the number of
rows that fail and each failing row with its stop reason.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

import coax_bemt
from coax_bemt import study

BOUNDS = {
    "upper.twist_deg": (-15.0, 0.0),
    "lower.twist_deg": (-15.0, 0.0),
    "z_over_d": (0.05, 1.0),
    "ct_required": (0.004, 0.014),
}
N = 20_000
SEED = 3


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=N, help="run the first ROWS of the 20 000 samples")
    ap.add_argument("--engine", default="processes", choices=["processes", "serial"])
    ap.add_argument("--case", default="ramasamy")
    ap.add_argument("--wake-edge", choices=["area", "midpoint"], help="[coupling] wake_edge (default: the case's)")
    args = ap.parse_args(argv)
    case = coax_bemt.Case.builtin(args.case)
    if args.wake_edge:
        case = case.with_changes(coupling={"wake_edge": args.wake_edge})
    samples = study.latin_hypercube(BOUNDS, N, seed=SEED)
    samples = {k: v[: args.rows] for k, v in samples.items()}
    t0 = time.perf_counter()
    df = study.run(case, samples, engine=args.engine)
    wall = time.perf_counter() - t0
    bad = df[df["error"] != ""]
    edge = args.wake_edge or "case default"
    print(f"{len(df)} rows ({args.case}, wake edge {edge}, seed {SEED}), {len(bad)} failed to trim, {wall:.1f} s")
    for i, r in bad.iterrows():
        print(f"  row {i}: twist_u {r['upper.twist_deg']:.4f}, twist_l {r['lower.twist_deg']:.4f}, "
              f"Z/d {r['z_over_d']:.5f}, C_T {r['ct_required']:.6f}: {r['error']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
