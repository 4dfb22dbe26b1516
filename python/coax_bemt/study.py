"""Design studies: a grid or a Latin hypercube over case keys (operating
point and design parameters), run in chunks of batch calls serially, on a
local process pool, or on a Dask cluster (given a `distributed.Client`),
collected into a pandas DataFrame (optional extra: needs pandas, and dask
for a cluster).

    from coax_bemt import study
    samples = study.latin_hypercube({"upper.twist_deg": (-15, 0), "z_over_d": (0.1, 1.0)}, 200, seed=1)
    df = study.run("ramasamy", samples, fixed={"ct_required": 0.012})              # serial
    df = study.run("ramasamy", samples, engine="processes")                         # local pool
    df = study.run("ramasamy", samples, engine=client)                              # Dask
    study.run(..., parquet="study.parquet")                                         # also written

Keys are `ct_required`, `z_over_d`, `climb_ratio` (the operating point)
and any parameter of `coax_bemt.design_parameters(case)` (the design). One
row a sample: its keys, every trim output (NaN where it failed), `error`
("" when it trimmed), and with `sensitivities=[...]` the derivatives as
`d(<output>)/d(<parameter>)` columns. Each chunk is one task; a task's rows
are trimmed by batch calls (rows sharing a design in one call), so the
results do not depend on the engine or the chunking.
"""

from __future__ import annotations

import itertools
from typing import Mapping, Optional, Sequence

import numpy as np

OPERATING_POINT = ("ct_required", "z_over_d", "climb_ratio")

__all__ = ["grid", "latin_hypercube", "run"]


def grid(values: Mapping[str, Sequence[float]]) -> dict:
    """Every combination of the given values (the last key varying fastest)."""
    keys = list(values)
    combos = list(itertools.product(*(list(values[k]) for k in keys)))
    return {k: np.array([c[i] for c in combos], dtype=float) for i, k in enumerate(keys)}


def latin_hypercube(bounds: Mapping[str, tuple], n: int, seed: Optional[int] = None) -> dict:
    """`n` samples of a Latin hypercube over `bounds` (key -> (low, high)):
    each key's range cut into n equal strata, one sample in each, the strata
    paired at random."""
    rng = np.random.default_rng(seed)
    out = {}
    for k, (lo, hi) in bounds.items():
        u = (rng.permutation(n) + rng.random(n)) / n
        out[k] = lo + (hi - lo) * u
    return out


def _case_spec(case):
    from . import _case

    c = _case(case)
    return (c._text, c._format, c._base_dir)


def _run_chunk(spec, rows, sensitivities):
    """One task: the rows (dicts of keys) trimmed by batch calls; returns
    (outputs, parameters, values, derivatives, errors) for the rows in order."""
    from . import Case
    from .derivatives import trim_batch

    case = Case(*spec)
    n = len(rows)
    groups = {}
    for i, r in enumerate(rows):
        design = tuple(sorted((k, float(v)) for k, v in r.items() if k not in OPERATING_POINT))
        groups.setdefault(design, []).append(i)
    values = derivs = None
    errors = [""] * n
    outputs = params = None
    for design, idx in groups.items():
        get = lambda k, d: np.array([float(rows[i].get(k, d)) for i in idx])  # noqa: E731
        b = trim_batch(case, get("ct_required", np.nan), get("z_over_d", np.nan), get("climb_ratio", 0.0),
                       design=dict(design), sensitivities=sensitivities, threads=1)
        if values is None:
            outputs, params = b.outputs, b.parameters
            values = np.full((n, len(outputs)), np.nan)
            derivs = np.full((n, len(outputs), len(params)), np.nan)
        values[idx] = b.values
        derivs[idx] = b.sensitivities
        for j, i in enumerate(idx):
            errors[i] = b.errors[j]
    return outputs, params, values, derivs, errors


def run(case, samples: Mapping[str, Sequence[float]], fixed: Optional[Mapping[str, float]] = None,
        sensitivities: Optional[Sequence[str]] = None, chunk_size: int = 50, engine="serial",
        parquet: Optional[str] = None):
    """Runs the study (see the module's doc); `engine` is "serial",
    "processes" (a local process pool) or a `distributed.Client`. Returns a
    pandas DataFrame, also written to `parquet` when given."""
    import pandas as pd

    keys = list(samples)
    n = len(np.asarray(samples[keys[0]])) if keys else 0
    cols = {k: np.asarray(samples[k], dtype=float) for k in keys}
    fixed = dict(fixed or {})
    rows = [{**fixed, **{k: float(cols[k][i]) for k in keys}} for i in range(n)]
    for r in rows:
        if "ct_required" not in r or "z_over_d" not in r:
            raise ValueError("every sample needs ct_required and z_over_d (in samples or fixed)")
    spec = _case_spec(case)
    chunks = [rows[i:i + chunk_size] for i in range(0, n, chunk_size)]
    names = list(sensitivities or [])
    if engine == "serial":
        parts = [_run_chunk(spec, c, names) for c in chunks]
    elif engine == "processes":
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor() as pool:
            parts = list(pool.map(_run_chunk, [spec] * len(chunks), chunks, [names] * len(chunks)))
    elif hasattr(engine, "map") and hasattr(engine, "gather"):
        futures = engine.map(_run_chunk, [spec] * len(chunks), chunks, [names] * len(chunks), pure=False)
        parts = engine.gather(futures)
    else:
        raise ValueError(f"engine: \"serial\", \"processes\" or a distributed.Client, got {engine!r}")
    frame = {k: [r[k] for r in rows] for k in list(fixed) + keys}
    outputs, params = parts[0][0], parts[0][1]
    values = np.concatenate([p[2] for p in parts]) if parts else np.empty((0, 0))
    derivs = np.concatenate([p[3] for p in parts]) if parts else np.empty((0, 0, 0))
    for o, name in enumerate(outputs):
        frame[name] = values[:, o]
    for o, name in enumerate(outputs):
        for k, p in enumerate(params):
            frame[f"d({name})/d({p})"] = derivs[:, o, k]
    frame["error"] = [e for p in parts for e in p[4]]
    df = pd.DataFrame(frame)
    if parquet:
        df.to_parquet(parquet)
    return df
