"""doublet from Python: the Doublet Point Method's unsteady loads, their rational-function
fit, the aeroelastic state space, time runs and flutter, on scenario files (TOML).

    import doublet
    case = doublet.load("scenarios/bact_section_gust.toml")
    case2 = case.with_values({"flight.airspeed": 120.0, "gust.gradient": 40.0})
    ss = case.state_space()          # .A .B .C .D, .states .inputs .outputs, .units
    sys = ss.to_control()            # python-control, with the signal names
    res = case.run()                 # {"time", "inputs", "outputs", "warnings"}

Every result is what the command line gives for the same file (``doublet aero/fit/export/
run/flutter``), with numbers as numpy arrays. Units are the scenario's (``[reference] units``,
SI by default); signs and non-dimensionalisation are those of the command-line outputs
(README, "Conventions"). Long calls release the GIL (other Python threads run meanwhile) and
stop at Ctrl-C with KeyboardInterrupt.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Mapping, Optional, Union

import numpy as np

from . import _doublet
from ._doublet import ComputationError, ScenarioError

__all__ = [
    "load",
    "Case",
    "StateSpace",
    "ScenarioError",
    "ComputationError",
    "__version__",
]
__version__: str = _doublet.__version__

PathLike = Union[str, "os.PathLike[str]"]


def load(path: PathLike) -> "Case":
    """Reads and validates the scenario file ``path`` (TOML).

    Raises ScenarioError (a ValueError) with the command line's message, which names the
    file, the key and what is allowed, when the file cannot be read or is not a valid
    scenario.
    """
    return Case(_doublet.load(os.fspath(path)))


def _arrays(value: Any) -> Any:
    """JSON content with its number lists (of any depth, rectangular) as float arrays."""
    if isinstance(value, dict):
        return {k: _arrays(v) for k, v in value.items()}
    if isinstance(value, list):
        if value and all(_numeric(v) for v in value):
            try:
                return np.asarray(value, dtype=float)
            except ValueError:  # ragged
                pass
        return [_arrays(v) for v in value]
    return value


def _numeric(value: Any) -> bool:
    if isinstance(value, bool):
        return False
    if isinstance(value, (int, float)):
        return True
    return isinstance(value, list) and bool(value) and all(_numeric(v) for v in value)


def _complex(pair: List[float]) -> complex:
    return complex(pair[0], pair[1])


class Case:
    """A validated scenario: what ``doublet.load`` returns. Immutable; ``with_values`` makes
    a changed copy."""

    def __init__(self, native: "_doublet.Case") -> None:
        self._native = native

    @property
    def name(self) -> str:
        """The scenario's name (its folder under logs/)."""
        return self._native.name

    @property
    def file(self) -> str:
        """The scenario file it was read from."""
        return os.fspath(self._native.file)

    @property
    def text(self) -> str:
        """The scenario text (after ``with_values``: with the values set)."""
        return self._native.text

    def with_values(self, values: Mapping[str, float]) -> "Case":
        """The case with sweep parameters set, e.g. ``{"flight.airspeed": 120.0,
        "gust.gradient": 40.0}``: the parameters a ``[sweep]`` may vary, each value checked
        as there. Raises ScenarioError naming the parameter and what is allowed."""
        pairs = [(str(k), float(v)) for k, v in values.items()]
        return Case(self._native.with_values(pairs))

    def aero(self) -> Dict[str, Any]:
        """``doublet aero``: the DPM loads at the scenario's reduced frequencies.

        Returns ``{"k": array, "modes": {mode: {"CL": complex array, "CM": complex array,
        "CH": {surface: complex array}}}, "report": the --json object}``; arrays over k.
        """
        report = json.loads(self._native.aero_json())
        results = report["results"]
        modes: Dict[str, Dict[str, Any]] = {}
        for name in results[0]["modes"] if results else []:
            per_k = [r["modes"][name] for r in results]
            modes[name] = {
                "CL": np.array([_complex(m["CL"]) for m in per_k]),
                "CM": np.array([_complex(m["CM"]) for m in per_k]),
                "CH": {
                    s: np.array([_complex(m["CH"][s]) for m in per_k]) for s in per_k[0]["CH"]
                },
            }
        return {"k": np.array([r["k"] for r in results], dtype=float), "modes": modes, "report": report}

    def fit(self) -> Dict[str, Any]:
        """``doublet fit --json``: the rational-function fit (Roger or minimum state), its
        terms, lags and errors, with number lists as arrays."""
        return _arrays(json.loads(self._native.fit_json()))

    def state_space(self) -> "StateSpace":
        """The aeroelastic state space x' = A x + B u, y = C x + D u: ``doublet export
        --format json`` (model.json) of this case."""
        return StateSpace(json.loads(self._native.state_space_json()))

    def run(self, out: Optional[PathLike] = None) -> Dict[str, Any]:
        """``doublet run``: the time simulation. Returns ``{"time": array, "inputs": {name:
        array}, "outputs": {name: array}, "warnings": [str]}`` (timeseries.csv's columns).
        Files (model.json, timeseries.csv, summary.json, MCAP, plots) are written only with
        ``out``, a folder. Ctrl-C stops the run (KeyboardInterrupt)."""
        time, input_names, inputs, output_names, outputs, warnings = self._native.run(
            None if out is None else os.fspath(out)
        )
        return {
            "time": np.asarray(time, dtype=float),
            "inputs": {n: np.asarray(v, dtype=float) for n, v in zip(input_names, inputs)},
            "outputs": {n: np.asarray(v, dtype=float) for n, v in zip(output_names, outputs)},
            "warnings": list(warnings),
        }

    def flutter(self) -> Dict[str, Any]:
        """``doublet flutter --json``: flutter and divergence speeds (p-k and state-space
        eigenvalues), with number lists as arrays."""
        return _arrays(json.loads(self._native.flutter_json()))

    def __repr__(self) -> str:
        return f"doublet.Case({self.name!r}, file={self.file!r})"


