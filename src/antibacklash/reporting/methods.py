"""The output folder of ``antibacklash backlash --compare-methods`` (docs/design.md, section 10).

:func:`run_method_comparison` runs :func:`~antibacklash.studies.methods.compare_methods` and
:func:`~antibacklash.studies.methods.feedforward` and writes ``summary.json`` (every row),
``summary.md`` (the tables and the checks below) and the figures ``methods_<sensing>.png``
(crossings and error against the margin per method) and ``sensing.png`` (error against the
play per sensing).

The checks (:func:`checks`), measured on the rows:

* continuity: for each new method and controller with platform sensing, whether every play with
  a margin <= 1 N m has 0 gap crossings; its drive energy over that of ``"optimal"`` + unload
  rate (the largest ratio over those runs); and on the feed-forward along the path, the ratio of
  ``"optimal"``'s ``max |delta^2 u|`` to the method's (and the same for the null-space part),
  beside the least ``max |delta^2 u|`` that any distribution can have
  (:func:`~antibacklash.studies.methods.smoothest_d2u`);
* sensing: per play, the maximum error with motor sensing and no antibacklash (and per arcmin of
  play), and with each antibacklash method and compensation, its ratio to the same method with
  platform sensing.
"""

from __future__ import annotations

import json

from ..errors import RunsInterrupted
from ..studies.methods import DEFAULT_MARGINS, compare_methods, feedforward, smoothest_d2u
from . import figures
from .folder import OutputFolder
from .outputs import logger

NEW_METHODS = ("rate-qp", "rate-qp + unload rate", "barrier", "barrier + unload rate")
REFERENCE = "optimal + unload rate"


def _at(rows, **keys):
    return [r for r in rows if all(r[k] == v for k, v in keys.items())]


def _least_margin(rows, ctrl: str, method: str):
    """The least margin (N m) from which on every larger margin has 0 crossings at every play
    (platform sensing, complete runs); None if none has."""
    margins = sorted({r["margin_nm"] for r in rows})
    ok = [all(r["gap_crossings"] == 0 and not r["partial"]
              for r in _at(rows, controller=ctrl, method=method, sensing="platform",
                           margin_nm=m)) and bool(_at(rows, controller=ctrl, method=method,
                                                      sensing="platform", margin_nm=m))
          for m in margins]
    least = None
    for m, good in zip(reversed(margins), reversed(ok)):
        if not good:
            break
        least = m
    return least


def _slope(points) -> float | None:
    """Least-squares slope of (play, error) points, mm per arcmin."""
    if len(points) < 2:
        return None
    x = [p for p, _ in points]
    y = [e for _, e in points]
    mx, my = sum(x) / len(x), sum(y) / len(y)
    sxx = sum((a - mx) ** 2 for a in x)
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / sxx if sxx > 0 else None


