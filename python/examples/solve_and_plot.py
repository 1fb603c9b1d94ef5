#!/usr/bin/env python3
"""Solves one RPC instance with the cheetahrpc package and plots the plan: the CoM path and the planned
footsteps seen from above, the CoM height, and the ground reaction forces per leg.

  build/bin/rpc-bench --write-instances /tmp/inst
  python3 python/examples/solve_and_plot.py /tmp/inst/trot_1mps.json --out trot.png

Headless use: MPLBACKEND=Agg (the default here when no display is set)."""
import argparse
import os
import sys

import numpy as np

if not os.environ.get("DISPLAY") and not os.environ.get("MPLBACKEND"):
    os.environ["MPLBACKEND"] = "Agg"
import matplotlib.pyplot as plt  # noqa: E402

import cheetahrpc  # noqa: E402

LEG_COLOURS = ["tab:red", "tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:gray"]


def plot_plan(plan, title, legs, out_path):
    t = plan.times - plan.t_start
    t_seg = t[:-1]
    com = plan.com
    feet = plan.footstep_positions  # (N, F, 3) world
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))

    ax = axes[0]
    ax.plot(com[:, 0], com[:, 1], "k.-", label="CoM path")
    ax.plot(com[0, 0], com[0, 1], "ko", markersize=8, fillstyle="none", label="CoM at t = 0")
    for i in range(plan.num_legs):
        stance = plan.contact[:, i]
        if stance.any():
            ax.plot(feet[stance, i, 0], feet[stance, i, 1], "x", color=LEG_COLOURS[i % 8], markersize=8,
                    label=f"{legs[i]} footsteps (stance)")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("top view")
    ax.axis("equal")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")

    ax = axes[1]
    ax.plot(t, com[:, 2], "k.-", label="CoM height z")
    ax.set_xlabel("time from plan start [s]")
    ax.set_ylabel("z [m]")
    ax.set_title("CoM height")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)

    ax = axes[2]
    for i in range(plan.num_legs):
        fz = np.where(plan.contact[:, i], plan.forces[:, i, 2], 0.0)
        ax.step(np.append(t_seg, t[-1]), np.append(fz, fz[-1]), where="post", color=LEG_COLOURS[i % 8],
                label=f"{legs[i]} f_z")
    total = np.where(plan.contact, plan.forces[:, :, 2], 0.0).sum(axis=1)
    ax.step(np.append(t_seg, t[-1]), np.append(total, total[-1]), where="post", color="k", linestyle="--",
            label="sum f_z")
    ax.set_xlabel("time from plan start [s]")
    ax.set_ylabel("vertical ground reaction force [N]")
    ax.set_title("forces")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)

    fig.suptitle(f"{title}: status {plan.status}, {plan.iterations} iterations, cost {plan.cost:.4g}")
    fig.tight_layout()
    fig.savefig(out_path, dpi=100)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("instance", help="an instance file from rpc-bench --write-instances DIR")
    ap.add_argument("--out", default="solve_and_plot.png", help="PNG to write (default: %(default)s)")
    a = ap.parse_args(argv)
    try:
        inst = cheetahrpc.load_instance(a.instance)
        plan = cheetahrpc.solve_instance_file(a.instance)
    except cheetahrpc.SolverError as e:
        print(f"solve_and_plot: {e} (plotting the unconverged plan)", file=sys.stderr)
        plan = e.plan
    except cheetahrpc.CheetahError as e:
        print(f"solve_and_plot: {e}", file=sys.stderr)
        return 1
    legs = ["FR", "FL", "BR", "BL"] if plan.num_legs == 4 else [f"leg {i}" for i in range(plan.num_legs)]
    plot_plan(plan, inst.get("name") or os.path.basename(a.instance), legs, a.out)
    print(f"wrote {a.out}: {plan}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
