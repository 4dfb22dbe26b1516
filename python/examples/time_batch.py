"""Wall time a point of the built-in Ramasamy case three ways from Python
(docs/PERFORMANCE.md, "Sensitivities and the Python batch"): one
`trim_batch` call over 50 separations at C_T = 0.014, a Python loop of
single `Case.trim` calls over the same points, and `Case.sweep` of a case
whose Z/d list is those 50 separations (its JSON turned into Python
objects). Medians of interleaved rounds, then of rounds of the batch
alone; a measurement, not a test.

    python python/examples/time_batch.py [--rounds 15] [--threads 1]
"""

import argparse
import statistics
import time

import numpy as np

import coax_bemt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    n = 50
    z = np.linspace(0.02, 1.0, n)  # the separations of benches/common's sweep
    case = coax_bemt.Case.builtin("ramasamy")
    d = case._file
    d["operating"]["ct"] = [0.014]
    d["operating"]["z_over_d"] = [float(v) for v in z]
    swept = coax_bemt.Case.from_dict(d)

    def batch():
        b = coax_bemt.trim_batch(case, ct=0.014, z_over_d=z, threads=args.threads)
        assert b.ok.all()

    def loop():
        for zi in z:
            case.trim(ct=0.014, z_over_d=float(zi))

    def sweep():
        swept.sweep()

    runs = {"trim_batch": batch, "loop of Case.trim": loop, "Case.sweep": sweep}
    times = {k: [] for k in runs}
    for f in runs.values():
        f()  # warm up
    for _ in range(args.rounds):
        for k, f in runs.items():
            t = time.perf_counter()
            f()
            times[k].append(time.perf_counter() - t)
    # The batch again, in rounds of its own (no other call in between:
    # the loop's and the sweep's Python objects are not allocated and freed
    # around it).
    alone = []
    for _ in range(args.rounds):
        t = time.perf_counter()
        batch()
        alone.append(time.perf_counter() - t)
    times["trim_batch, alone"] = alone
    for k, v in times.items():
        m = statistics.median(v)
        print(f"{k:20s} {m * 1e3:8.3f} ms for {n} points, {m / n * 1e6:8.1f} us a point")


if __name__ == "__main__":
    main()
