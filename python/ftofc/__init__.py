"""ftofc: finite-time output-feedback controllers from Python.

Design and exactly check a controller, simulate it with the macro-generated code, sweep and tune,
with NumPy arrays out and plain Python values in. Everything is computed by ftofc's Rust crates
(the design library, the simulator, the tuner); this package converts values at the boundary.
See docs/PYTHON.md.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _ftofc
from ._ftofc import DesignError, DivergedError, SpecError

__all__ = [
    "Controller",
    "Design",
    "DesignError",
    "DivergedError",
    "Run",
    "SpecError",
    "check",
    "design",
    "simulate",
    "sweep",
    "tune",
]

__version__ = "0.1.0"

Spec = Union[str, "os.PathLike[str]", Dict[str, Any]]


def _spec(spec: Spec) -> Tuple[str, Any]:
    """(kind, value) of a spec: a path, TOML text or a dict with the TOML structure.

    A ``str`` holding a newline or ``=`` is TOML text; any other ``str`` (and any
    ``os.PathLike``) is a path.
    """
    if isinstance(spec, dict):
        return "dict", spec
    if isinstance(spec, os.PathLike):
        return "path", os.fspath(spec)
    if isinstance(spec, str):
        if "\n" in spec or "=" in spec:
            return "text", spec
        return "path", spec
    raise TypeError(
        f"spec must be a path, a TOML string or a dict, got {type(spec).__name__}"
    )


def _write_atomic(path: Union[str, "os.PathLike[str]"], text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file beside it, then rename."""
    dest = Path(path)
    fd, tmp = tempfile.mkstemp(dir=dest.parent if str(dest.parent) else ".", prefix=".ftofc-")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, dest)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


class Design:
    """A designed gain set: the design report of ``ftofc-design design``.

    Attributes: ``valid`` (every check passed), ``checks`` (list of dicts with ``name``,
    ``passed``, ``detail``, ``hint``), ``document`` (the JSON design document as a dict, digest
    included), ``L`` and ``a`` (NumPy arrays), ``p``.
    """

    def __init__(self, native: "_ftofc.NativeDesign"):
        self._native = native
        self._document: Optional[Dict[str, Any]] = None

    @classmethod
    def from_json(cls, path: Union[str, "os.PathLike[str]"]) -> "Design":
        """Read a design document (``design --out``), verified as ``check FILE.json`` does.

        The document is re-derived from its inputs, its certificates re-verified exactly and
        every field and the digest compared; a disagreement or a failing check raises
        ``DesignError``, unreadable or invalid inputs ``SpecError``.
        """
        return cls(_ftofc.design_from_json(os.fspath(path)))

    @property
    def valid(self) -> bool:
        return self._native.valid

    @property
    def p(self) -> int:
        return self._native.p

    @property
    def document(self) -> Dict[str, Any]:
        if self._document is None:
            self._document = json.loads(self._native.document_json())
        return json.loads(json.dumps(self._document))

    @property
    def checks(self) -> List[Dict[str, Any]]:
        return [
            {"name": c["name"], "passed": c["passed"], "detail": c["detail"], "hint": c.get("hint")}
            for c in self.document["checks"]
        ]

    @property
    def L(self) -> np.ndarray:
        return np.array(self._native.l(), dtype=np.float64)

    @property
    def a(self) -> np.ndarray:
        return np.array(self._native.a(), dtype=np.float64)

    def report(self) -> str:
        """The text report that ``ftofc-design design SPEC`` prints."""
        return self._native.report_text()

    def to_json(self, path: Union[str, "os.PathLike[str]", None] = None) -> str:
        """The JSON document (``design --json``); written atomically to ``path`` if given."""
        text = self._native.document_json() + "\n"
        if path is not None:
            _write_atomic(path, text)
        return text

    def _linear(self, which: int):
        try:
            import control  # noqa: F401  (optional dependency)
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError(
                "observer_ss() and loop_ss() need python-control: pip install control"
            ) from e
        ss = json.loads(self._native.linear_json())[which]
        return control.ss(
            np.array(ss["a"], dtype=float),
            np.array(ss["b"], dtype=float),
            np.array(ss["c"], dtype=float),
            np.array(ss["d"], dtype=float),
            inputs=ss["inputs"],
            outputs=ss["outputs"],
            states=ss["states"],
        )

    def observer_ss(self):
        """The observer with constant gains ``L`` (``t >= T_o``) as a ``control.StateSpace``.

        States ``xh1..``, inputs ``y`` and the normalised control ``u``, outputs the estimates:
        ``xh' = (A - L c^T) xh + L y + b u`` (docs/MATH.md section 4).
        """
        return self._linear(0)

    def loop_ss(self):
        """The closed loop's linear part as a ``control.StateSpace``.

        The integrator chain ``x1..xp`` (``xp' = u + Delta``), the constant-gain observer and
        the law with ``rho_c = 0`` and without the switching term ``theta sw(sigmah)`` and the
        limits; input ``Delta``, outputs ``y`` and the normalised ``u``. Its poles are the
        observer's, ``-k2`` and the surface polynomial's roots (docs/PYTHON.md).
        """
        return self._linear(1)

    def __repr__(self) -> str:
        verdict = "valid" if self.valid else "INVALID"
        return f"<ftofc.Design {self.document.get('name', '')!r} p={self.p} {verdict}>"


