"""An OpenMDAO component of the coaxial trim (optional extra: needs
`openmdao`, `pip install coax-bemt[openmdao]`).

    import openmdao.api as om
    from coax_bemt.openmdao import CoaxialTrimComp
    p = om.Problem()
    p.model.add_subsystem("rotor", CoaxialTrimComp(case="ramasamy", num_nodes=3), promotes=["*"])

`CoaxialTrimComp` trims the pair (torque balance and total thrust, the
case's trim mode) at `num_nodes` operating points. Inputs: per node
`ct_required`, `z_over_d`, `climb_ratio`; the design variables (option
`design_variables`, one scalar input each, shared by the nodes; names as in
`coax_bemt.derivatives` with "." replaced by "_", e.g. `upper_twist_deg`).
Outputs: per node, the trim scalars of option `outputs` (same naming, e.g.
`cp`, `fm_coax_eq23`, `upper_ct`, `theta_upper_deg`). Partials are the
library's exact derivatives (implicit function theorem on the monolithic
system), declared sparse: node i's outputs depend on node i's operating
point only (diagonal rows/cols) and on every design variable. A point that
cannot be trimmed raises `om.AnalysisError` (the optimizer may back off).
"""

from __future__ import annotations

import numpy as np
import openmdao.api as om

from .derivatives import design_parameters, trim_batch

__all__ = ["CoaxialTrimComp", "DEFAULT_DESIGN_VARIABLES", "DEFAULT_OUTPUTS"]

OPERATING_POINT = ["ct_required", "z_over_d", "climb_ratio"]

DEFAULT_DESIGN_VARIABLES = [
    "upper.twist_deg",
    "upper.taper",
    "upper.chord_scale",
    "lower.twist_deg",
    "lower.taper",
    "lower.chord_scale",
]

DEFAULT_OUTPUTS = [
    "cp",
    "ct",
    "fm_coax_eq23",
    "fm_coax_eq24",
    "theta_upper_deg",
    "theta_lower_deg",
    "upper.ct",
    "lower.ct",
    "upper.cp",
    "lower.cp",
    "ku",
]

_UNITS = {
    "theta_upper_deg": "deg",
    "theta_lower_deg": "deg",
    "upper.twist_deg": "deg",
    "lower.twist_deg": "deg",
}


def _var(name: str) -> str:
    return name.replace(".", "_")


class CoaxialTrimComp(om.ExplicitComponent):
    """The coaxial trim at `num_nodes` operating points, with exact partials."""

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int, lower=1, desc="operating points")
        self.options.declare("case", recordable=False, desc="a coax_bemt.Case or anything coax_bemt.trim takes")
        self.options.declare("design_variables", default=list(DEFAULT_DESIGN_VARIABLES), types=list,
                             desc="parameter names, each a scalar input")
        self.options.declare("outputs", default=list(DEFAULT_OUTPUTS), types=list, desc="trim scalars")
        self.options.declare("threads", default=1, types=int, desc="native threads across nodes")
        self.options.declare("newton_tolerance", default=1e-14, types=float,
                             desc="Newton tolerance on the residual norm (rounding: 1e-14)")

    def setup(self):
        nn = self.options["num_nodes"]
        case = self.options["case"]
        start = design_parameters(case)
        for name in self.options["design_variables"]:
            if name not in start:
                raise ValueError(f"design variable {name!r} does not apply to the case; "
                                 f"known: {', '.join(start)}")
        self._start = start
        self.add_input("ct_required", val=np.full(nn, 0.012), desc="required total thrust C_T,req")
        self.add_input("z_over_d", val=np.full(nn, 0.25), desc="separation Z/d")
        self.add_input("climb_ratio", val=np.zeros(nn), desc="climb inflow ratio")
        for name in self.options["design_variables"]:
            self.add_input(_var(name), val=start[name], units=_UNITS.get(name), desc=name)
        for name in self.options["outputs"]:
            self.add_output(_var(name), val=np.zeros(nn), units=_UNITS.get(name), desc=name)
        self._cache = None

    def setup_partials(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        for out in self.options["outputs"]:
            for op in OPERATING_POINT:
                self.declare_partials(_var(out), op, rows=ar, cols=ar)
            for dv in self.options["design_variables"]:
                self.declare_partials(_var(out), _var(dv), rows=ar, cols=np.zeros(nn, dtype=int))

    def _solve(self, inputs):
        key = tuple(np.concatenate([np.asarray(inputs[n], dtype=float).ravel()
                                    for n in OPERATING_POINT + [_var(d) for d in self.options["design_variables"]]]))
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1]
        design = {d: float(np.asarray(inputs[_var(d)]).ravel()[0]) for d in self.options["design_variables"]}
        b = trim_batch(self.options["case"], inputs["ct_required"], inputs["z_over_d"], inputs["climb_ratio"],
                       design=design, sensitivities=OPERATING_POINT + list(self.options["design_variables"]),
                       threads=self.options["threads"], newton_tolerance=self.options["newton_tolerance"])
        bad = [f"node {i}: {e}" for i, e in enumerate(b.errors) if e]
        if bad:
            raise om.AnalysisError("coax-bemt could not trim " + "; ".join(bad))
        self._cache = (key, b)
        return b

    def compute(self, inputs, outputs):
        b = self._solve(inputs)
        for name in self.options["outputs"]:
            v = b.value(name)
            if not np.all(np.isfinite(v)):
                raise om.AnalysisError(f"coax-bemt: output {name} undefined at some node")
            outputs[_var(name)] = v

    def compute_partials(self, inputs, partials):
        b = self._solve(inputs)
        for out in self.options["outputs"]:
            for p in OPERATING_POINT + list(self.options["design_variables"]):
                partials[_var(out), _var(p)] = b.derivative(out, p)
