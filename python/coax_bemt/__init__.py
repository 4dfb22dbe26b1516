"""coax-bemt: blade element momentum theory for coaxial rotors in hover and
axial climb (the Rust library, through its native extension).

    import coax_bemt
    r = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25)
    r["theta_upper_deg"], r["upper"]["cp"]          # scalars
    r["sections"]["lower"]["inflow"]                # a NumPy array
    coax_bemt.write_report("ramasamy", "coax-bemt-report")  # `coax-bemt run`'s folder

A case is a `Case` (from a TOML file, TOML text, a dict with the case file's
keys, or a built-in name), or any of those directly; a `Case` is parsed and
built once, so repeated calls on it run only the solve. Results are objects
with attributes (`r.theta_upper_deg`, `r.upper.cp`, `r.sections.lower.inflow`
as a NumPy array, `r.dimensional.thrust_n` when the case has dimensions)
that are also the CLI's JSON as dicts (`r["upper"]["cp"]`); `to_dict()`
gives plain dicts and lists. A sweep has one array per output across its
points (`s.column("upper.ct")`), its points by C_T (`s.at(0.014)`) and a
pandas DataFrame (`s.to_dataframe()`). Points outside the model's validity
raise `CoaxBemtWarning` through `warnings.warn` (the result stands).
"""

from __future__ import annotations

import json
import os
import warnings
from typing import Any, Mapping, Optional, Union

import numpy as np

from . import _native

__all__ = [
    "Case",
    "CoaxBemtError",
    "CoaxBemtWarning",
    "RotorResult",
    "Sections",
    "SingleResult",
    "SweepResult",
    "TrimResult",
    "ConvergenceError",
    "InputError",
    "builtin_cases",
    "single",
    "sweep",
    "trim",
    "write_report",
    "__version__",
]

__version__ = _native.version()


class CoaxBemtError(Exception):
    """Base of the errors coax-bemt raises."""


class InputError(CoaxBemtError, ValueError):
    """An invalid case or argument; the message names the field."""


class ConvergenceError(CoaxBemtError, RuntimeError):
    """A solver stopped without converging; the message says why."""


class CoaxBemtWarning(UserWarning):
    """A solved point outside the model's validity: a station past the
    stated stall angle (12°) of a linear polar without stall, a collective
    outside −5° to 25°, or a coaxial FM by eq. 23 above 1. The result
    stands; the warning says what to be careful of."""


class _Result(dict):
    """A result: a dict (the CLI's JSON, keys as documented) whose keys are
    also attributes; nested tables are results too."""

    _nested: dict = {}

    def __init__(self, d: Mapping[str, Any]):
        super().__init__()
        for k, v in d.items():
            cls = self._nested.get(k)
            if cls is not None and isinstance(v, Mapping):
                v = cls(v)
            self[k] = v

    def __getattr__(self, key: str):
        try:
            return self[key]
        except KeyError:
            raise AttributeError(
                f"{type(self).__name__} has no attribute {key!r} (it has: {', '.join(self)})"
            ) from None

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.keys()))

    def to_dict(self) -> dict:
        """Plain dicts, lists and floats (NumPy arrays as lists), as the
        CLI's JSON prints them."""
        return _plain(self)


def _plain(v):
    if isinstance(v, Mapping):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


class Sections(_Result):
    """One rotor's radial distributions, each a float NumPy array over the
    stations: `r` (r/R, station midpoints), `dct_dr` (dC_T/dr), `inflow`
    (total inflow ratio λ), `alpha_deg` (angle of attack, degrees),
    `tip_loss` (Prandtl factor F)."""

    def __init__(self, d: Mapping[str, Any]):
        super().__init__({k: np.asarray(v, dtype=float) if isinstance(v, list) else v for k, v in d.items()})


class PairSections(_Result):
    """Both rotors' distributions: `upper` and `lower`, each `Sections`."""

    _nested = {"upper": Sections, "lower": Sections}


class Dimensional(_Result):
    """Dimensional totals, present when the case gives a size (`radius_m` or
    `diameter_m`) and a speed (`tip_speed_m_s` or `rpm`): `radius_m` (m),
    `tip_speed_m_s` (m/s), `rpm`, `density_kg_m3`, `thrust_n` (total, N),
    `thrust_gf` (grams-force), `power_w` (total, W), `disk_loading_n_m2`
    (total thrust over one disk, N/m²), `power_loading_n_w` (T/P, N/W, None
    where P ≤ 0)."""


class RotorResult(_Result):
    """One rotor of a trimmed point: `ct`, `cp` (= C_Q), `cp_induced`,
    `cp_profile` (nondimensional on the rotor's own disk, C_T =
    T/(ρπR²(ΩR)²), C_P = P/(ρπR²(ΩR)³)), `fm` (C_T^1.5/(√2 C_P), None where
    undefined), `stations_without_root`; with dimensions also `thrust_n`
    (N), `power_w` (W) and `torque_n_m` (N·m)."""


