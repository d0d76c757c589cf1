"""The result of a closed-loop run: arrays over time, metrics, files (docs/design.md, section 8)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field, fields, is_dataclass
from pathlib import Path

import numpy as np

from ..errors import ResultFileError
from ..robot import TASKS, Coordinate, Drive
from ..robot.interface import effort_unit_of
from ..robot.units import canonical_document, effort_document, effort_key
from .metrics import _nothing_to_meet, run_metrics


@dataclass
class Result:
    """One closed-loop run, arrays with time as the first axis (SI units).

    ``t`` (N,), ``pose``/``velocity`` (N, 3) of the plant, ``reference`` (N, 3) the desired pose,
    ``error`` = pose - reference, ``u`` (N, n) the applied torques, ``u_min_norm`` (N, n) the
    unconstrained torque of the same step (minimum norm for IDC/SMC, eq. (25) for GPC), ``y2``
    (N, r), ``feasible`` (N,), ``violation`` (N,) N m, ``drive_velocity`` (N, n) rad/s, ``step_time``
    (N,) s, the controller's compute time; ``plant_log`` per-step arrays recorded by the plant;
    ``partial`` is True when the run stopped early (``message`` says why); ``rl`` and ``info``
    describe the run;
    ``plant_metrics`` the plant's own figures of the run (:meth:`Plant.metrics`); ``task`` the
    robot's task coordinates (the m columns of ``pose``; default x, y, psi) and ``drives`` its
    drives (None: n revolute drives).
    """

    t: np.ndarray
    pose: np.ndarray
    velocity: np.ndarray
    reference: np.ndarray
    u: np.ndarray
    u_min_norm: np.ndarray
    y2: np.ndarray
    feasible: np.ndarray
    violation: np.ndarray
    drive_velocity: np.ndarray
    step_time: np.ndarray
    rl: np.ndarray
    period: float
    plant_log: dict = field(default_factory=dict)
    partial: bool = False
    message: str = ""
    info: dict = field(default_factory=dict)
    plant_metrics: dict = field(default_factory=dict)
    task: tuple[Coordinate, ...] = TASKS["planar"]
    drives: tuple[Drive, ...] | None = None

    @property
    def error(self) -> np.ndarray:
        """Tracking error pose - reference, (N, m), m and rad."""
        return self.pose - self.reference

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        info = self.info
        label = " ".join(str(info[k]).upper() if k == "controller" else str(info[k])
                         for k in ("controller", "antibacklash") if info.get(k) is not None)
        n = self.u.shape[1] if self.u.ndim == 2 else 0
        parts = [label or "run", f"{n}-drive robot", f"plant {info.get('plant', '?')}",
                 f"{len(self)} steps", f"{len(self) * self.period:.6g} s"]
        if len(self):
            e = np.hypot(self.error[:, 0], self.error[:, 1]) * 1e3
            parts += [f"max |e_xy| {np.nanmax(e):.3g} mm",
                      f"peak |u| {np.abs(self.u).max():.3g} N m",
                      "infeasible " + ("-" if _nothing_to_meet(info) else
                                       str(int(np.count_nonzero(~self.feasible.astype(bool)))))]
        if self.partial:
            parts.append(f"PARTIAL: {self.message}")
        return f"Result({', '.join(parts)})"

    def __eq__(self, other) -> bool:
        """The same data: every array (``numpy.array_equal``, NaN equal to NaN), the period,
        the plant log and metrics, the description and the partial mark. The compute time
        (``step_time``, ``step_time_us_median``) is the machine's, not the run's, and is not
        compared, so two runs of one scenario are equal."""
        if not isinstance(other, Result):
            return NotImplemented
        return all(same_data(getattr(self, k), getattr(other, k))
                   for k in (*ARRAYS, "period", "plant_log", "partial", "message", "info",
                             "plant_metrics") if k not in NOT_COMPARED)

    __hash__ = None  # type: ignore[assignment]  # mutable, compared by value

    def metrics(self) -> dict:
        """The figures of merit of the run.

        Returns
        -------
        dict
            The keys of :data:`~.metrics.METRICS` (and of :data:`~.metrics.PLANT_METRICS` for the
            backlash plant), plain Python types.
        """
        out = run_metrics(self)
        out.update(self.plant_metrics)
        return out

    # ------------------------------------------------------------------ tables and files
    def columns(self) -> list[tuple[str, np.ndarray, str]]:
        """The time series as columns ``(name, values (N,), unit)``, drives numbered from 1 as in
        the figures (``u1_Nm`` is the torque of drive 1); the unit is also the name's suffix.

        Returns
        -------
        list of (str, numpy.ndarray, str)
            Time ``t_s``; the pose ``x_m, y_m, psi_rad``, its velocity, the reference and the
            error; per drive the torque ``u{i}_Nm``, the unconstrained torque
            ``u_min_norm{i}_Nm`` and the drive velocity ``phi_dot{i}_rad_s``; the null-space
            coordinates ``y2_{j}_Nm``; ``feasible`` (1/0), ``violation_Nm``, ``step_time_us``.
            A prismatic drive's efforts are in N and named so (``u1_N``, ``y2_1_N`` when every
            drive is prismatic: :func:`~antibacklash.robot.units.effort_key`), its velocity
            ``phi_dot{i}_m_s``.
        """
        cols: list[tuple[str, np.ndarray, str]] = [("t_s", self.t, "s")]
        units = tuple(c.unit for c in self.task)
        for prefix, arr, suffix in (("", self.pose, ""), ("dot", self.velocity, "_s"),
                                    ("ref", self.reference, ""), ("err", self.error, "")):
            for j, (axis, unit) in enumerate(zip((c.name for c in self.task), units)):
                name = {"": axis, "dot": f"{axis}_dot", "ref": f"{axis}_ref",
                        "err": f"err_{axis}"}[prefix]
                cols.append((f"{name}_{unit}{suffix}", arr[:, j],
                             (unit + suffix).replace("_", "/")))
        n = self.u.shape[1]
        kinds = ["revolute"] * n if self.drives is None else [d.kind for d in self.drives]
        eff = [effort_unit_of([k]) for k in kinds]  # each drive's own: N m or N
        vel = ["rad_s" if k == "revolute" else "m_s" for k in kinds]
        unit = effort_unit_of(kinds)  # the null space and the violation mix every drive's
        cols += [(effort_key(f"u{i + 1}_Nm", eff[i]), self.u[:, i], eff[i]) for i in range(n)]
        cols += [(effort_key(f"u_min_norm{i + 1}_Nm", eff[i]), self.u_min_norm[:, i], eff[i])
                 for i in range(n)]
        cols += [(f"phi_dot{i + 1}_{vel[i]}", self.drive_velocity[:, i], vel[i].replace("_", "/"))
                 for i in range(n)]
        cols += [(effort_key(f"y2_{j + 1}_Nm", unit), self.y2[:, j], unit)
                 for j in range(self.y2.shape[1])]
        cols += [("feasible", self.feasible.astype(float), ""),
                 (effort_key("violation_Nm", unit), self.violation, unit),
                 ("step_time_us", self.step_time * 1e6, "us")]
        return cols

    def to_dataframe(self):
        """The time series as a :class:`pandas.DataFrame`, one row per control period.

        Needs pandas (``pip install 'antibacklash[dataframe]'``).

        Returns
        -------
        pandas.DataFrame
            The columns of :meth:`columns` (the names carry the units, drives from 1);
            ``df.attrs["units"]`` maps each column to its unit, ``df.attrs["metrics"]`` holds
            :meth:`metrics` and ``df.attrs["info"]`` the run's description.

        Raises
        ------
        ImportError
            When pandas is not installed (the message says how to install it).
        """
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("Result.to_dataframe needs pandas: pip install "
                              "'antibacklash[dataframe]' (or pip install pandas)") from None
        cols = self.columns()
        df = pd.DataFrame({name: np.asarray(v) for name, v, _ in cols})
        df["feasible"] = df["feasible"].astype(bool)
        df.attrs["units"] = {name: unit for name, _, unit in cols}
        df.attrs["metrics"] = jsonable(self.metrics())
        df.attrs["info"] = jsonable(self.info)
        return df

    def save(self, directory, *, robot=None) -> Path:
        """Write the run into ``directory``: ``result.npz`` (every array), ``result.csv`` (the
        columns of :meth:`columns`, one row per sample) and ``result.json`` (metrics,
        description, ``partial`` flag, provenance).

        Parameters
        ----------
        directory : path-like
            Made if missing.
        robot : Robot, optional
            The robot that ran; its parameters go to ``result.json`` (``robot``), so the run can be
            drawn later (``antibacklash animate --result``).

        Returns
        -------
        pathlib.Path
            ``directory``; :meth:`load` reads it back.
        """
        from ..provenance import provenance

        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        arrays = {k: getattr(self, k) for k in ARRAYS}
        arrays.update({f"plant_{k}": v for k, v in self.plant_log.items()})
        np.savez_compressed(d / "result.npz", **arrays, period=self.period, partial=self.partial)
        cols = self.columns()
        table = np.column_stack([v for _, v, _ in cols]) if len(self) else np.zeros((0, len(cols)))
        header = ",".join(name for name, _, _ in cols)
        if self.partial:
            header = f"# PARTIAL RESULT: {self.message}\n" + header
        np.savetxt(d / "result.csv", table, delimiter=",", header=header, comments="", fmt="%.10g")
        meta = {"partial": self.partial, "message": self.message, "info": self.info,
                "metrics": self.metrics(), "plant_metrics": self.plant_metrics,
                "provenance": provenance()}
        if self.task != TASKS["planar"]:
            meta["task"] = [[c.name, c.kind] for c in self.task]
        if self.drives is not None and any(d.kind != "revolute" for d in self.drives):
            meta["drives"] = [[d.name, d.kind] for d in self.drives]
        if robot is not None:
            meta["robot"] = robot.to_dict() if hasattr(robot, "to_dict") else robot.describe()
        unit = effort_unit_of(x.kind for x in self.drives or ())
        (d / "result.json").write_text(json.dumps(effort_document(jsonable(meta), unit), indent=2))
        return d

    @classmethod
    def load(cls, path) -> Result:
        """Read a run written by :meth:`save`.

        Parameters
        ----------
        path : path-like
            The folder :meth:`save` wrote, or its ``result.npz``.

        Returns
        -------
        Result
            The same arrays, description and metrics (``load(save(r)).metrics() ==
            r.metrics()``).

        Raises
        ------
        ResultFileError
            When the folder holds no readable ``result.npz`` (the message names the file).
        """
        p = Path(path)
        npz = p if p.suffix == ".npz" else p / "result.npz"
        try:
            with np.load(npz, allow_pickle=False) as data:
                arrays = {k: data[k] for k in data.files}
        except (OSError, ValueError, EOFError) as exc:
            raise ResultFileError(f"{npz}: not a readable result file ({exc})") from None
        missing = [k for k in ARRAYS if k not in arrays]
        if missing:
            raise ResultFileError(f"{npz}: not a result file (missing {', '.join(missing)})")
        meta: dict = {}
        js = npz.with_name("result.json")
        if js.exists():
            try:
                meta = json.loads(js.read_text())
            except ValueError as exc:
                raise ResultFileError(f"{js}: not a readable JSON file ({exc})") from None
            if isinstance(meta, dict):  # its keys as written in the drives' unit: canonical
                meta = canonical_document(meta)[0]
        t = arrays["t"]
        if "period" in arrays:
            period = float(arrays["period"])
        else:  # written before the period was stored
            period = float(t[1] - t[0]) if len(t) > 1 else float("nan")
        plant_log = {k[len("plant_"):]: v for k, v in arrays.items() if k.startswith("plant_")}
        extra: dict = {}
        if meta.get("task"):
            extra["task"] = tuple(Coordinate(name, kind) for name, kind in meta["task"])
        if meta.get("drives"):
            extra["drives"] = tuple(Drive(name, kind) for name, kind in meta["drives"])
        return cls(**{k: arrays[k] for k in ARRAYS}, **extra, period=period, plant_log=plant_log,
                   partial=bool(arrays.get("partial", meta.get("partial", False))),
                   message=str(meta.get("message", "")), info=dict(meta.get("info") or {}),
                   plant_metrics=dict(meta.get("plant_metrics") or {}))

    def plot(self, kind: str = "torques", ax=None, *, path=None, **options):
        """Draw the run on one axes: ``kind`` = ``"torques"`` (every drive's torque, the
        requirement's bounds dashed), ``"tracking"`` (|e_xy| in mm) or ``"orientation"``
        (e_psi in mrad).

        Parameters
        ----------
        kind : str
            One of :data:`~.plot.KINDS`.
        ax : matplotlib.axes.Axes, optional
            Draw into this axes (a notebook's own); default a new figure (no pyplot state).
        path : path-like, optional
            Also save the figure there (any format Matplotlib writes).
        **options
            Passed to the drawing function (:mod:`antibacklash.simulation.plot`).

        Returns
        -------
        matplotlib.figure.Figure
            The figure of ``ax``.
        """
        from .plot import plot

        return plot(self, kind, ax, path=path, **options)


#: The arrays of a :class:`Result` (``result.npz`` keys, besides ``plant_*``, ``period``).
ARRAYS = ("t", "pose", "velocity", "reference", "u", "u_min_norm", "y2", "feasible", "violation",
          "drive_velocity", "step_time", "rl")


#: What ``same_data`` leaves out: the compute and wall times of a run (the machine's, not the
#: run's) and the provenance (versions, date, command).
NOT_COMPARED = frozenset({"step_time", "step_time_us_median", "solve_us_median", "wall_s",
                          "cpu_s", "provenance"})


def same_data(a, b) -> bool:
    """Whether two values hold the same data: arrays by ``numpy.array_equal`` (shape and
    values, NaN equal to NaN), mappings by key (leaving out ``NOT_COMPARED``), sequences
    item by item, objects with ``to_dict`` (robots, scenarios, paths) by it, dataclasses field
    by field, anything else by ``==``.

    Parameters
    ----------
    a, b : object
        Results, studies, arrays, nested dicts and lists.

    Returns
    -------
    bool
    """
    if a is b:
        return True
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        x, y = np.asarray(a), np.asarray(b)
        if x.shape != y.shape:
            return False
        nan = x.dtype.kind in "fc" and y.dtype.kind in "fc"
        try:
            return bool(np.array_equal(x, y, equal_nan=nan))
        except TypeError:
            return False
    if isinstance(a, dict) and isinstance(b, dict):
        keys = set(a) - NOT_COMPARED
        return keys == set(b) - NOT_COMPARED and all(same_data(a[k], b[k]) for k in keys)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return (type(a) is type(b) and len(a) == len(b)
                and all(same_data(x, y) for x, y in zip(a, b)))
    number = (int, float, np.integer, np.floating)
    if isinstance(a, number) and isinstance(b, number):
        if isinstance(a, (bool, np.bool_)) != isinstance(b, (bool, np.bool_)):
            return False
        return bool(a == b or (np.isnan(a) and np.isnan(b)))
    if isinstance(a, Result) or isinstance(b, Result):
        return isinstance(a, Result) and isinstance(b, Result) and a == b
    if type(a) is not type(b):
        return False
    if callable(getattr(a, "to_dict", None)):
        return same_data(a.to_dict(), b.to_dict())
    if is_dataclass(a) and not isinstance(a, type):
        return all(same_data(getattr(a, f.name), getattr(b, f.name)) for f in fields(a))
    return bool(a == b)


def jsonable(obj):
    """Convert NumPy scalars/arrays inside nested dicts/lists into plain Python types.

    Parameters
    ----------
    obj : object
        Nested dicts, lists and tuples of NumPy and Python values.

    Returns
    -------
    object
        The same structure with plain ``dict``, ``list``, ``int``, ``float`` (non-finite floats
        as None), ``bool`` and ``str``: ready for :func:`json.dumps`.
    """
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj
