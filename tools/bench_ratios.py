#!/usr/bin/env python3
"""The speed ratios of docs/PERFORMANCE.md from one `cargo bench --bench bemt` run.

Reads criterion's medians (`<dir>/<bench>/new/estimates.json`) and, when
given, the peer's median (dynbem_rs's hover solve on the `single_hover_40`
case, timed by `../shared/peers/dynbem-hover`, which prints
`median_ns <value>`), and prints each ratio with its goal:

    cargo bench --bench bemt
    cargo run --release --manifest-path ../shared/peers/dynbem-hover/Cargo.toml > peer.txt
    python3 tools/bench_ratios.py --peer peer.txt

Ratios are taken inside one run only: absolute times move by 2x between
the machines this project runs on, and by 1.5x within an hour on one.
"""

import argparse
import glob
import json
import os
import re
import sys


def median_ns(criterion, bench):
    """The median of one bench, in ns (criterion's point estimate)."""
    path = os.path.join(criterion, bench, "new", "estimates.json")
    with open(path) as f:
        return json.load(f)["median"]["point_estimate"]


def floor_bench(criterion, pattern):
    """The one floor bench whose name matches `pattern` (its count varies)."""
    found = sorted(glob.glob(os.path.join(criterion, "single_hover_40_floor", pattern)))
    if len(found) != 1:
        sys.exit(f"expected one single_hover_40_floor/{pattern} in {criterion}, found {len(found)}")
    return os.path.relpath(found[0], criterion)


def peer_ns(text):
    """The peer's median from its output (`median_ns <value>`)."""
    match = re.search(r"median_ns\s+([0-9.eE+-]+)", text)
    if not match:
        sys.exit("the peer's output has no `median_ns <value>` line")
    return float(match.group(1))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--criterion", default="target/criterion", help="criterion's output folder")
    parser.add_argument("--peer", help="a file holding the peer's output (or - for standard input)")
    args = parser.parse_args()
    c = args.criterion
    hover = median_ns(c, "single_hover_40")
    tip_loss, roots = floor_bench(c, "tip_loss_*_evaluations"), floor_bench(c, "roots_*")
    floor = median_ns(c, tip_loss) + median_ns(c, roots)
    trim = median_ns(c, "coax_trim_ramasamy_50")
    sweep = median_ns(c, "coax_sweep_ramasamy_50x50")
    rows = []
    if args.peer:
        text = sys.stdin.read() if args.peer == "-" else open(args.peer).read()
        peer = peer_ns(text)
        rows.append(("peer / single_hover_40", f"{peer / 1e3:.2f} / {hover / 1e3:.3f} µs", peer / hover, ">= 30", peer / hover >= 30))
    rows.append((
        "single_hover_40 / floor",
        f"{hover / 1e3:.3f} / ({median_ns(c, tip_loss) / 1e3:.3f} + {median_ns(c, roots) / 1e3:.3f}) µs",
        hover / floor,
        "<= 1.5",
        hover / floor <= 1.5,
    ))
    rows.append(("coax_trim_ramasamy_50 / single_hover_40", f"{trim / 1e3:.2f} µs", trim / hover, "<= 15", trim / hover <= 15))
    rows.append((
        "coax_sweep_ramasamy_50x50 / 50 / single_hover_40",
        f"{sweep / 1e3:.0f} µs",
        sweep / 50 / hover,
        "<= 6",
        sweep / 50 / hover <= 6,
    ))
    try:
        sens = median_ns(c, "trim_sensitivities_ramasamy_50")
        batch = median_ns(c, "trim_batch_ramasamy_50")
        rows.append(("trim_sensitivities_ramasamy_50 / coax_trim_ramasamy_50", f"{sens / 1e3:.1f} µs", sens / trim, "<= 3", sens / trim <= 3))
        rows.append(("trim_batch_ramasamy_50 / coax_sweep_ramasamy_50x50", f"{batch / 1e3:.0f} µs", batch / sweep, "<= 1.2", batch / sweep <= 1.2))
    except FileNotFoundError:
        pass
    print("| ratio | medians | value | goal | met |")
    print("|---|---|---|---|---|")
    for name, medians, value, goal, met in rows:
        print(f"| {name} | {medians} | {value:.2f} | {goal} | {'yes' if met else 'no'} |")


if __name__ == "__main__":
    main()