class TrimResult(_Result):
    """A trimmed point (`trim --json`). Attributes: `z_over_d`,
    `ct_required`, `climb_ratio` (λ_c = V_c/ΩR), `theta_upper_deg`,
    `theta_lower_deg` (collectives at 0.75 R, degrees), `ku`, `kl` (wake
    contractions), `thrust_ratio` (C_Tl/C_Tu), `upper`, `lower`
    (`RotorResult`), `fm_coax_eq23` (can exceed 1: its bound is √2),
    `fm_coax_eq24`, `kappa_sep`, `kappa_int`, `kappa_upper`, `kappa_lower`,
    `induced_power_ratio_upper`, `induced_power_ratio_lower` (None where
    undefined), `solved_by`, `coupling_sweeps`, `trim_iterations`,
    `trim_residual`, `warnings` (list of str), `dimensional`
    (`Dimensional`, when the case has dimensions) and `sections`
    (`PairSections`, NumPy arrays)."""

    _nested = {"upper": RotorResult, "lower": RotorResult, "sections": PairSections, "dimensional": Dimensional}


class SingleResult(_Result):
    """The upper rotor alone (`single --json`): `theta_deg`, `ct`, `cp`,
    `cp_induced`, `cp_profile`, `fm`, `climb_ratio`, `warnings`,
    `sections` (`Sections`), and with dimensions `torque_n_m` and
    `dimensional` (`Dimensional`)."""

    _nested = {"sections": Sections, "dimensional": Dimensional}


def _flat(point: Mapping[str, Any], prefix: str = "") -> dict:
    """A point's scalars as one flat dict, nested keys joined by `_`
    (upper_ct, dimensional_thrust_n); sections and warnings left out."""
    out = {}
    for k, v in point.items():
        if k in ("sections", "warnings", "sensitivities"):
            continue
        if isinstance(v, Mapping):
            out.update(_flat(v, f"{prefix}{k}_"))
        else:
            out[f"{prefix}{k}"] = v
    return out