def design(spec: Spec, search: str = "default") -> Design:
    """Design ``spec`` (path, TOML string or dict) with every check: ``ftofc-design design``.

    ``search="sdp"`` searches every certificate by Clarabel SDP (``--search sdp``). A spec
    that cannot be read, parsed or validated raises ``SpecError``; a failing check does not
    raise (see ``Design.valid`` and ``Design.checks``).
    """
    kind, value = _spec(spec)
    return Design(_ftofc.design(kind, value, search))


def check(path_or_dir: Union[str, "os.PathLike[str]", Sequence[Any]], search: str = "default") -> List[Dict[str, Any]]:
    """``ftofc-design check PATHS``: one dict per spec (``*.toml``) or document (``*.json``).

    Each has ``path``, ``kind`` (``spec``/``document``), ``status`` (``ok``, ``INVALID``,
    ``ERROR``, the words the CLI prints), and ``name``, ``checks`` (their number), ``failed``
    (dicts ``name, passed, detail, hint``), ``warning`` (the noise-gain warning), for a
    document ``disagreement`` (``field, document, derived, message``), for ``ERROR`` ``error``
    (``field, message``). Folders expand as for the CLI.
    """
    if isinstance(path_or_dir, (str, os.PathLike)):
        paths = [os.fspath(path_or_dir)]
    else:
        paths = [os.fspath(p) for p in path_or_dir]
    return json.loads(_ftofc.check(paths, search))


class Run:
    """One closed-loop run of ``simulate``: NumPy arrays, one row per recorded sample.

    ``t``; ``y`` (the measurement the controller saw); ``u`` (the normalised control
    ``b0 * u_plant``, the CSV's ``u``); ``u_plant`` (the applied input, ``u`` divided by the
    plant's nominal gain as the harness divides it); ``x`` (plant state, ``samples x nx``);
    ``xh`` (estimates before the sample, ``samples x (p+1)``); ``e`` (estimation errors);
    ``columns`` (the CSV's column names) and ``data`` (all columns). ``summary`` is a dict of
    every number the CLI prints (module docs of docs/PYTHON.md).
    """

    def __init__(self, data: np.ndarray, columns: List[str], results: Dict[str, Any]):
        self.data = data
        self.columns = columns
        self.results = results
        p1 = results["p"] + 1
        nx = len(columns) - 3 - 2 * p1
        self.t = data[:, 0]
        self.y = data[:, 1]
        self.u = data[:, 2]
        self.x = data[:, 3 : 3 + nx]
        self.xh = data[:, 3 + nx : 3 + nx + p1]
        self.e = data[:, 3 + nx + p1 :]
        self.u_plant = self.u / results["b_plant"]
        self.summary = _run_summary(results)

    def __repr__(self) -> str:
        s = self.summary
        return f"<ftofc.Run {len(self.t)} rows J_x={s['J_x']:.6e} J_u={s['J_u']:.6e} J_e={s['J_e']:.6e}>"


