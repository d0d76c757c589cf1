"""The section-3 trade-off: how much tracking GPC's box-constrained QP pays for each margin.

On the 3-RRR robot in a vertical plane of ``examples/section3.toml`` (no redundant drive), GPC
``"qp"`` keeps every drive's sign with the margin ``r`` by changing the motion. For margins from
0.05 N m (little more than the sign) to 2 N m this prints, per margin, the tracking of GPC ``"qp"`` against GPC and
IDC ``"none"`` (which do not depend on the margin), the sign changes and the peak torque, and draws
``tradeoff.png`` (max tracking error against the margin).

Run from the repository root: ``python examples/section3_tradeoff.py [--out out/section3]``.
"""

from __future__ import annotations

import argparse
import tomllib
import warnings
from pathlib import Path

import matplotlib.pyplot as plt

from antibacklash.scenario import scenario_from_dict

HERE = Path(__file__).resolve().parent
MARGINS = (0.05, 0.1, 0.25, 0.5, 1.0, 1.5, 2.0)  # N m


def run(margin: float, spec: dict) -> dict:
    doc = tomllib.loads((HERE / "section3.toml").read_text())
    # rl = margin * the pattern the torques keep longest
    doc["rl_margin"] = margin
    scenario = scenario_from_dict(doc, source="section3.toml", base_dir=HERE)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return scenario.simulate(spec).metrics()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/section3", help="folder for tradeoff.png")
    out = Path(ap.parse_args().out)
    out.mkdir(parents=True, exist_ok=True)
    idc = run(0.5, {"type": "idc", "antibacklash": "none"})
    gpc = run(0.5, {"type": "gpc", "antibacklash": "none"})
    print(f"without antibacklash: IDC max e_xy {idc['max_error_xy_mm']:.4f} mm, GPC "
          f"{gpc['max_error_xy_mm']:.4f} mm, sign changes {gpc['sign_changes']}")
    print("margin [N m] | GPC qp max e_xy [mm] | rms e_xy [mm] | max e_psi [mrad] | x GPC none | "
          "sign changes | peak torque [N m]")
    rows = []
    for r in MARGINS:
        m = run(r, {"type": "gpc", "antibacklash": "qp"})
        rows.append((r, m))
        print(f"{r:12.2f} | {m['max_error_xy_mm']:20.4f} | {m['rms_error_xy_mm']:13.4f} | "
              f"{m['max_error_psi_mrad']:16.3f} | {m['max_error_xy_mm'] / gpc['max_error_xy_mm']:10.1f} | "
              f"{str(m['sign_changes']):12s} | {max(m['peak_torque_nm']):.1f}"
              + ("  (stopped early)" if m.get("partial") else ""))
    fig, ax = plt.subplots(figsize=(6.0, 3.8), layout="constrained")
    ax.plot([r for r, _ in rows], [m["max_error_xy_mm"] for _, m in rows], "o-",
            label='GPC "qp" (keeps every sign)')
    ax.axhline(gpc["max_error_xy_mm"], color="C1", ls="--", label='GPC "none"')
    ax.axhline(idc["max_error_xy_mm"], color="C2", ls=":", label='IDC "none"')
    ax.set_yscale("log")
    ax.set_xlabel("margin $r$ [N m]")
    ax.set_ylabel(r"max $|e_{xy}|$ [mm]")
    ax.set_title("3-RRR without redundancy: tracking paid for the sign")
    ax.legend(loc="center right", fontsize=8)
    fig.savefig(out / "tradeoff.png", dpi=150)
    print(f"wrote {out / 'tradeoff.png'}")


if __name__ == "__main__":
    main()