class StateSpace:
    """The continuous state space of model.json: ``A``, ``B``, ``C``, ``D`` (arrays),
    ``states``, ``inputs``, ``outputs`` (names), ``units`` (name -> unit), and the whole
    model.json object as ``model``."""

    def __init__(self, model: Dict[str, Any]) -> None:
        self.model = model
        n, m, p = len(model["states"]), len(model["inputs"]), len(model["outputs"])
        self.A = np.asarray(model["A"], dtype=float).reshape(n, n)
        self.B = np.asarray(model["B"], dtype=float).reshape(n, m)
        self.C = np.asarray(model["C"], dtype=float).reshape(p, n)
        self.D = np.asarray(model["D"], dtype=float).reshape(p, m)
        self.states: List[str] = list(model["states"])
        self.inputs: List[str] = list(model["inputs"])
        self.outputs: List[str] = list(model["outputs"])
        self.units: Dict[str, str] = dict(model["units"])
        self.time_step: Optional[float] = model.get("time_step")

    @staticmethod
    def control_name(name: str) -> str:
        """A signal's name in python-control, which does not allow '.': each '.' becomes '_'
        (``gust.w`` -> ``gust_w``, ``hinge_moment.flap`` -> ``hinge_moment_flap``)."""
        return name.replace(".", "_")

    def to_control(self) -> Any:
        """A python-control ``StateSpace`` with the state, input and output names (each '.'
        as '_', see ``control_name``). Raises ImportError naming the package when
        python-control is not installed."""
        try:
            import control
        except ImportError as e:
            raise ImportError(
                "StateSpace.to_control() needs python-control: pip install control"
            ) from e
        labels = {}
        for kind, names in (("states", self.states), ("inputs", self.inputs), ("outputs", self.outputs)):
            mapped = [self.control_name(n) for n in names]
            if len(set(mapped)) != len(mapped):
                raise ValueError(f"two {kind} share a python-control name after '.' -> '_': {names}")
            labels[kind] = mapped
        return control.ss(self.A, self.B, self.C, self.D, **labels)

    def __repr__(self) -> str:
        return (
            f"doublet.StateSpace({len(self.states)} states, {len(self.inputs)} inputs, "
            f"{len(self.outputs)} outputs)"
        )
