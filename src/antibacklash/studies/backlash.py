"""The backlash the paper removes: IDC, SMC and GPC on the gear-backlash plant, over the play.

``antibacklash backlash`` runs, at each play, every controller without and with antibacklash on
:class:`~antibacklash.backlash.BacklashPlant` and writes ``summary.json`` (the experiment's run
fields plus ``play_arcmin``, ``contact_loss_fraction`` and ``gap_crossings``), ``summary.md`` and
figures: tracking errors per controller, gear deflection against time with the play band and the
crossings, and the maximum tracking error against the play.

Study settings (:data:`STUDY_RUNS`), beyond the rigid-plant experiment, for two reasons measured
on this plant (stiffness 2e4 N m/rad, 0.01 kg m^2 motor: a 225 Hz motor-gear mode, 0.1 of
critical damping):

* A commanded torque that steps toward zero makes the compliant gear overshoot onto the other
  flank, even when the command keeps its sign. The antibacklash runs therefore also limit how fast
  a drive may unload toward its bound (``unload_rate`` = margin per control period,
  1000 N m/s for 1 N m at 1 ms), raising the other drives through the null space instead; the
  static requirement of the paper is run as well (``unload_rate`` absent) for comparison.
* Each run starts with 0.1 s of closed-loop rest at the start pose (``settle``, unless the
  scenario sets it): the gears start
  centred in their play and take it up under the controllers' load before the motion, as on a
  real machine; otherwise the first milliseconds, where every gear crosses half its play, would
  dominate the maximum tracking error.
* The rigid-plant tunings of SMC (one-step perturbation estimate, P = 200/s) and GPC
  (lam = 3e-12) excite that mode and diverge within tens of milliseconds; the study uses SMC with
  P = 100/s and a 50 ms filter on the perturbation estimate, and GPC with lam = 1e-10.
"""

from __future__ import annotations

import json
import sys
import time
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

from .analysis import figures
from .analysis.metrics import jsonable
from .backlash import ARCMIN, DEFAULT_PLAY_ARCMIN

DEFAULT_PLAYS = (1.0, 5.0, 10.0, 20.0)
SETTLE = 0.1  # s of closed-loop rest before the path starts: the gears take up their play
UNLOAD_RATE = 1000.0  # N m/s: 1 N m margin per 1 ms period
_SMC = {"p": 100.0, "psi_filter": 0.05}
_GPC = {"lam": 1e-10}

#: The study's runs (controller specifications as in scenario files).
STUDY_RUNS = (
    {"type": "idc", "antibacklash": "none"},
    {"type": "idc", "antibacklash": "optimal", "unload_rate": UNLOAD_RATE},
    {"type": "idc", "antibacklash": "optimal"},
    {"type": "smc", "antibacklash": "none", **_SMC},
    {"type": "smc", "antibacklash": "optimal", "unload_rate": UNLOAD_RATE, **_SMC},
    {"type": "smc", "antibacklash": "optimal", **_SMC},
    {"type": "gpc", "antibacklash": "none", **_GPC},
    {"type": "gpc", "antibacklash": "qp", **_GPC},
    {"type": "gpc", "antibacklash": "preload", "unload_rate": UNLOAD_RATE, **_GPC},
)


def parse_plays(text: str) -> list[float]:
    """'1,5,10' -> [1.0, 5.0, 10.0] (arcmin); a clear ValueError for anything else."""
    try:
        plays = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ValueError(f"--play: expected a comma-separated list of arcmin values, got {text!r}") from None
    if not plays or any(not (np.isfinite(p) and p >= 0) for p in plays):
        raise ValueError(f"--play: expected values >= 0 arcmin, got {text!r}")
    return plays


def _label(m: dict) -> str:
    tag = m["antibacklash"]
    if m.get("unload_rate"):
        tag += " + unload rate"
    return f"{m['controller'].upper()} {tag}"


