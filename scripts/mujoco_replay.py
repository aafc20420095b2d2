#!/usr/bin/env python3
"""Replays a trajopt run's torques on the MuJoCo Menagerie FR3 v2 and prints how far the simulated
arm ends from the plan: does the plan's feed-forward torque make the planned motion on the robot
as MuJoCo models it?

    trajopt solve problems/fr3v2_pick_place_rigid.toml -o out/rigid --set output.sample_period=0.001
    /work/venv/bin/python scripts/mujoco_replay.py out/rigid

Needs `mujoco` (tested with 4.1.0) and numpy. Not part of `cargo test`.

The model is read in place (default `../shared/robots/menagerie/fr3v2.xml` beside the repository,
or beside its parent for a git worktree; `--model` for another copy; nothing is copied). Its meshes are not needed: mesh geoms of bodies
with an explicit `<inertial>` weigh nothing in MuJoCo, so they are deleted before compiling, with
the actuators (the arm is driven by `qfrc_applied` alone). Gravity is the model's
(0, 0, −9.81), contacts are disabled (the replay measures the dynamics, not collisions), and
`frictionloss` is set to zero, since trajopt does not model joint friction (`--keep-friction`
keeps it). The joint damping is the Menagerie's (0.003 N·m·s/rad on every joint, as in
robots/fr3v2.xml) unless `--damping` sets another.

From trajectory.csv's first row (q, q̇), MuJoCo's RK4 integrator runs `--substeps` steps per
sample interval; the applied torque is trajectory.csv's τ on a first-order hold between samples,
held at its value at each substep's midpoint. Printed: the sample period, the end-state drift
max |q − q_plan| (rad) and max |q̇ − q̇_plan| (rad/s) at t_f, and the largest |q − q_plan| over
the samples. Exits 1 if the file cannot be used.
"""

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
# ../shared beside the repository (or beside the worktrees' directory, for a git worktree).
CANDIDATES = [d / "shared" / "robots" / "menagerie" / "fr3v2.xml" for d in (REPO.parent, REPO.parent.parent)]
DEFAULT_MODEL = next((c for c in CANDIDATES if c.exists()), CANDIDATES[0])


def read_trajectory(run):
    """time (T,), joint names, q, q̇, τ (T × n) from run/trajectory.csv."""
    path = Path(run) / "trajectory.csv"
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    names = [h[2:] for h in header if h.startswith("q_")]
    col = {h: i for i, h in enumerate(header)}
    pick = lambda prefix: data[:, [col[prefix + n] for n in names]]
    return data[:, col["time"]], names, pick("q_"), pick("qd_"), pick("tau_")


def compile_model(path, keep_friction, damping):
    """The Menagerie model without actuators and weightless meshes, ready for the replay."""
    import mujoco

    spec = mujoco.MjSpec.from_file(str(path))
    for body in spec.bodies:
        for g in list(body.geoms):
            if g.type == mujoco.mjtGeom.mjGEOM_MESH:
                if not body.explicitinertial:
                    sys.exit(f"{path}: body {body.name} weighs its mesh {g.meshname}, which is not here")
                spec.delete(g)
    for mesh in list(spec.meshes):
        spec.delete(mesh)
    for group in (spec.actuators, spec.keys):
        for item in list(group):
            spec.delete(item)
    model = spec.compile()
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    if not keep_friction:
        model.dof_frictionloss[:] = 0.0
    if damping is not None:
        model.dof_damping[:] = damping
    return model


def replay(model, time, names, q, qd, tau, substeps):
    """Drift of the replay: (end |Δq|, end |Δq̇|, max over samples |Δq|)."""
    import mujoco

    data = mujoco.MjData(model)
    qadr = [model.jnt_qposadr[model.joint(n).id] for n in names]
    vadr = [model.jnt_dofadr[model.joint(n).id] for n in names]
    data.qpos[qadr], data.qvel[vadr] = q[0], qd[0]
    worst = 0.0
    for i in range(len(time) - 1):
        dt = (time[i + 1] - time[i]) / substeps
        model.opt.timestep = dt
        for s in range(substeps):
            u = (s + 0.5) / substeps
            data.qfrc_applied[:] = 0.0
            data.qfrc_applied[vadr] = (1.0 - u) * tau[i] + u * tau[i + 1]
            mujoco.mj_step(model, data)
        worst = max(worst, np.abs(data.qpos[qadr] - q[i + 1]).max())
    return (
        np.abs(data.qpos[qadr] - q[-1]).max(),
        np.abs(data.qvel[vadr] - qd[-1]).max(),
        worst,
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", help="a trajopt output directory (holding trajectory.csv)")
    parser.add_argument("--model", default=str(DEFAULT_MODEL), help="the Menagerie fr3v2.xml")
    parser.add_argument("--substeps", type=int, default=10, help="RK4 steps per sample interval")
    parser.add_argument("--keep-friction", action="store_true", help="keep the joints' frictionloss")
    parser.add_argument("--damping", type=float, help="joint damping (N·m·s/rad) for every joint")
    args = parser.parse_args()
    if not Path(args.model).exists():
        sys.exit(f"{args.model}: no such file (give --model PATH to the Menagerie fr3v2.xml)")
    time, names, q, qd, tau = read_trajectory(args.run)
    model = compile_model(args.model, args.keep_friction, args.damping)
    end_q, end_qd, worst_q = replay(model, time, names, q, qd, tau, args.substeps)
    period = np.median(np.diff(time))
    print(
        f"sample period {period:.4g} s, {len(time)} samples, {args.substeps} RK4 substeps, "
        f"damping {model.dof_damping[0]:g}: end drift |q| {end_q:.3e} rad, |qd| {end_qd:.3e} rad/s; "
        f"max |q| drift over the samples {worst_q:.3e} rad"
    )


if __name__ == "__main__":
    main()
