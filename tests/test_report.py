"""The HTML report of run, backlash and sweep output folders: self-contained and parseable."""

import base64
import json
import logging
import shutil
from html.parser import HTMLParser

import pytest

from antibacklash.cli import main
from antibacklash.reporting import run_experiment
from antibacklash.reporting.report import ReportError, build_report, folder_kind, write_report
from antibacklash.scenario import scenario_from_dict

SCENARIO = {"duration": 0.05, "runs": [{"type": "idc", "antibacklash": "none"},
                                       {"type": "idc", "antibacklash": "optimal"}]}


class _Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.sections, self.tables, self.links = [], [], 0, []
        self.stack = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag not in ("meta", "img", "br"):
            self.stack.append(tag)
        if tag == "img":
            self.images.append(a["src"])
        elif tag == "section":
            self.sections.append(a["id"])
        elif tag == "table":
            self.tables += 1
        elif tag in ("link", "script"):
            self.links.append(tag)

    def handle_endtag(self, tag):
        assert self.stack and self.stack[-1] == tag, f"unbalanced </{tag}>"
        self.stack.pop()


def _parse(text):
    page = _Page()
    page.feed(text)
    page.close()
    assert not page.stack and not page.links  # balanced, no external resources or scripts
    for src in page.images:
        head, data = src.split(",", 1)
        assert head in ("data:image/png;base64", "data:image/gif;base64")
        raw = base64.b64decode(data, validate=True)
        assert raw[:8] == b"\x89PNG\r\n\x1a\n" or raw[:6] == b"GIF89a"
    return page


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    run_experiment(scenario_from_dict(SCENARIO), out, log=lambda text: None)
    return out


@pytest.mark.slow
def test_report_of_a_run_folder(run_folder):
    path = write_report(run_folder)
    assert path == run_folder / "report.html"
    page = _parse(path.read_text())
    pngs = list(run_folder.glob("*.png"))
    assert len(page.images) == len(pngs) + 1  # every figure and the robot drawing
    assert {"runs", "figures", "scenario", "robot"} <= set(page.sections)
    text = path.read_text()
    assert "max_error_xy_mm" in text and "4-RRR" in text and "claims" in text


@pytest.mark.slow
def test_report_of_a_backlash_folder(run_folder, tmp_path):
    folder = tmp_path / "backlash"
    shutil.copytree(run_folder, folder)
    (folder / "report.html").unlink(missing_ok=True)
    doc = json.loads((folder / "summary.json").read_text())
    doc["play_arcmin"] = 3.0
    for m in doc["runs"]:
        m.update(contact_loss_fraction=[0.1, 0.0, 0.2, 0.0], gap_crossings=[4, 0, 2, 1])
    (folder / "summary.json").write_text(json.dumps(doc))
    assert folder_kind(folder) == "backlash"
    text = build_report(folder)
    _parse(text)
    assert "backlash study" in text
    assert "gap crossings per drive" in text and "play [arcmin]" in text  # readable, with units


@pytest.mark.slow
def test_report_of_a_sweep_folder(tmp_path):
    distributed = pytest.importorskip("distributed")
    from antibacklash.reporting import write_sweep_figure
    from antibacklash.studies.sweep import run_sweep, sweep_from_dict

    sweep = sweep_from_dict({"scenario": {"duration": 0.05, "controller": {"type": "idc"}},
                             "grid": {"rl_margin": [0.5, 1.0], "path.radius": [0.08, 0.6]}})
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=":0", silence_logs=logging.ERROR) as cluster, \
            distributed.Client(cluster) as client:
        write_sweep_figure(run_sweep(sweep, tmp_path, client=client, progress=False), sweep)
    assert folder_kind(tmp_path) == "sweep"
    assert main(["report", str(tmp_path), "--out", str(tmp_path / "r.html")]) == 0
    page = _parse((tmp_path / "r.html").read_text())
    assert len(page.images) == 2  # sweep.png and the robot
    assert {"sweep", "figures", "failed", "results", "scenario", "robot"} <= set(page.sections)
    assert "unreachable" in (tmp_path / "r.html").read_text()


def test_report_of_an_empty_folder(tmp_path, capsys):
    with pytest.raises(ReportError, match="not an output folder"):
        write_report(tmp_path)
    assert main(["report", str(tmp_path / "missing")]) == 2
    assert "no such folder" in capsys.readouterr().err