def _run_summary(r: Dict[str, Any]) -> Dict[str, Any]:
    """Every number the CLI's ``simulate`` prints, by name (None where it prints n/a)."""
    m, s, b = r["metrics"], r["summary"], r["band"]
    out: Dict[str, Any] = {
        "J_x": m["j_x"],
        "J_u": m["j_u"],
        "J_e": m["j_e"],
        "sum_x": m["sum_x"],
        "sum_u": m["sum_u"],
        "sum_e": m["sum_e"],
        "convergence_time": m["convergence_time"],
        "tol": m["tol"],
        "peak_u": m["peak_u"],
        "samples": m["samples"],
        "settling_time": s["settling_time"],
        "settling_band": 0.02 * abs(s["y0"]),
        "overshoot_percent": s["overshoot_percent"],
        "y0": s["y0"],
        "final_error": s["final_error"],
        "final_mean": s["final_mean"],
        "final_from": s["final_from"],
        "peak_u_plant": s["peak_u_plant"],
        "saturated_percent": 100.0 * s["saturated"],
        "band_sigma": b["sigma"],
        "band_sigma_bound": b["sigma_bound"],
        "band_sigmah": b["sigmah"],
        "band_sigmah_bound": b["sigmah_bound"],
        "phi": b["phi"],
        "dt": r["dt"],
        "t_final": r["t_final"],
    }
    if r.get("f32") is not None:
        out["f32_deviation"] = r["f32"]["deviation"]
        out["f32_deviation_bound"] = r["f32"]["bound"]
        out["f32_samples"] = r["f32"]["samples"]
    return out


def simulate(
    spec: Spec,
    every: int = 1,
    float: str = "f64",
    tol: float = 0.05,
    allow_invalid: bool = False,
) -> Run:
    """``ftofc-design simulate SPEC --csv F --every N``: the spec's ``[plant]`` in closed loop
    with the macro-generated observer/controller.

    ``float="f32"`` also runs the ``float = f32`` generated observer beside the loop
    (``--float f32``: ``summary["f32_deviation"]`` and its bound). A design that fails a check
    raises ``DesignError`` unless ``allow_invalid``; a diverged run raises ``DivergedError``.
    """
    kind, value = _spec(spec)
    raw, columns, results = _ftofc.simulate(kind, value, every, float, tol, allow_invalid)
    results = json.loads(results)
    data = np.frombuffer(raw, dtype=np.float64).reshape(-1, len(columns)).copy()
    return Run(data, columns, results)


def _column(values: List[Any], dtype) -> np.ndarray:
    """A NumPy column: floats with NaN for missing values, integer columns as uint64 (object
    with None when some are missing), booleans as bool."""
    if dtype is float:
        return np.array([np.nan if v is None else v for v in values], dtype=np.float64)
    if dtype is bool:
        return np.array(values, dtype=bool)
    if any(v is None for v in values):
        return np.array(values, dtype=object)
    return np.array(values, dtype=np.uint64)


_METRIC_COLUMNS = [
    ("J_x", "j_x"),
    ("J_u", "j_u"),
    ("J_e", "j_e"),
    ("sum_x", "sum_x"),
    ("sum_u", "sum_u"),
    ("sum_e", "sum_e"),
    ("peak_u", "peak_u"),
    ("convergence_time", "convergence_time"),
]


def sweep(
    spec: Spec,
    runs: int,
    seed: int = 0,
    threads: Optional[int] = None,
    allow_invalid: bool = False,
) -> Dict[str, Any]:
    """``ftofc-design sweep SPEC --runs N --seed S``: Monte Carlo runs from the ``[sweep]`` table.

    Returns a dict of NumPy columns named as the CSV's (``run``, ``x0_1..``, ``uncertainty``,
    ``noise_seed``, with ``dt_jitter`` ``h_min``/``h_max``, ``diverged``, ``J_x`` ...
    ``convergence_time``; NaN where the CSV is empty) plus ``summary`` (``runs``,
    ``diverged``, ``periods``, ``indices``: for each index its ``min, p5, p50, p95, max``),
    ``summary_text`` (what the CLI prints) and ``varied``. Diverged runs do not raise: they are
    the result (``diverged`` column).
    """
    kind, value = _spec(spec)
    r = json.loads(_ftofc.sweep(kind, value, runs, seed, threads, allow_invalid))
    rows = r["runs"]
    out: Dict[str, Any] = {"run": _column([x["run"] for x in rows], int)}
    for i in range(r["nx"]):
        out[f"x0_{i + 1}"] = _column([x["x0"][i] for x in rows], float)
    out["uncertainty"] = _column([x["uncertainty"] for x in rows], float)
    out["noise_seed"] = _column([x["noise_seed"] for x in rows], int)
    if r["jittered"]:
        out["h_min"] = _column([x["h_min"] for x in rows], float)
        out["h_max"] = _column([x["h_max"] for x in rows], float)
    out["diverged"] = _column([x["metrics"] is None for x in rows], bool)
    for name, key in _METRIC_COLUMNS:
        out[name] = _column([None if x["metrics"] is None else x["metrics"][key] for x in rows], float)
    summary = r["summary"]
    summary["indices"] = {
        row["name"]: {
            "percentiles": row["percentiles"],
            "missing": row["missing"],
            **(
                dict(zip(["min", "p5", "p50", "p95", "max"], row["percentiles"]))
                if row["percentiles"] is not None
                else {}
            ),
        }
        for row in summary["indices"]
    }
    out["summary"] = summary
    out["summary_text"] = r["summary_text"]
    out["varied"] = r["varied"]
    return out