def run_study(scenario, plays, *, log=None) -> list[tuple[float, object]]:
    """Simulate every run of ``scenario`` on the backlash plant at each play (arcmin).

    Returns (play, Result) pairs. The scenario's ``[plant.backlash]`` table gives the other gear
    parameters.
    """
    out = []
    total = len(plays) * len(scenario.runs)
    done = 0
    base = dict(scenario.plant.get("backlash", {}))
    for play in plays:
        at_play = replace(scenario, plant={**scenario.plant, "type": "backlash",
                                           "backlash": {**base, "play_arcmin": play}})
        for spec in scenario.runs:
            done += 1
            t0 = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                res = at_play.simulate(spec)
            out.append((play, res))
            if log is not None:
                m = res.metrics()
                state = f"PARTIAL: {res.message}" if res.partial else "ok"
                log(f"[{done}/{total}] play {play:g}' {_label(m):28s} {time.perf_counter() - t0:5.1f} s"
                    f"  max |e_xy| {m['max_error_xy_mm']:.4f} mm  crossings {m['gap_crossings']}  {state}")
    return out


def study_summary(scenario, results) -> dict:
    """summary.json: the experiment's layout, each run with its play and gear metrics."""
    runs = []
    for play, res in results:
        m = res.metrics()
        m["play_arcmin"] = play
        m["unload_rate"] = res.info.get("unload_rate")
        runs.append(m)
    return jsonable({"robot": scenario.robot.to_dict(), "scenario": scenario.describe(),
                     "runs": runs})


def study_markdown(doc: dict) -> str:
    """summary.md: the run table and what the study shows, measured."""
    sc = doc["scenario"]
    lines = ["# antibacklash: backlash study", "",
             f"Robot `{doc['robot']['name']}`, backlash plant, {sc['samples']} samples at "
             f"{sc['period'] * 1e3:g} ms, rl = {sc['rl']} N m. Gap crossings and contact loss "
             "count after the first 50 ms.", "",
             "| play ['] | run | max e_xy [mm] | max e_psi [mrad] | energy u.u | gap crossings | "
             "contact loss | sign changes (command) | min margin [N m] |",
             "|---|---|---|---|---|---|---|---|---|"]
    for m in doc["runs"]:
        flag = " (partial)" if m.get("partial") else ""
        lines.append(f"| {m['play_arcmin']:g} | {_label(m)}{flag} | {m['max_error_xy_mm']:.4f} | "
                     f"{m['max_error_psi_mrad']:.4f} | {m['energy_u2']:.0f} | {m['gap_crossings']} | "
                     f"{[round(v, 3) for v in m['contact_loss_fraction']]} | {m['sign_changes']} | "
                     f"{m['min_margin_nm'] if m['min_margin_nm'] is None else round(m['min_margin_nm'], 3)} |")
    lines += ["", "## Maximum tracking error against play", ""]
    plays = sorted({m["play_arcmin"] for m in doc["runs"]})
    if len(plays) > 1:
        lo, hi = plays[0], plays[-1]
        lines.append(f"| run | e({lo:g}') [mm] | e({hi:g}') [mm] | ratio |")
        lines.append("|---|---|---|---|")
        for label in dict.fromkeys(_label(m) for m in doc["runs"]):
            by = {m["play_arcmin"]: m for m in doc["runs"] if _label(m) == label}
            if lo in by and hi in by:
                a, b = by[lo]["max_error_xy_mm"], by[hi]["max_error_xy_mm"]
                lines.append(f"| {label} | {a:.4f} | {b:.4f} | {b / a:.2f} |")
    else:
        lines.append("(one play only: run with `--play` for the dependence on the play)")
    lines.append("")
    return "\n".join(lines)