def checks(rows: list[dict], ff: list[dict], bounds: dict | None = None) -> dict:
    """The measured answers to the study's questions (see the module text); plain types.
    ``bounds``: margin (N m) -> the least ``max |delta^2 u|`` of any distribution (N m)."""
    bounds = bounds or {}
    out: dict = {"continuity": [], "sensing": []}
    for ctrl in dict.fromkeys(r["controller"] for r in rows):
        for method in NEW_METHODS:
            mine = [r for r in _at(rows, controller=ctrl, method=method, sensing="platform")
                    if r["margin_nm"] <= 1.0]
            if not mine:
                continue
            ratios = []
            for r in mine:
                ref = _at(rows, controller=ctrl, method=REFERENCE, sensing="platform",
                          play_arcmin=r["play_arcmin"], margin_nm=r["margin_nm"])
                if ref and ref[0]["energy_u2"] > 0:
                    ratios.append(r["energy_u2"] / ref[0]["energy_u2"])
            out["continuity"].append({
                "controller": ctrl, "method": method,
                "least_margin_zero_crossings": _least_margin(rows, ctrl, method),
                "reference_least_margin_zero_crossings": _least_margin(rows, ctrl, REFERENCE),
                "zero_crossings_margin_le_1": all(r["gap_crossings"] == 0 and not r["partial"]
                                                  for r in mine),
                "crossings_margin_le_1": sum(r["gap_crossings"] for r in mine),
                "energy_ratio_to_reference_max": max(ratios) if ratios else None,
                "partial_runs": sum(r["partial"] for r in mine)})
    for method in NEW_METHODS:
        for margin in dict.fromkeys(f["margin_nm"] for f in ff):
            mine = [f for f in ff if f["method"] == method and f["margin_nm"] == margin]
            opt = [f for f in ff if f["method"] == "optimal" and f["margin_nm"] == margin]
            if mine and opt:
                m, o = mine[0], opt[0]
                out.setdefault("feedforward", []).append({
                    "method": method, "margin_nm": margin,
                    "d2u_ratio_optimal_over_method": o["max_d2u_nm"] / max(m["max_d2u_nm"], 1e-300),
                    "d2u_null_ratio_optimal_over_method":
                        o["max_d2u_null_nm"] / max(m["max_d2u_null_nm"], 1e-300),
                    "optimal_d2u_nm": o["max_d2u_nm"], "method_d2u_nm": m["max_d2u_nm"],
                    "d2u_lower_bound_nm": bounds.get(margin),
                    "solve_us_median": m["solve_us_median"]})
    for ctrl in dict.fromkeys(r["controller"] for r in rows):
        for sensing in dict.fromkeys(r["sensing"] for r in rows):
            if sensing == "platform":
                continue
            for method in dict.fromkeys(r["method"] for r in rows):
                for play in dict.fromkeys(r["play_arcmin"] for r in rows):
                    margin = 1.0 if any(r["margin_nm"] == 1.0 for r in rows) else rows[0][
                        "margin_nm"]
                    m = _at(rows, controller=ctrl, sensing=sensing, method=method,
                            play_arcmin=play, margin_nm=margin)
                    p = _at(rows, controller=ctrl, sensing="platform", method=method,
                            play_arcmin=play, margin_nm=margin)
                    if not (m and p):
                        continue
                    m, p = m[0], p[0]
                    out["sensing"].append({
                        "controller": ctrl, "sensing": sensing, "method": method,
                        "play_arcmin": play, "margin_nm": margin,
                        "max_error_xy_mm": m["max_error_xy_mm"],
                        "platform_max_error_xy_mm": p["max_error_xy_mm"],
                        "ratio_to_platform": (m["max_error_xy_mm"] / p["max_error_xy_mm"]
                                              if p["max_error_xy_mm"] > 0 and not (
                                                  m["partial"] or p["partial"]) else None),
                        "partial": m["partial"] or p["partial"]})
    slopes: dict[tuple, list] = {}
    for s in out["sensing"]:
        slopes.setdefault((s["controller"], s["sensing"], s["method"]), []).append(s)
    out["slopes"] = [{"controller": c, "sensing": se, "method": me,
                      "slope_mm_per_arcmin": _slope([(s["play_arcmin"], s["max_error_xy_mm"])
                                                     for s in ss]),
                      "platform_slope_mm_per_arcmin": _slope(
                          [(s["play_arcmin"], s["platform_max_error_xy_mm"]) for s in ss]),
                      "ratio_to_platform_max": max((s["ratio_to_platform"] for s in ss
                                                    if s["ratio_to_platform"] is not None),
                                                   default=None)}
                     for (c, se, me), ss in slopes.items()
                     if not any(s["partial"] for s in ss)]
    return out


def _fmt(v, spec: str = ".3g") -> str:
    return "-" if v is None else format(v, spec)


