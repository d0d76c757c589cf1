"""The output folder of ``antibacklash backlash --compare-methods`` (docs/design.md, section 10).

:func:`write_method_comparison` writes a :class:`~antibacklash.studies.methods.MethodComparison`
(:func:`~antibacklash.studies.methods.method_comparison`): ``summary.json`` (every row and the
checks, :func:`~antibacklash.studies.methods.checks`), ``summary.md`` (the tables and the checks)
and the figures ``methods_<sensing>.png`` (crossings and error against the margin per method) and
``sensing.png`` (error against the play per sensing). :func:`run_method_comparison` runs the
study and writes it.
"""

from __future__ import annotations

from ..studies.backlash_study import play_of
from ..studies.methods import (
    DEFAULT_MARGINS,
    MethodComparison,
    comparison_summary,
    method_comparison,
)
from . import figures
from .writing import failing_cleanly, open_study_folder, write_then_reraise, writing_figures


def _fmt(v, spec: str = ".3g") -> str:
    return "-" if v is None else format(v, spec)


def methods_markdown(doc: dict) -> str:
    """summary.md of the comparison: the checks first, then the feed-forward and run tables.

    Parameters
    ----------
    doc : dict
        The comparison's ``summary.json`` document.

    Returns
    -------
    str
    """
    rows, ff, ck = doc["runs"], doc["feedforward"], doc["checks"]
    unit = play_of(rows[0])[1] if rows else "arcmin"
    symbol = "'" if unit == "arcmin" else unit
    lines = ["# antibacklash: distribution methods on the backlash plant", "",
             f"Plays {doc['plays']} {unit}, margins {doc['margins']} N m; "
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
              f"Least-squares slope over the plays [mm per {unit}], and the largest ratio of the "
              "error to that with platform sensing (same controller and method).", "",
              "| controller | sensing | method | slope | platform slope | max ratio |",
              "|---|---|---|---|---|---|"]
    for s in ck["slopes"]:
        lines.append(f"| {s['controller']} | {s['sensing']} | {s['method']} | "
                     f"{_fmt(s[f'slope_mm_per_{unit}'], '.4f')} | "
                     f"{_fmt(s[f'platform_slope_mm_per_{unit}'], '.4f')} | "
                     f"{_fmt(s['ratio_to_platform_max'])} |")
    lines += ["", "Per play: max |e_xy| [mm] and its ratio to platform sensing.", "",
              f"| controller | sensing | method | play [{symbol}] | max e_xy | platform | ratio | "
              "partial |", "|---|---|---|---|---|---|---|---|"]
    for s in ck["sensing"]:
        lines.append(f"| {s['controller']} | {s['sensing']} | {s['method']} | "
                     f"{play_of(s)[0]:g} | {s['max_error_xy_mm']:.4f} | "
                     f"{s['platform_max_error_xy_mm']:.4f} | {_fmt(s['ratio_to_platform'])} | "
                     f"{s['partial']} |")
    lines += ["", "## Every run", "",
              f"| controller | sensing | method | play [{symbol}] | margin [N m] | crossings | "
              "max e_xy [mm] | rms e_xy [mm] | energy u.u | max abs du | max abs d2u | "
              "rms d2u | max abs d2(u-u1) | step [us] | state |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        state = "PARTIAL: " + r["message"] if r["partial"] else "ok"
        lines.append(f"| {r['controller']} | {r['sensing']} | {r['method']} | "
                     f"{play_of(r)[0]:g} | {r['margin_nm']:g} | {r['gap_crossings']} | "
                     f"{r['max_error_xy_mm']:.4f} | {r['rms_error_xy_mm']:.4f} | "
                     f"{r['energy_u2']:.1f} | {r['max_du_nm']:.3f} | {r['max_d2u_nm']:.3f} | "
                     f"{r['rms_d2u_nm']:.4f} | {_fmt(r.get('max_d2u_null_nm'), '.3f')} | "
                     f"{r['step_time_us_median']:.0f} | {state} |")
    return "\n".join(lines) + "\n"


@failing_cleanly
def write_comparison(study: MethodComparison, out) -> dict:
    """Write summary.json, summary.md and the figures of a comparison; returns the summary
    document (``interrupted`` set when the study was).

    Parameters
    ----------
    study : MethodComparison
    out : path-like
        The output folder.

    Returns
    -------
    dict
    """
    folder, doc = open_study_folder(out, "backlash --compare-methods", study, methods_markdown,
                                    f"{len(study.rows)} rows")
    with writing_figures(folder, study.interrupted, study.rows):
        for sensing in study.sensings():
            name = "methods_" + sensing.replace(" + ", "_").replace(" ", "_") + ".png"
            figures.method_comparison_figure(study.rows, folder.path(name), sensing=sensing)
        if any(r["sensing"] != "platform" for r in study.rows):
            figures.sensing_figure(study.rows, folder.path("sensing.png"))
    return doc


def write_method_comparison(scenario, rows, ff, out, plays, margins, *,
                            interrupted: bool = False, bounds: dict | None = None) -> dict:
    """Write summary.json, summary.md and the figures of the rows of a comparison; returns the
    summary document (``bounds``: margin -> :func:`~antibacklash.studies.methods.smoothest_d2u`'s
    bound). The form of :func:`write_comparison` with the parts of the study.

    Parameters
    ----------
    scenario : Scenario
    rows, ff : list of dict
        The rows of :func:`~antibacklash.studies.methods.compare_methods` and
        :func:`~antibacklash.studies.methods.feedforward`.
    out : path-like
        The output folder.
    plays, margins : sequence of float
        arcmin, N m.
    interrupted : bool
    bounds : dict, optional

    Returns
    -------
    dict
        The summary document.
    """
    bounds = dict(bounds or {})
    study = MethodComparison(scenario, rows, ff, list(plays), list(margins), bounds,
                             comparison_summary(scenario, rows, ff, plays, margins, bounds),
                             interrupted=interrupted)
    return write_comparison(study, out)


def run_method_comparison(scenario, out, plays, margins=DEFAULT_MARGINS, *, log=None,
                          **select) -> dict:
    """The comparison of the distribution methods on the backlash plant
    (:func:`~antibacklash.studies.methods.method_comparison`; ``select``: ``controllers``,
    ``methods``, ``sensings``), written to ``out`` (:func:`write_comparison`); returns the
    summary. A Ctrl-C or SIGTERM writes the rows finished so far, marked interrupted, and
    re-raises :class:`~antibacklash.errors.RunsInterrupted`.

    Parameters
    ----------
    scenario : Scenario
    out : path-like
        The output folder.
    plays, margins : sequence of float
        arcmin, N m.
    log : callable, optional
        ``log(text)``.

    Returns
    -------
    dict
        The summary document.
    """
    study = method_comparison(scenario, plays, margins, log=log, **select)
    return write_then_reraise(study, write_comparison, out)