def deflection_figure(pairs, path) -> Path:
    """Gear deflection delta = theta_m - phi against time for each drive, the play band +-alpha
    shaded and the periods with a flank-to-flank crossing marked; one colour per run."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = pairs[0][1].u.shape[1]
    fig, axes = plt.subplots(n, 1, figsize=(10, 2.1 * n + 0.8), sharex=True, constrained_layout=True)
    colors = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    for j, (play, res) in enumerate(pairs):
        alpha = 0.5 * play * ARCMIN
        d = res.plant_log["deflection"]
        t = res.t[: len(d)]
        cross = res.plant_log.get("crossings")
        for i, ax in enumerate(np.atleast_1d(axes)):
            if j == 0:
                ax.axhspan(-alpha * 1e3, alpha * 1e3, color="0.88", label="play +-alpha")
            ax.plot(t, d[:, i] * 1e3, color=colors[j % 4], lw=0.9, label=figures.run_label(res))
            if cross is not None:
                k = np.flatnonzero(cross[: len(t), i] > 0)
                ax.plot(t[k], d[k, i] * 1e3, "x", color=colors[j % 4], ms=4,
                        label=f"crossings ({int(cross[:, i].sum())})")
            ax.set_ylabel(f"delta{i + 1} [mrad]")
    for ax in np.atleast_1d(axes):
        ax.legend(loc="upper right", fontsize=7, ncol=3)
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    fig.suptitle(f"Gear deflection (motor minus link angle) at play {pairs[0][0]:g} arcmin")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def error_vs_play_figure(doc: dict, path) -> Path:
    """Maximum tracking error against play, one line per run (dashed without antibacklash)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    for label in dict.fromkeys(_label(m) for m in doc["runs"]):
        ms = sorted((m for m in doc["runs"] if _label(m) == label), key=lambda m: m["play_arcmin"])
        ls = "--" if ms[0]["antibacklash"] == "none" else "-"
        ax.plot([m["play_arcmin"] for m in ms], [m["max_error_xy_mm"] for m in ms], ls, marker="o",
                label=label)
    ax.set_xlabel("total gear play 2 alpha [arcmin]")
    ax.set_ylabel("max tracking error |e_xy| [mm]")
    ax.set_yscale("log")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    ax.set_title("Tracking error against gear play (dashed: without antibacklash)")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def write_study(scenario, results, out) -> dict:
    """Write summary.json, summary.md and the figures; returns the summary document."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    doc = study_summary(scenario, results)
    (out / "summary.json").write_text(json.dumps(doc, indent=2))
    (out / "summary.md").write_text(study_markdown(doc))
    top = max(p for p, _ in results)
    at_top = [r for p, r in results if p == top]
    for ctl in ("idc", "smc", "gpc"):
        runs = [r for r in at_top if r.info.get("controller") == ctl]
        if runs:
            figures.tracking_figure(runs, out / f"tracking_{ctl}.png",
                                    f"{ctl.upper()} on the backlash plant, play {top:g} arcmin")
    free = next((r for r in at_top if r.info.get("antibacklash") == "none"), None)
    held = next((r for r in at_top if r.info.get("antibacklash") != "none"), None)
    pairs = [(top, r) for r in (free, held) if r is not None and "deflection" in r.plant_log]
    if pairs:
        deflection_figure(pairs, out / "deflection.png")
    error_vs_play_figure(doc, out / "error_vs_play.png")
    return doc


def run_backlash_command(args) -> int:
    """``antibacklash backlash [SCENARIO.toml] [--out DIR] [--play ARCMIN,...]``."""
    from .scenario import load_scenario

    scenario = load_scenario(args.scenario, robot_file=getattr(args, "robot", None))
    if not (args.scenario and scenario.raw.get("controller") or scenario.raw.get("runs")):
        scenario.runs = [dict(r) for r in STUDY_RUNS]
    if "settle" not in scenario.raw:
        scenario.settle = SETTLE
    if args.play is None:
        plays = [float(scenario.plant.get("backlash", {}).get("play_arcmin", DEFAULT_PLAY_ARCMIN))]
    elif args.play == "default":  # --play without a list
        plays = list(DEFAULT_PLAYS)
    else:
        plays = parse_plays(args.play)
    scenario.reference.check_reachable(scenario.robot)
    print(f"backlash study: {len(scenario.runs)} runs x {len(plays)} plays "
          f"({', '.join(f'{p:g}' for p in plays)} arcmin)", file=sys.stderr)
    results = run_study(scenario, plays, log=lambda s: print(s, file=sys.stderr, flush=True))
    doc = write_study(scenario, results, args.out)
    print((Path(args.out) / "summary.md").read_text())
    print(f"wrote {args.out}/summary.json, summary.md and figures")
    return 1 if any(m["partial"] for m in doc["runs"]) else 0