class SweepResult(_Result):
    """Sweeps (`sweep --json`): `points` (a list of `TrimResult`, by C_T then
    Z/d) and `failures` (points that could not be trimmed: ct_required,
    z_over_d, error). `thrusts` lists the C_T values, `at(ct)` the points
    at one of them, `column("upper.ct")` one output as a NumPy array over
    the points, attributes such as `s.z_over_d` or `s.fm_coax_eq23` are
    the columns of top-level outputs, and `to_dataframe()` gives a pandas
    DataFrame, one row per point."""

    def __init__(self, d: Mapping[str, Any]):
        super().__init__({})
        self["points"] = [p if isinstance(p, TrimResult) else TrimResult(p) for p in d.get("points", [])]
        self["failures"] = list(d.get("failures", []))

    def __getattr__(self, key: str):
        if key in self:
            return self[key]
        if self["points"] and key in self["points"][0]:
            return self.column(key)
        raise AttributeError(f"SweepResult has no attribute {key!r}")

    @property
    def thrusts(self) -> list:
        """The required C_T values, in order."""
        out = []
        for p in self["points"]:
            if p["ct_required"] not in out:
                out.append(p["ct_required"])
        return out

    def at(self, ct: float) -> "SweepResult":
        """The sweep at one required C_T (points and failures)."""
        return SweepResult({
            "points": [p for p in self["points"] if p["ct_required"] == ct],
            "failures": [f for f in self["failures"] if f["ct_required"] == ct],
        })

    def column(self, name: str) -> np.ndarray:
        """One output over the points as a float array; `name` is a key or a
        dotted path ("upper.ct", "dimensional.thrust_n"); undefined values
        are NaN."""
        def pick(p):
            v = p
            for k in name.split("."):
                if not isinstance(v, Mapping) or k not in v:
                    raise KeyError(f"column: no output {name!r} (e.g. 'z_over_d', 'upper.ct')")
                v = v[k]
            return np.nan if v is None else float(v)
        return np.array([pick(p) for p in self["points"]], dtype=float)

    def to_dataframe(self):
        """A pandas DataFrame, one row per point, one column per scalar output
        (nested keys joined by `_`: upper_ct, dimensional_thrust_n). Needs
        pandas (`pip install pandas`)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover
            raise ImportError("SweepResult.to_dataframe needs pandas: pip install pandas") from e
        return pd.DataFrame([_flat(p) for p in self["points"]])


def _warn(result):
    points = result["points"] if isinstance(result, SweepResult) else [result]
    for p in points:
        for w in p.get("warnings", []):
            warnings.warn(w, CoaxBemtWarning, stacklevel=4)
    return result


def _call(fn, *args, **kwargs):
    try:
        return fn(*args, **kwargs)
    except ValueError as e:
        raise InputError(str(e)) from None
    except RuntimeError as e:
        raise ConvergenceError(str(e)) from None


class Case:
    """A validated case: the geometry, models, operating points and solver
    settings of a case file, parsed and built once (polar files read once).

    Make one with `Case.builtin(name)`, `Case.from_toml(path)`,
    `Case.from_toml_string(text)` or `Case.from_dict(d)`; each raises
    `InputError` naming the key at fault (`rotor.blades: ...`)."""

    def __init__(self, text: str, fmt: str, base_dir: Optional[str] = None):
        self._text, self._format, self._base_dir = text, fmt, base_dir
        self._native = _call(_native.NativeCase, text, fmt, base_dir)
        self._file = json.loads(self._native.file_json())

    @classmethod
    def builtin(cls, name: str) -> "Case":
        """A built-in case ("ramasamy", "harrington-1", "harrington-2").
        Raises `InputError` listing the names for any other."""
        return cls(name, "builtin")

    @classmethod
    def from_toml(cls, path: Union[str, os.PathLike]) -> "Case":
        """A case file (TOML); polar files are relative to its folder.
        Raises `InputError` for a missing, oversized or invalid file."""
        path = os.fspath(path)
        try:
            size = os.path.getsize(path)
        except OSError as e:
            raise InputError(f"cannot read case file {path}: {e.strerror}") from None
        if size > 16 << 20:
            raise InputError(f"case file {path} is too large: more than 16 MiB")
        with open(path, encoding="utf-8") as f:
            text = f.read(16 << 20)
        return cls(text, "toml", os.path.dirname(os.path.abspath(path)))

    @classmethod
    def from_toml_string(cls, text: str, base_dir: Optional[str] = None) -> "Case":
        """Case-file text (TOML); polar files are relative to `base_dir`
        (default: the working directory)."""
        return cls(text, "toml", base_dir)

    @classmethod
    def from_dict(cls, case: Mapping[str, Any], base_dir: Optional[str] = None) -> "Case":
        """A dict with the case file's tables and keys, e.g.
        {"rotor": {"blades": 3, ...}, "operating": {"ct": 0.014, "z_over_d": 0.25}}.
        An unknown key or a wrong value raises `InputError` naming its path
        in the dict (`rotor.bladez: unknown field ...`)."""
        return cls(json.dumps(case), "json", base_dir)

    def to_dict(self) -> dict:
        """The case file as a dict (keys as given; defaults not filled in)."""
        return json.loads(json.dumps(self._file))

    def with_changes(self, **tables: Mapping[str, Any]) -> "Case":
        """A copy with some tables' keys replaced, e.g.
        case.with_changes(trim={"solver": "newton"})."""
        d = self.to_dict()
        for table, keys in tables.items():
            d.setdefault(table, {}).update(keys)
        return Case.from_dict(d, self._base_dir)

    @property
    def name(self) -> str:
        """The case's name (default "case")."""
        return self._file.get("name", "case")

    def trim(self, ct: Optional[float] = None, z_over_d: Optional[float] = None,
             climb_ratio: Optional[float] = None, sensitivities=None) -> TrimResult:
        """One point, trimmed in the case's trim mode.

        ct: required total C_T (default: the case's first); z_over_d:
        separation by diameter (default: the case's first); climb_ratio:
        λ_c = V_c/ΩR ≥ 0 (default: the case's, hover unless it says).
        Returns a `TrimResult`. Raises `InputError` for a bad argument,
        `ConvergenceError` when the trim fails; warns `CoaxBemtWarning` for a
        point outside the model's validity. sensitivities: parameter names
        (see `coax_bemt.derivatives.design_parameters`) or "all"; with it the
        result is the trim's dict plus "sensitivities" (output -> parameter ->
        exact derivative) and "non_differentiable" (reasons, empty when the
        point is differentiable)."""
        if sensitivities is not None:
            from .derivatives import trim_with_sensitivities

            case = self if climb_ratio is None else self.with_changes(operating={"climb_ratio": climb_ratio})
            names = None if isinstance(sensitivities, str) and sensitivities == "all" else sensitivities
            return trim_with_sensitivities(case, ct, z_over_d, names)
        out = _call(self._native.trim, ct, z_over_d, climb_ratio)
        return _warn(TrimResult(out))

    def sweep(self, sections: bool = False, climb_ratio: Optional[float] = None) -> SweepResult:
        """The case's Z/d list at each of its C_T (warm-started point to
        point). sections: include radial distributions (default False);
        climb_ratio: as in `trim`. Returns a `SweepResult`; points that
        cannot be trimmed are in its `failures`, not errors."""
        out = _call(self._native.sweep, sections, climb_ratio)
        return _warn(SweepResult(out))

    def single(self, pitch_deg: Optional[float] = None, ct: Optional[float] = None,
               climb_ratio: Optional[float] = None) -> SingleResult:
        """The upper rotor alone, at a collective `pitch_deg` (degrees at
        0.75 R) or trimmed to a thrust coefficient `ct` (exactly one of the
        two; `InputError` otherwise). climb_ratio: as in `trim`. Returns a
        `SingleResult`."""
        out = _call(self._native.single, pitch_deg, ct, climb_ratio)
        return _warn(SingleResult(out))

    def write_report(self, out: Union[str, os.PathLike]) -> dict:
        """Runs the case's sweeps and writes the report folder `coax-bemt run`
        writes to `out` (created if missing): index.html, sweep.csv,
        sweep.json and the SVG plots of the paper's figures, the same files
        byte for byte. Returns {"files": [names written], "failures":
        [points that could not be trimmed, left out of the report]}; raises
        OSError when a file cannot be written."""
        out = _call(self._native.write_report, os.fspath(out))
        return json.loads(out)

    def __repr__(self) -> str:
        return f"Case({self.name!r})"


