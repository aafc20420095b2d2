#!/usr/bin/env python3
"""Sweep the reference problem's obstacle radius through the trajopt CLI and plot the result.

Runs `trajopt sweep … --json` (JSON Lines: one summary.json per run, in grid order), reads the
lines with pandas, and plots the minimum time and the obstacle clearance against the radius.
Needs pandas and matplotlib; `trajopt` on PATH (`cargo install --locked --path .`) or
TRAJOPT=target/release/trajopt. Run from the repository root:

    python3 examples/sweep_plot.py                 # writes out/sweep_plot.png
    TRAJOPT=target/release/trajopt python3 examples/sweep_plot.py --radii 0.03,0.05,0.07 -j 2

Not run by `cargo test` (it needs Python packages the Rust tests do not).
"""

import argparse
import io
import os
import subprocess

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--problem", default="problems/fr3v2_pick_place.toml")
    parser.add_argument("--radii", default="0.03,0.04,0.05,0.055,0.06,0.07")
    parser.add_argument("-j", "--jobs", default="2")
    parser.add_argument("-o", "--out", default="out/sweep_plot.png")
    args = parser.parse_args()

    trajopt = os.environ.get("TRAJOPT", "trajopt")
    run = subprocess.run(
        [trajopt, "sweep", args.problem, "--grid", f"obstacles.0.radius={args.radii}",
         "-j", args.jobs, "--json", "--quiet", "--no-html", "-o", "out/sweep_plot"],
        capture_output=True, text=True, check=False,
    )
    # Exit code 1: some run did not converge or verify; its line is still there.
    if run.returncode not in (0, 1):
        raise SystemExit(f"trajopt sweep failed ({run.returncode}):\n{run.stderr}")

    runs = pd.read_json(io.StringIO(run.stdout), lines=True)
    runs["radius"] = [float(o[0].split("=")[1]) for o in runs["overrides"]]
    # The obstacle check's value is the largest violation (negative: the clearance kept), m.
    runs["clearance"] = [-c["obstacle:ball"]["value"] for c in runs["checks"]]
    print(runs[["radius", "status", "iterations", "final_time", "verified", "clearance"]])

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6, 5))
    for verified, marker in ((True, "o"), (False, "x")):
        part = runs[runs["verified"] == verified]
        top.plot(part["radius"], part["final_time"], marker, label=f"verified {verified}")
    top.set_ylabel("minimum time (s)")
    top.legend()
    bottom.plot(runs["radius"], runs["clearance"] * 1e3, "o-")
    bottom.set_ylabel("obstacle clearance (mm)")
    bottom.set_xlabel("obstacle radius (m)")
    fig.suptitle(runs["problem"].iloc[0])
    fig.tight_layout()
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
