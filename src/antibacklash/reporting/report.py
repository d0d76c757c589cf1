"""A self-contained HTML report of an output folder (``run``, ``backlash`` or ``sweep``).

:func:`write_report` reads what the folder holds and writes one ``report.html`` that needs
nothing else: figures (every ``*.png`` and ``*.gif`` of the folder) embedded as base64 data URIs,
the run table of ``summary.json`` with the paper's claims checked, the sweep's overview, failed
runs and result table from ``sweep.json`` and ``results.csv``, the robot (parameters and a
drawing at the home pose) and the scenario used. Plain standard-library HTML (every text
escaped with :func:`html.escape`); no scripts, no external resources.
"""

from __future__ import annotations

import base64
import html
import io
import json
import logging
import math
from pathlib import Path

from .. import files as _files
from ..errors import ReportError
from ..robot.units import canonical_document, canonical_key, in_effort_units, verbatim_texts

logger = logging.getLogger(__name__)

REPORT_NAME = "report.html"
#: Rows of results.csv shown in the report (all rows stay in the CSV).
MAX_TABLE_ROWS = 2000
#: Image files larger than this are linked, not embedded (bytes).
MAX_EMBED_BYTES = 25 * 2**20

#: Figure order and captions of the known output files.
CAPTIONS = {
    "sweep.png": "Sweep: metrics over the swept parameters",
    "fig3_trajectory.png": "Fig. 3: the desired trajectory and its kinematic characteristics",
    "path3d.png": "The path in space, desired and travelled, with the robot along it",
    "fig5_torques.png": "Fig. 5: drive torques without and with the antibacklash condition",
    "fig6_idc.png": "Fig. 6: tracking errors, IDC",
    "fig7_smc.png": "Fig. 7: tracking errors, SMC",
    "fig8_gpc.png": "Fig. 8: tracking errors, GPC",
    "energy.png": "Drive energy per run",
    "error_vs_play.png": "Backlash study: maximum tracking error against the gear play",
    "deflection.png": "Backlash study: gear deflection against time, with the play band",
    "tracking_idc.png": "Backlash study: tracking errors, IDC",
    "tracking_smc.png": "Backlash study: tracking errors, SMC",
    "tracking_gpc.png": "Backlash study: tracking errors, GPC",
    "workspace.png": "Workspace of the robot",
}

#: Preferred column order of the run table (other metrics follow).
RUN_COLUMNS = ("controller", "antibacklash", "plant", "partial", "play_arcmin", "play_um",
               "max_error_xy_mm", "rms_error_xy_mm", "max_error_psi_mrad",
               "max_error_position_mm", "rms_error_position_mm", "max_error_angle_mrad",
               "energy_u2",
               "energy_mech", "sign_changes", "min_margin_nm", "infeasible_steps",
               "contact_loss_fraction", "gap_crossings", "peak_torque_nm", "duration_s",
               "step_time_us_median")

