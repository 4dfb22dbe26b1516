"""coax-bemt: blade element momentum theory for coaxial rotors in hover and
axial climb (the Rust library, through its native extension).

    import coax_bemt
    r = coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25)
    r["theta_upper_deg"], r["upper"]["cp"]          # scalars
    r["sections"]["lower"]["inflow"]                # a NumPy array
    coax_bemt.write_report("ramasamy", "coax-bemt-report")  # `coax-bemt run`'s folder

A case is a `Case` (from a TOML file, TOML text, a dict with the case file's
keys, or a built-in name), or any of those directly. Results are the CLI's
JSON as dicts, with the radial distributions as NumPy arrays.
"""

from __future__ import annotations

import json
import os
from typing import Any, Mapping, Optional, Union

import numpy as np

from . import _native

__all__ = [
    "Case",
    "CoaxBemtError",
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


def _call(fn, *args, **kwargs):
    try:
        return fn(*args, **kwargs)
    except ValueError as e:
        raise InputError(str(e)) from None
    except RuntimeError as e:
        raise ConvergenceError(str(e)) from None


class Case:
    """A validated case: the geometry, models, operating points and solver
    settings of a case file."""

    def __init__(self, text: str, fmt: str, base_dir: Optional[str] = None):
        self._text, self._format, self._base_dir = text, fmt, base_dir
        self._file = json.loads(_call(_native.check_case, text, fmt, base_dir))

    @classmethod
    def builtin(cls, name: str) -> "Case":
        """A built-in case ("ramasamy", "harrington-1", "harrington-2")."""
        return cls(name, "builtin")

    @classmethod
    def from_toml(cls, path: Union[str, os.PathLike]) -> "Case":
        """A case file; polar files are relative to its folder."""
        path = os.fspath(path)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        return cls(text, "toml", os.path.dirname(os.path.abspath(path)))

    @classmethod
    def from_toml_string(cls, text: str, base_dir: Optional[str] = None) -> "Case":
        """Case-file text; polar files are relative to `base_dir`."""
        return cls(text, "toml", base_dir)

    @classmethod
    def from_dict(cls, case: Mapping[str, Any], base_dir: Optional[str] = None) -> "Case":
        """A dict with the case file's tables and keys, e.g.
        {"rotor": {"blades": 3, ...}, "operating": {"ct": 0.014, "z_over_d": 0.25}}."""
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
        return self._file.get("name", "case")

    def trim(self, ct: Optional[float] = None, z_over_d: Optional[float] = None, sensitivities=None) -> dict:
        """One point, trimmed in the case's trim mode (defaults: the case's
        first C_T and Z/d). With `sensitivities` (parameter names, or
        "all"), also their exact derivatives (`coax_bemt.derivatives`)."""
        if sensitivities is not None:
            from .derivatives import trim_with_sensitivities

            names = None if isinstance(sensitivities, str) and sensitivities == "all" else sensitivities
            return trim_with_sensitivities(self, ct, z_over_d, names)
        out = _call(_native.trim, self._text, self._format, self._base_dir, ct, z_over_d)
        return _with_arrays(json.loads(out))

    def sweep(self, sections: bool = False) -> dict:
        """The case's Z/d list at each of its C_T: {"points": [...],
        "failures": [...]}."""
        out = _call(_native.sweep, self._text, self._format, self._base_dir, sections)
        return _with_arrays(json.loads(out))

    def single(self, pitch_deg: Optional[float] = None, ct: Optional[float] = None) -> dict:
        """The upper rotor alone at a collective (degrees) or trimmed to a
        thrust coefficient (exactly one of the two)."""
        out = _call(_native.single, self._text, self._format, self._base_dir, pitch_deg, ct)
        return _with_arrays(json.loads(out))

    def write_report(self, out: Union[str, os.PathLike]) -> dict:
        """Runs the case's sweeps and writes the report folder `coax-bemt run`
        writes to `out` (created if missing): sweep.csv, sweep.json and the
        SVG plots of the paper's figures, the same files byte for byte.
        Returns {"files": [names written], "failures": [points that could
        not be trimmed, left out of the report]}; raises OSError when a file
        cannot be written."""
        out = _call(_native.write_report, self._text, self._format, os.fspath(out), self._base_dir)
        return json.loads(out)

    def __repr__(self) -> str:
        return f"Case({self.name!r})"


CaseLike = Union[Case, Mapping[str, Any], str, os.PathLike]


def _case(case: CaseLike) -> Case:
    if isinstance(case, Case):
        return case
    if isinstance(case, Mapping):
        return Case.from_dict(case)
    text = os.fspath(case)
    if text in builtin_cases() and not os.path.exists(text):
        return Case.builtin(text)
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


def trim(case: CaseLike, ct: Optional[float] = None, z_over_d: Optional[float] = None, sensitivities=None) -> dict:
    """A trimmed point: `coax_bemt.trim("ramasamy", ct=0.014, z_over_d=0.25)`;
    with `sensitivities=["upper.twist_deg", ...]` (or "all") also their
    exact derivatives under "sensitivities" (see `coax_bemt.derivatives`)."""
    return _case(case).trim(ct=ct, z_over_d=z_over_d, sensitivities=sensitivities)


def sweep(case: CaseLike, sections: bool = False) -> dict:
    """The case's sweeps over its Z/d list at each of its C_T."""
    return _case(case).sweep(sections=sections)


def single(case: CaseLike, pitch_deg: Optional[float] = None, ct: Optional[float] = None) -> dict:
    """The case's upper rotor alone, at `pitch_deg` or trimmed to `ct`."""
    return _case(case).single(pitch_deg=pitch_deg, ct=ct)


def write_report(case: CaseLike, out: Union[str, os.PathLike]) -> dict:
    """Writes the case's report folder, as `coax-bemt run CASE --out OUT`
    does: `coax_bemt.write_report("ramasamy", "coax-bemt-report")`. Returns
    {"files": [...], "failures": [...]} (see `Case.write_report`)."""
    return _case(case).write_report(out)


# Sensitivities and batches (issue 17): coax_bemt.derivatives.
from .derivatives import BatchResult, design_parameters, trim_batch  # noqa: E402

__all__ += ["BatchResult", "design_parameters", "trim_batch"]