def methods_markdown(doc: dict) -> str:
    """summary.md of the comparison: the checks first, then the feed-forward and run tables."""
    rows, ff, ck = doc["runs"], doc["feedforward"], doc["checks"]
    lines = ["# antibacklash: distribution methods on the backlash plant", "",
             f"Plays {doc['plays']} arcmin, margins {doc['margins']} N m; "
             f"{len(rows)} rows. Errors are of the true platform pose.", "",
             "## Continuity (platform sensing, margins <= 1 N m, every play)", "",
             "| controller | method | 0 crossings | crossings | energy / optimal+unload (max) "
             "| least margin with 0 crossings at every play [N m] (optimal+unload) | partial |",
             "|---|---|---|---|---|---|---|"]
    for c in ck["continuity"]:
        lines.append(f"| {c['controller']} | {c['method']} | {c['zero_crossings_margin_le_1']} | "
                     f"{c['crossings_margin_le_1']} | {_fmt(c['energy_ratio_to_reference_max'])} "
                     f"| {_fmt(c['least_margin_zero_crossings'], 'g')} "
                     f"({_fmt(c['reference_least_margin_zero_crossings'], 'g')}) "
                     f"| {c['partial_runs']} |")
    lines += ["", "## Feed-forward along the path (no plant, no feedback)", "",
              "| method | margin [N m] | energy u.u [N²m²s] | max abs du [N m] | "
              "max abs d2u [N m] | rms d2u [N m] | max abs d2(u-u1) [N m] | rms d2(u-u1) [N m] "
              "| min slack [N m] | solve [us] |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for f in ff:
        lines.append(f"| {f['method']} | {f['margin_nm']:g} | {f['energy_u2']:.1f} | "
                     f"{f['max_du_nm']:.3f} | {f['max_d2u_nm']:.3f} | {f['rms_d2u_nm']:.4f} | "
                     f"{f['max_d2u_null_nm']:.3f} | {f['rms_d2u_null_nm']:.4f} | "
                     f"{_fmt(f['min_slack_nm'], '.4f')} | {f['solve_us_median']:.1f} |")
    lines += ["", "Ratio of `optimal`'s max |delta^2 u| to the method's (whole u; null-space part):",
              ""]
    for f in ck.get("feedforward", []):
        lines.append(f"* {f['method']}, margin {f['margin_nm']:g} N m: "
                     f"{f['d2u_ratio_optimal_over_method']:.2f}; "
                     f"{f['d2u_null_ratio_optimal_over_method']:.2f}")
    seen = set()
    for f in ck.get("feedforward", []):
        bound, margin = f.get("d2u_lower_bound_nm"), f["margin_nm"]
        if bound is None or margin in seen:
            continue
        seen.add(margin)
        tenth = f["optimal_d2u_nm"] / 10.0
        lines.append(f"* Margin {margin:g} N m: no distribution of this feed-forward has max "
                     f"|delta^2 u| below {bound:.3f} N m (linear program over the path); a tenth "
                     f"of `optimal`'s is {tenth:.3f} N m, "
                     + ("so 10x lower is not attainable on this path." if bound > tenth else
                        "so 10x lower is attainable in principle."))
    lines += ["", "## Sensing (margin 1 N m): growth of max |e_xy| with the play", "",
              "Least-squares slope over the plays [mm per arcmin], and the largest ratio of the "
              "error to that with platform sensing (same controller and method).", "",
              "| controller | sensing | method | slope | platform slope | max ratio |",
              "|---|---|---|---|---|---|"]
    for s in ck["slopes"]:
        lines.append(f"| {s['controller']} | {s['sensing']} | {s['method']} | "
                     f"{_fmt(s['slope_mm_per_arcmin'], '.4f')} | "
                     f"{_fmt(s['platform_slope_mm_per_arcmin'], '.4f')} | "
                     f"{_fmt(s['ratio_to_platform_max'])} |")
    lines += ["", "Per play: max |e_xy| [mm] and its ratio to platform sensing.", "",
              "| controller | sensing | method | play ['] | max e_xy | platform | ratio | "
              "partial |", "|---|---|---|---|---|---|---|---|"]
    for s in ck["sensing"]:
        lines.append(f"| {s['controller']} | {s['sensing']} | {s['method']} | "
                     f"{s['play_arcmin']:g} | {s['max_error_xy_mm']:.4f} | "
                     f"{s['platform_max_error_xy_mm']:.4f} | {_fmt(s['ratio_to_platform'])} | "
                     f"{s['partial']} |")
    lines += ["", "## Every run", "",
              "| controller | sensing | method | play ['] | margin [N m] | crossings | "
              "max e_xy [mm] | rms e_xy [mm] | energy u.u | max abs du | max abs d2u | "
              "rms d2u | max abs d2(u-u1) | step [us] | state |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        state = "PARTIAL: " + r["message"] if r["partial"] else "ok"
        lines.append(f"| {r['controller']} | {r['sensing']} | {r['method']} | "
                     f"{r['play_arcmin']:g} | {r['margin_nm']:g} | {r['gap_crossings']} | "
                     f"{r['max_error_xy_mm']:.4f} | {r['rms_error_xy_mm']:.4f} | "
                     f"{r['energy_u2']:.1f} | {r['max_du_nm']:.3f} | {r['max_d2u_nm']:.3f} | "
                     f"{r['rms_d2u_nm']:.4f} | {_fmt(r.get('max_d2u_null_nm'), '.3f')} | "
                     f"{r['step_time_us_median']:.0f} | {state} |")
    return "\n".join(lines) + "\n"


def write_method_comparison(scenario, rows, ff, out, plays, margins, *,
                            interrupted: bool = False, bounds: dict | None = None) -> dict:
    """Write summary.json, summary.md and the figures; returns the summary document
    (``bounds``: margin -> :func:`~antibacklash.studies.methods.smoothest_d2u`'s bound)."""
    folder = OutputFolder(out, "backlash --compare-methods")
    doc = {"plays": list(plays), "margins": list(margins), "runs": rows, "feedforward": ff,
           "d2u_lower_bound_nm": {str(m): b for m, b in (bounds or {}).items()},
           "checks": checks(rows, ff, bounds), "robot": scenario.robot.to_dict()}
    text = methods_markdown(doc)
    if interrupted:
        doc["interrupted"] = True
        text = f"**PARTIAL: interrupted after {len(rows)} rows.**\n\n" + text
    folder.path("summary.json").write_text(json.dumps(doc, indent=2))
    folder.path("summary.md").write_text(text)
    for sensing in dict.fromkeys(r["sensing"] for r in rows):
        name = "methods_" + sensing.replace(" + ", "_").replace(" ", "_") + ".png"
        figures.method_comparison_figure(rows, folder.path(name), sensing=sensing)
    if any(r["sensing"] != "platform" for r in rows):
        figures.sensing_figure(rows, folder.path("sensing.png"))
    folder.close(complete=not interrupted,
                 note="interrupted: the runs finished so far" if interrupted else "")
    return doc


def run_method_comparison(scenario, out, plays, margins=DEFAULT_MARGINS, *, log=None,
                          **select) -> dict:
    """The comparison of the distribution methods on the backlash plant, written to ``out``
    (``select``: ``controllers``, ``methods``, ``sensings`` of
    :func:`~antibacklash.studies.methods.compare_methods`); returns the summary. A Ctrl-C or
    SIGTERM writes the rows finished so far, marked interrupted, and re-raises."""
    log = logger.info if log is None else log
    scenario.check_reachable()
    ff = feedforward(scenario, margins, select.get("methods"))
    bounds = {}
    for margin in margins:
        try:
            bounds[margin] = smoothest_d2u(scenario, margin)[0]
        except RuntimeError as exc:  # no distribution keeps the signs: the runs will say so
            log(f"margin {margin:g} N m: {exc}")
    try:
        rows = compare_methods(scenario, plays, margins, log=log, **select)
    except RunsInterrupted as stop:
        if stop.results:
            write_method_comparison(scenario, stop.results, ff, out, plays, margins,
                                    interrupted=True, bounds=bounds)
        raise
    return write_method_comparison(scenario, rows, ff, out, plays, margins, bounds=bounds)
