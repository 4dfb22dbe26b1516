"""Exact sensitivities of trimmed points and batches of points (the
library's implicit-function-theorem derivatives, `coax_bemt::sensitivity`).

    import coax_bemt
    r = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25,
                       sensitivities=["ct_required", "upper.twist_deg"])
    r["sensitivities"]["cp"]["upper.twist_deg"]        # dC_P/dθ_tw,u

    b = coax_bemt.trim_batch("ramasamy", ct=[0.012] * 20, z_over_d=np.linspace(0.1, 1, 20),
                             design={"upper.twist_deg": -8.0}, sensitivities=["upper.twist_deg"])
    b.value("cp"), b.derivative("cp", "upper.twist_deg")   # NumPy arrays, one entry a point

Parameter names: `ct_required`, `z_over_d`, `climb_ratio`, per rotor
`upper.chord_scale`, `upper.taper`, `upper.twist_deg`, `upper.root_cutout`
(and `lower.*`, with `lower.tip_radius`), the coupling's `a`, `b`, `kt`,
`wake_constant`, and the linear polars' `lift_slope`, `cd0`, `cd1`, `cd2`;
`design_parameters(case)` lists those that apply to a case with their values.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Mapping, Optional, Sequence

import numpy as np

__all__ = ["BatchResult", "design_parameters", "trim_batch", "trim_with_sensitivities"]


def _resolve(case):
    from . import _case, _call

    return _case(case), _call


def trim_with_sensitivities(case, ct: Optional[float] = None, z_over_d: Optional[float] = None,
                            sensitivities: Optional[Sequence[str]] = None) -> dict:
    """`trim --json --sensitivities` of one point: the trim's dict with
    "sensitivities" (output -> parameter -> derivative) and
    "non_differentiable" (reasons; empty when the point is differentiable).
    `sensitivities=None` differentiates with respect to every parameter
    that applies to the case."""
    c, call = _resolve(case)
    names = None if sensitivities is None else [str(s) for s in sensitivities]
    out = call(c._native.trim_sensitivities, ct, z_over_d, names)
    from . import _with_arrays

    return _with_arrays(json.loads(out))


def design_parameters(case, design: Optional[Mapping[str, float]] = None) -> dict:
    """The parameters that apply to `case` (with `design`'s set), name ->
    value (a chord scale is the design's, 1 when unset: it scales the
    case's chords)."""
    c, call = _resolve(case)
    pairs = call(c._native.design_parameters, [(str(k), float(v)) for k, v in (design or {}).items()])
    return dict(pairs)


@dataclass
class BatchResult:
    """A batch of trimmed points: `values[i, o]` is output `outputs[o]` at
    point i (NaN where the point could not be trimmed or the output is
    undefined), `sensitivities[i, o, k]` its derivative with respect to
    `parameters[k]`, `errors[i]` why point i failed ("" when it trimmed),
    `non_differentiable[i]` why its derivatives are one-sided ("" when
    they are not)."""

    outputs: list
    parameters: list
    values: np.ndarray
    sensitivities: np.ndarray
    errors: list
    non_differentiable: list = field(default_factory=list)

    def value(self, output: str) -> np.ndarray:
        """Output `output` at every point."""
        return self.values[:, self.outputs.index(output)]

    def derivative(self, output: str, parameter: str) -> np.ndarray:
        """d output / d parameter at every point."""
        return self.sensitivities[:, self.outputs.index(output), self.parameters.index(parameter)]

    @property
    def ok(self) -> np.ndarray:
        """Whether each point trimmed."""
        return np.array([e == "" for e in self.errors], dtype=bool)


def trim_batch(case, ct, z_over_d, climb_ratio=None, design: Optional[Mapping[str, float]] = None,
               sensitivities: Optional[Sequence[str]] = None, threads: Optional[int] = None,
               newton_tolerance: Optional[float] = None) -> BatchResult:
    """Trims `case` (with the parameters of `design` set, e.g.
    {"upper.twist_deg": -8, "lower.taper": 0.7}) at each operating point
    (`ct`, `z_over_d`, `climb_ratio`: arrays of one length, or scalars
    broadcast to it) in one native call with the GIL released, on
    `threads` threads (default: the machine's cores; the batch is cut into
    contiguous chunks, one a thread). Within a chunk the points at one
    C_T,req and λ_c share their reference rotors and form one warm-started
    sweep over their Z/d in batch order, so order the batch along Z/d for
    speed. A derivative with respect to a chord scale is with respect to
    the design's value of it (the case's chords times that value). A point that cannot be trimmed does not
    stop the batch: its row is NaN and `errors` says why. `newton_tolerance`
    replaces the Newton solve's tolerance on the residual norm (1e-11;
    1e-14 converges to rounding, for finite-difference checks)."""
    c, call = _resolve(case)
    ct_a, z_a = np.atleast_1d(np.asarray(ct, dtype=float)), np.atleast_1d(np.asarray(z_over_d, dtype=float))
    climb_a = np.atleast_1d(np.asarray(0.0 if climb_ratio is None else climb_ratio, dtype=float))
    n = max(ct_a.size, z_a.size, climb_a.size)
    ct_a, z_a, climb_a = (np.broadcast_to(a, (n,)).astype(float) for a in (ct_a, z_a, climb_a))
    names = [] if sensitivities is None else [str(s) for s in sensitivities]
    threads = threads or os.cpu_count() or 1
    # On the case parsed once (its NativeCase), not its text.
    outputs, params, values, sens, errors, kinks = call(
        c._native.trim_batch, ct_a.tolist(), z_a.tolist(), climb_a.tolist(),
        [(str(k), float(v)) for k, v in (design or {}).items()], names, int(threads), newton_tolerance)
    no, np_ = len(outputs), len(params)
    return BatchResult(
        outputs=list(outputs),
        parameters=list(params),
        values=np.asarray(values, dtype=float).reshape(n, no),
        sensitivities=np.asarray(sens, dtype=float).reshape(n, no, np_),
        errors=list(errors),
        non_differentiable=list(kinks),
    )