def tune(
    spec: Spec, budget: int, seed: int = 0, threads: Optional[int] = None
) -> Tuple[Dict[str, Any], Dict[str, np.ndarray]]:
    """``ftofc-design tune SPEC --budget N --seed S``: search the ``[tune]`` table's values.

    Returns ``(best_spec, table)``: the winning spec as a dict (the input with the winning
    values written in; pass it to ``design`` or ``simulate`` to reproduce the indices) and
    every candidate as NumPy columns (``candidate``, one column per varied variable,
    ``accepted``, ``J_x``, ``J_u``, ``J_e``, ``objective``, ``rejected_by``, ``pareto``), as
    ``--csv`` writes them. No candidate passing raises ``DesignError``.
    """
    kind, value = _spec(spec)
    r = json.loads(_ftofc.tune(kind, value, budget, seed, threads))
    cands = r["candidates"]
    front = set(r["front"])
    table: Dict[str, np.ndarray] = {"candidate": _column([c["candidate"] for c in cands], int)}
    for i, name in enumerate(r["vars"]):
        table[name] = _column([c["values"][i] for c in cands], float)
    table["accepted"] = _column([c["accepted"] for c in cands], bool)
    for name in ["J_x", "J_u", "J_e", "objective"]:
        table[name] = _column([c.get(name) for c in cands], float)
    table["rejected_by"] = np.array([c["rejected_by"] for c in cands], dtype=object)
    table["pareto"] = _column([c["candidate"] in front for c in cands], bool)
    return r["best_spec"], table


class Controller:
    """The macro-generated observer/controller of a valid ``Design``, stepped from Python.

    The same arithmetic as ``#[ftofc(p = N)]`` (``float="f32"``: ``#[ftofc(p = N, float =
    f32)]``, inputs rounded to ``f32``, results widened exactly): each method is the
    generated method of the same name. A design that fails a check raises ``DesignError``
    (the runtime's ``Design::from_json``) unless ``allow_invalid``.
    """

    def __init__(self, design: Design, float: str = "f64", allow_invalid: bool = False):
        if not isinstance(design, Design):
            raise TypeError(f"design must be an ftofc.Design, got {type(design).__name__}")
        self._native = _ftofc.NativeController(design._native, float, allow_invalid)
        self.float = float

    @property
    def p(self) -> int:
        return self._native.p

    def step(self, y: float) -> float:
        """Control for sample ``y``, then the observer advances by ``dt``."""
        return self._native.step(y)

    def step_tracking(self, y: float, r: float) -> float:
        """``step`` tracking the setpoint ``r`` (observer and law on ``y - r``)."""
        return self._native.step_tracking(y, r)

    def step_trajectory(self, y: float, r_derivs: Sequence[float]) -> float:
        """``step`` along the trajectory ``[r, r', ..., r^(p)]`` (``p + 1`` values)."""
        return self._native.step_trajectory(y, [float(v) for v in r_derivs])

    def step_with_period(self, y: float, dt: float) -> float:
        """``step`` for a measured period ``dt`` (clamped to ``dt_range``)."""
        return self._native.step_with_period(y, dt)

    def reset(self) -> None:
        """Back to time 0 with zero estimates."""
        self._native.reset()

    def reset_to(self, y: float) -> None:
        """Bumpless start: ``xih_1 = y``, the rest zero, time 0."""
        self._native.reset_to(y)

    def estimates(self) -> np.ndarray:
        """``[xih_1, ..., xih_{p+1}]``."""
        return np.array(self._native.estimates(), dtype=np.float64)

    def time(self) -> float:
        """The controller's time (s)."""
        return self._native.time()