CaseLike = Union[Case, Mapping[str, Any], str, os.PathLike]


_BUILTIN_CACHE: dict = {}


def _case(case: CaseLike) -> Case:
    if isinstance(case, Case):
        return case
    if isinstance(case, Mapping):
        return Case.from_dict(case)
    text = os.fspath(case)
    if text in builtin_cases() and not os.path.exists(text):
        # A built-in case never changes: built once per session.
        if text not in _BUILTIN_CACHE:
            _BUILTIN_CACHE[text] = Case.builtin(text)
        return _BUILTIN_CACHE[text]
    if os.path.exists(text):
        return Case.from_toml(text)
    raise InputError(f"case: {text!r} is neither a file nor a built-in case ({', '.join(builtin_cases())})")


_ARRAY_KEYS = {"r", "dct_dr", "inflow", "alpha_deg", "tip_loss"}


def _with_arrays(v):
    """The JSON with every radial distribution as a float NumPy array."""
    if isinstance(v, dict):
        return {k: (np.asarray(x, dtype=float) if k in _ARRAY_KEYS and isinstance(x, list) else _with_arrays(x))
                for k, x in v.items()}
    if isinstance(v, list):
        return [_with_arrays(x) for x in v]
    return v


def builtin_cases() -> list:
    """The names of the built-in cases."""
    return list(_native.builtin_names())


def trim(case: CaseLike, ct: Optional[float] = None, z_over_d: Optional[float] = None,
         climb_ratio: Optional[float] = None, sensitivities=None) -> TrimResult:
    """A trimmed point: `coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25)`.

    case: a `Case`, a built-in name, a case file path or a dict; the rest as
    `Case.trim` (defaults: the case's first C_T and Z/d, its climb ratio).
    With `sensitivities=["upper.twist_deg", ...]` (or "all"), the result is
    the trim's dict with their exact derivatives under "sensitivities" (see
    `coax_bemt.derivatives`). For many calls, make the `Case` once:
    `c = coax_bemt.Case.builtin(...)`, then `c.trim(...)`."""
    return _case(case).trim(ct=ct, z_over_d=z_over_d, climb_ratio=climb_ratio, sensitivities=sensitivities)


def sweep(case: CaseLike, sections: bool = False, climb_ratio: Optional[float] = None) -> SweepResult:
    """The case's sweeps over its Z/d list at each of its C_T, as a
    `SweepResult` (see `Case.sweep`)."""
    return _case(case).sweep(sections=sections, climb_ratio=climb_ratio)


def single(case: CaseLike, pitch_deg: Optional[float] = None, ct: Optional[float] = None,
           climb_ratio: Optional[float] = None) -> SingleResult:
    """The case's upper rotor alone (an isolated rotor), at the collective
    `pitch_deg` (degrees at 0.75 R) or trimmed to the thrust coefficient
    `ct`, exactly one of the two, as a `SingleResult` (see `Case.single`)."""
    return _case(case).single(pitch_deg=pitch_deg, ct=ct, climb_ratio=climb_ratio)


def write_report(case: CaseLike, out: Union[str, os.PathLike]) -> dict:
    """Writes the case's report folder, as `coax-bemt run CASE --out OUT`
    does: `coax_bemt.write_report("ramasamy", "coax-bemt-report")`. Returns
    {"files": [...], "failures": [...]} (see `Case.write_report`)."""
    return _case(case).write_report(out)


# Sensitivities and batches: coax_bemt.derivatives.
from .derivatives import BatchResult, design_parameters, trim_batch  # noqa: E402

__all__ += ["BatchResult", "design_parameters", "trim_batch"]