_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;margin:2em auto;
max-width:1400px;padding:0 1.5em;color:#222;line-height:1.4}
h1{font-size:1.6em;margin-bottom:.2em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;
margin-top:2em}.meta{color:#666}nav a{margin-right:1em}
table{border-collapse:collapse;margin:.6em 0;font-size:.85em}
th,td{border:1px solid #ccc;padding:.25em .5em;text-align:right;vertical-align:top}
th{background:#f0f0f0;position:sticky;top:0}td.t,th.t{text-align:left}
tr.error td{background:#fde8e8}tr.partial td{background:#fff5dc}
.scroll{max-height:40em;overflow:auto;border:1px solid #ddd;display:inline-block;max-width:100%}
figure{margin:1.2em 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{color:#444;font-size:.9em}pre{background:#f7f7f7;padding:.8em;overflow:auto;
font-size:.85em}.ok{color:#17762c}.bad{color:#b00020;font-weight:bold}
"""


def _e(text) -> str:
    return html.escape(str(text), quote=True)


def _fmt(v) -> str:
    if v is None or (isinstance(v, (list, tuple, dict)) and not v):
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        if not math.isfinite(v):
            return str(v)
        return f"{v:.4g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    if isinstance(v, dict):
        return ", ".join(f"{k} = {_fmt(x)}" for k, x in v.items())
    return str(v)


def _is_text(v) -> bool:
    return isinstance(v, str) or isinstance(v, (list, dict))


def _cls(text: bool) -> str:
    return " class='t'" if text else ""


#: Column headers of the run tables: readable names with units (others: :func:`header`).
HEADERS = {
    "controller": "controller", "antibacklash": "antibacklash", "plant": "plant",
    "partial": "partial", "play_arcmin": "play [arcmin]",
    "play_um": "play [µm]", "unload_rate": "unload rate [N m/s]",
    "max_error_xy_mm": "max |e_xy| [mm]", "rms_error_xy_mm": "rms |e_xy| [mm]",
    "max_error_psi_mrad": "max |e_psi| [mrad]", "energy_u2": "energy u.u [N²m²s]",
    "energy_mech": "mechanical work [J]", "sign_changes": "sign changes per drive",
    "min_margin_nm": "min margin [N m]", "infeasible_steps": "infeasible steps",
    "contact_loss_fraction": "contact loss per drive [-]",
    "gap_crossings": "gap crossings per drive", "peak_torque_nm": "peak |u_i| [N m]",
    "duration_s": "duration [s]", "steps": "steps", "step_time_us_median": "step time [µs]",
    "plant_parameters": "plant parameters", "period": "period [s]", "rl": "rl [N m]",
    "lb": "lb [N m]", "ub": "ub [N m]", "settle": "settle [s]", "samples": "samples",
    "torque_agreement": "torque agreement of the control laws",
    "paper_steps": "the paper's Steps 1-5, two readings", "gpc_penalty": "GPC penalty study",
    "results": "time series of the runs (Result.load)", "rms_relative": "rms difference / rms torque",
    "peak_difference_nm": "peak difference [N m]", "lam": "lambda [m²/(N m)²]",
    "max_difference_to_optimal_nm": "largest difference to optimal [N m]",
    "rl_margin": "margin |r_i| [N m]", "v_max": "v_max [m/s]", "a_max": "a_max [m/s²]",
    "mass_scale": "mass scale [-]", "stiffness": "stiffness [N m/rad]",
}


def header(key: str, unit: str = "N m") -> str:
    """A readable column header: :data:`HEADERS`, else the key with its unit suffix in
    brackets (``max_error_xy_mm`` -> ``max error xy [mm]``), in the drives' effort unit: the
    one the key names (``peak_force_n`` -> ``peak |u_i| [N]``,
    :func:`~antibacklash.robot.units.canonical_key`), else ``unit`` (``rl [N]``).

    Parameters
    ----------
    key : str
        A metric or field name, canonical or as an output of other drives names it.
    unit : str
        The effort unit of the document (:data:`~antibacklash.robot.units.EFFORT_UNITS`).

    Returns
    -------
    str
    """
    canonical, named = canonical_key(key)
    return in_effort_units(_header(canonical), named if named != "N m" else unit)


def _header(key: str) -> str:
    if key in HEADERS:
        return HEADERS[key]
    units = {"mm": "mm", "mrad": "mrad", "nm": "N m", "s": "s", "us": "µs", "arcmin": "arcmin",
             "um": "µm", "m": "m", "rad": "rad", "j": "J"}
    *words, last = key.split("_") if "_" in key else (key, "")
    if last.lower() in units and words:
        return f"{' '.join(words)} [{units[last.lower()]}]"
    return key.replace("_", " ")


def _table(columns, rows, *, row_class=None, headers: bool = False, unit: str = "N m") -> str:
    out = ["<div class='scroll'><table><thead><tr>"]
    texty = {c: any(_is_text(r.get(c)) for r in rows) for c in columns}
    out += [f"<th{_cls(texty[c])} title='{_e(c)}'>{_e(header(c, unit) if headers else c)}</th>"
            for c in columns]
    out.append("</tr></thead><tbody>")
    for r in rows:
        cls = row_class(r) if row_class else ""
        out.append(f"<tr class='{_e(cls)}'>" if cls else "<tr>")
        out += [f"<td{_cls(texty[c])}>{_e(_fmt(r.get(c)))}</td>" for c in columns]
        out.append("</tr>")
    out.append("</tbody></table></div>")
    return "".join(out)


def _kv_table(d: dict, *, headers: bool = False, unit: str = "N m") -> str:
    """Key-value rows; a value that is a list of tables becomes a table of its own."""
    rows = []
    for k, v in d.items():
        name = header(k, unit) if headers else k
        if isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            cols = list(dict.fromkeys(c for x in v for c in x))
            cell = _table(cols, v, headers=True, unit=unit)
        else:
            cell = _e(_fmt(v))
        rows.append(f"<tr><th class='t'>{_e(name)}</th><td class='t'>{cell}</td></tr>")
    return f"<table><tbody>{''.join(rows)}</tbody></table>"


def _data_uri(data: bytes, mime: str) -> str:
    return f"data:{mime};base64,{base64.b64encode(data).decode('ascii')}"


def _figure(uri: str, caption: str, alt: str) -> str:
    return (f"<figure><img src=\"{_e(uri)}\" alt=\"{_e(alt)}\">"
            f"<figcaption>{_e(caption)}</figcaption></figure>")


def _images(folder: Path) -> list[Path]:
    from .folder import listed

    files = [p for p in folder.iterdir() if p.suffix.lower() in (".png", ".gif") and p.is_file()]
    names = listed(folder)
    if names is not None:  # the folder's manifest says which figures belong to its run
        files = [p for p in files if p.name in names]
    known = list(CAPTIONS)
    return sorted(files, key=lambda p: (known.index(p.name) if p.name in known else len(known),
                                        p.name))


def _figures_section(folder: Path, unit: str = "N m") -> str:
    parts = []
    for p in _images(folder):
        caption = in_effort_units(CAPTIONS.get(p.name, p.name), unit)
        size = p.stat().st_size
        if size > MAX_EMBED_BYTES:
            parts.append(f"<p>{_e(p.name)}: {size / 2**20:.1f} MiB, too large to embed "
                         f"(see the file next to this report).</p>")
            continue
        mime = "image/gif" if p.suffix.lower() == ".gif" else "image/png"
        parts.append(_figure(_data_uri(p.read_bytes(), mime), f"{caption} ({p.name})", p.name))
    return "".join(parts) or "<p>No figures in this folder.</p>"


def _robot_section(robot_dict) -> str:
    if not robot_dict:
        return "<p>No robot description recorded.</p>"
    parts = []
    try:
        robot = _robot_of(robot_dict)
        if robot is None:  # another robot of the interface, recorded by its describe()
            parts.append(f"<p>(no drawing: a {_e(robot_dict.get('type', 'robot'))} robot is "
                         "recorded by its description only)</p>")
        else:
            caption = ("The robot at the home pose (E at the origin, psi = 0)"
                       if "legs" in robot_dict else "The robot at its home pose")
            parts.append(_figure(_robot_png(robot, robot_dict), caption, "robot"))
    except Exception as exc:  # an unusual robot that cannot be drawn at home: the table remains
        parts.append(f"<p>(no drawing: {_e(exc)})</p>")
    platform = robot_dict.get("platform")
    nested = isinstance(platform, dict)  # the n-RRR's platform table; a URDF robot's: a frame
    top = {k: v for k, v in robot_dict.items() if k != "legs" and not (k == "platform" and nested)}
    for k, v in (platform.items() if nested else ()):
        top[f"platform.{k}"] = v
    parts.append(_kv_table(top))
    legs = robot_dict.get("legs") or []
    if legs:
        cols = ["leg"] + list(dict.fromkeys(k for leg in legs for k in leg))
        parts.append(_table(cols, [{"leg": i + 1, **leg} for i, leg in enumerate(legs)]))
    return "".join(parts)


def _robot_of(robot_dict):
    """The robot of a summary's robot document: the n-RRR from its parameters, a robot table
    (``type`` and ``file``) through ``antibacklash.robot.load_robot`` where the package has it;
    None for a description only (``describe()``) or a table that does not load."""
    from .. import robot as robots

    if "legs" in robot_dict:
        return robots.Robot.from_dict(dict(robot_dict))
    loader = getattr(robots, "load_robot", None)
    if loader is None or "file" not in robot_dict:
        return None
    try:
        return loader(dict(robot_dict))
    except Exception:  # a robot file that moved or does not load: the table remains
        return None


def _robot_png(robot, robot_dict) -> str:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .scene3d import is_spatial, robot_figure
    from .trajectory import draw_robot

    if is_spatial(getattr(robot, "task", ())):  # on 3-D axes
        fig = robot_figure(robot, fig=Figure(figsize=(5.6, 5.4), layout="constrained"))
        FigureCanvasAgg(fig)
    else:
        fig = Figure(figsize=(5.0, 5.0), layout="constrained")
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        draw_robot(ax, robot, robot.home)
        ax.set_aspect("equal", adjustable="datalim")
        ax.margins(0.1)
        ax.grid(alpha=0.3)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3, fontsize=7,
                  frameon=False)
        ax.set_title(robot_dict.get("name", "robot"))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    return _data_uri(buf.getvalue(), "image/png")


def _toml_text(d) -> str:
    try:
        import tomli_w

        return tomli_w.dumps(d)
    except Exception:
        return json.dumps(d, indent=2)


# ------------------------------------------------------------------------- summary.json
def _runs_section(doc: dict, unit: str = "N m") -> str:
    runs = doc.get("runs") or []
    if not runs:
        return "<p>No runs recorded.</p>"
    keys = list(dict.fromkeys(k for m in runs for k in m))
    order = {c: RUN_COLUMNS.index(canonical_key(c)[0]) for c in keys
             if canonical_key(c)[0] in RUN_COLUMNS}
    cols = sorted(order, key=order.__getitem__) + [c for c in keys if c not in order]
    parts = [_table(cols, runs, row_class=lambda m: "partial" if m.get("partial") else "",
                    headers=True, unit=unit)]
    try:
        from ..studies.paper import recorded_claims

        groups = recorded_claims(canonical_document(doc)[0])
    except Exception:  # noqa: BLE001  (a folder of another study: no claims to show)
        groups = {}
    for group, title in (("paper", "The paper's claims, measured"),
                         ("ours", "Our claims (beyond the paper), measured")):
        checks = groups.get(group) or []
        if checks:
            parts.append(f"<h3>{title}</h3><ul>")
            parts += [f"<li><span class='{'ok' if ok else 'bad'}'>"
                      f"{'holds' if ok else 'DOES NOT HOLD'}</span>: "
                      f"{_e(in_effort_units(text, unit, verbatim_texts(doc)))}</li>"
                      for ok, text in checks]
            parts.append("</ul>")
    return "".join(parts)


def _flat(d: dict, prefix: str = "") -> dict:
    """Nested tables as dotted keys (``plant.backlash.play_arcmin``)."""
    out: dict = {}
    for k, v in d.items():
        if isinstance(v, dict) and v:
            out.update(_flat(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _provenance_section(prov: dict) -> str:
    """The versions, the date and the command of an output."""
    rows = {"antibacklash": prov.get("antibacklash"), "date (UTC)": prov.get("date"),
            "command": prov.get("command"), "Python": prov.get("python")}
    rows.update({name: v for name, v in (prov.get("versions") or {}).items()})
    return _kv_table(rows)


def _scenario_section(sc: dict, folder: Path, unit: str = "N m") -> str:
    parts = [_kv_table(_flat(sc), headers=True, unit=unit)]
    src = sc.get("source")
    if src:
        for cand in (Path(src), folder / src):
            try:
                if cand.is_file() and cand.stat().st_size < 2**20:
                    parts.append(f"<p>Scenario file <code>{_e(src)}</code>:</p>"
                                 f"<pre>{_e(cand.read_text(errors='replace'))}</pre>")
                    break
            except OSError:
                continue
    return "".join(parts)


# ---------------------------------------------------------------------------------- sweep
def _sweep_sections(folder: Path, sweep_doc, results) -> list[tuple[str, str, str]]:
    from ..studies.sweep.values import status_counts

    sections = []
    sw = (sweep_doc or {}).get("sweep", {})
    columns, rows = results if results else ([], [])
    if sweep_doc or rows:
        over = {"sweep file": sw.get("source"), "base scenario": sw.get("scenario_source"),
                "runs in the sweep": sw.get("points"), "rows in results.csv": len(rows),
                "state": (sweep_doc or {}).get("state")}
        for s, count in status_counts(rows).items():
            over[f"status {s}"] = count
        if sw.get("duplicates_dropped"):
            over["duplicate samples dropped"] = sw["duplicates_dropped"]
        over["noise seed"] = "derived per run" if sw.get("per_run_seed") else "the scenario's"
        body = [_kv_table(over)]
        params = {}
        for k, v in (sw.get("grid") or {}).items():
            params[f"grid: {k}"] = v
        rnd = sw.get("random") or {}
        for k, v in rnd.items():
            if k not in ("count", "seed"):
                params[f"random: {k}"] = v
        if rnd:
            params["random: count, seed"] = [rnd.get("count"), rnd.get("seed")]
        for k, v in (sw.get("set") or {}).items():
            params[f"set: {k}"] = v
        if params:
            body.append("<h3>Parameters</h3>" + _kv_table(params))
        sections.append(("sweep", "Sweep", "".join(body)))
    if rows:
        bad = [r for r in rows if r.get("status") != "ok"]
        keys = sw.get("keys") or []
        if bad:
            cols = ["run_id", "index", "scenario_run", *keys, "status", "error"]
            sections.append(("failed", f"Failed or partial runs ({len(bad)})",
                             _table(cols, bad, row_class=lambda r: r.get("status", ""))))
        shown = rows[:MAX_TABLE_ROWS]
        note = (f"<p>First {MAX_TABLE_ROWS} of {len(rows)} rows; all rows are in "
                f"<code>results.csv</code>.</p>" if len(rows) > MAX_TABLE_ROWS else "")
        sections.append(("results", "Results (results.csv)", note + _table(
            columns, shown, row_class=lambda r: r.get("status", "") if r.get("status") != "ok"
            else "")))
    if sw.get("base") is not None:
        sections.append(("scenario", "Base scenario",
                         f"<pre>{_e(_toml_text(sw['base']))}</pre>"))
    return sections


# --------------------------------------------------------------------------------- report
def folder_kind(folder) -> str:
    """What kind of output folder ``folder`` is.

    Parameters
    ----------
    folder : path-like

    Returns
    -------
    str
        ``"sweep"``, ``"backlash"`` or ``"run"``.

    Raises
    ------
    ReportError
        When it holds neither ``summary.json`` nor ``results.csv``/``sweep.json``.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise ReportError(f"{folder}: no such folder")
    if (folder / "results.csv").exists() or (folder / "sweep.json").exists():
        return "sweep"
    summary = folder / "summary.json"
    if summary.exists():
        doc = _load_json(summary)
        runs = doc.get("runs") or []
        if ("play_arcmin" in doc or "play_um" in doc
                or any("gap_crossings" in m or "contact_loss_fraction" in m
                       for m in runs if isinstance(m, dict))):
            return "backlash"
        return "run"
    raise ReportError(f"{folder}: not an output folder of run, backlash or sweep (no "
                      "summary.json, results.csv or sweep.json)")


def _load_json(path: Path) -> dict:
    try:
        doc = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise ReportError(f"{path}: not a readable JSON file ({exc})") from None
    if not isinstance(doc, dict):
        raise ReportError(f"{path}: expected a JSON object")
    return doc


def folder_problems(folder) -> list[str]:
    """What a report of the folder should warn of: a run that did not complete (its manifest
    says so), files that differ from the digests its manifest (or, for a sweep, ``sweep.json``)
    recorded, or that are missing.

    Parameters
    ----------
    folder : path-like

    Returns
    -------
    list of str
        One sentence each (empty: the folder is as it was written).
    """
    from .folder import changed_files, read_manifest

    folder = Path(folder)
    out = []
    manifest = read_manifest(folder)
    if manifest is not None and manifest.get("complete") is False:
        note = manifest.get("note") or "no reason recorded"
        out.append(f"{folder / 'manifest.json'}: the run did not complete ({note})")
    changed = changed_files(folder)
    if changed:
        out.append(f"{folder}: files that no longer match the digests of manifest.json: "
                   + ", ".join(changed))
    sweep = folder / "sweep.json"
    if sweep.is_file() and (folder / "results.csv").is_file():
        try:
            digest = json.loads(sweep.read_text()).get("results_sha256")
        except (OSError, ValueError, AttributeError):
            digest = None
        if digest and _files.sha256(folder / "results.csv") != digest:
            out.append(f"{folder / 'results.csv'}: changed since the sweep wrote it (its digest "
                       "differs from the one in sweep.json)")
    return out


def build_report(folder) -> str:
    """The report of an output folder as one HTML document (a string).

    Parameters
    ----------
    folder : path-like
        An output folder of run, backlash or sweep.

    Returns
    -------
    str
    """
    from .. import __version__

    folder = Path(folder)
    kind = folder_kind(folder)
    sections: list[tuple[str, str, str]] = []
    robot = None
    provenance = None
    unit = "N m"  # the drives' effort unit, as the keys of the files name it
    summary = folder / "summary.json"
    if summary.exists():
        doc = _load_json(summary)
        unit = canonical_document(doc)[1]
        robot = doc.get("robot")
        sections.append(("runs", "Runs (summary.json)", _runs_section(doc, unit)))
        provenance = doc.get("provenance")
        extra = {k: v for k, v in doc.items()
                 if k not in ("robot", "scenario", "runs", "provenance", "claims")}
        if extra:
            sections.append(("fields", "Other fields", _kv_table(extra, headers=True, unit=unit)))
        if isinstance(doc.get("scenario"), dict):
            sections.append(("scenario", "Scenario",
                             _scenario_section(doc["scenario"], folder, unit)))
    if kind == "sweep":
        from ..studies.sweep.results import read_results

        sweep_doc = _load_json(folder / "sweep.json") if (folder / "sweep.json").exists() else None
        results = read_results(folder) if (folder / "results.csv").exists() else None
        if results and unit == "N m":
            unit = canonical_document(dict.fromkeys(results[0]))[1]
        sections = _sweep_sections(folder, sweep_doc, results) + sections
        robot = robot or (sweep_doc or {}).get("robot")
        provenance = (sweep_doc or {}).get("provenance")
    sections.insert(1 if sections else 0, ("figures", "Figures", _figures_section(folder, unit)))
    sections.append(("robot", "Robot", _robot_section(robot)))
    problems = folder_problems(folder)
    if problems:
        items = "".join(f"<li>{_e(p)}</li>" for p in problems)
        sections.insert(0, ("integrity", "This folder is not as it was written",
                            f"<p class='bad'>The report shows the files as they are now.</p>"
                            f"<ul>{items}</ul>"))
    if provenance:
        sections.append(("provenance", "Provenance", _provenance_section(provenance)))

    title = {"run": "experiment", "backlash": "backlash study", "sweep": "parameter sweep"}[kind]
    head = (f"<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            f"<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>antibacklash {_e(title)}: {_e(folder.name)}</title>"
            f"<style>{_CSS}</style></head><body>")
    nav = "".join(f"<a href='#{_e(i)}'>{_e(t)}</a>" for i, t, _ in sections)
    body = [f"<h1>antibacklash {_e(title)}: {_e(folder.name)}</h1>",
            f"<p class='meta'>Output folder <code>{_e(folder)}</code>, report of antibacklash "
            f"{_e(__version__)}. "
            f"{_e(in_effort_units('SI units; errors in mm and mrad, torques in N m.', unit))}</p>",
            f"<nav>{nav}</nav>"]
    body += [f"<section id='{_e(i)}'><h2>{_e(t)}</h2>{content}</section>"
             for i, t, content in sections]
    return head + "".join(body) + "</body></html>\n"


def write_report(folder, out=None) -> Path:
    """Write the report of ``folder`` to ``out`` (default ``folder/report.html``); returns it.
    A report in the folder is added to the folder's manifest, so the next run there removes it.

    Parameters
    ----------
    folder : path-like
    out : path-like, optional
        The HTML file.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    OutputError
        The file cannot be written (the disk is full, the folder read-only).
    """
    from .folder import record

    text = build_report(folder)
    for problem in folder_problems(folder):
        logger.warning("note: %s", problem)
    out = Path(out) if out is not None else Path(folder) / REPORT_NAME
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _files.output_error(out.parent, exc) from None
    _files.write_text(out, text)  # whole or not at all
    root = Path(folder).resolve()
    if out.resolve().parent == root:  # in the folder: one of its run's files (the manifest)
        record(root, out.name)
    return out
