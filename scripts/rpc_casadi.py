#!/usr/bin/env python3
"""An independent formulation of the RPC nonlinear program (thesis §3.2-3.4, Appendix B) in CasADi.

It reads the same JSON instance as the C++ solver (rpc-bench --write-instances), builds the NLP with CasADi's
symbolic expressions (its own automatic derivatives) and solves it with CasADi's IPOPT (nlpsol, MUMPS).

  rpc_casadi.py INSTANCE.json [--repeats R]      solve, print cost, solution and time as JSON
  rpc_casadi.py --compare --bench-bin BIN [--repeats R]
                                                 rpc-bench's instances: our solver's median / p99 next to
                                                 this formulation's, measured in one run, with the ratio

The formulation follows the C++ one term by term (lib/src/rpc/rpc_nlp.h documents it) but shares no code.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import casadi as ca
import numpy as np

INF = 1e20


class Instance:
    def __init__(self, d):
        self.name = d.get("name", "")
        self.L = int(d["num_legs"])
        self.dt = [float(v) for v in d["dt"]]
        self.N = len(self.dt)
        self.contact = [[int(c) for c in row] for row in d["contact"]]
        self.x0 = np.array(d["x0"], dtype=float)
        self.planted = [int(c) for c in d["foot_planted"]]
        self.p_foot0 = np.array(d["p_foot0_W"], dtype=float)
        self.x_ref = np.array(d["x_ref"], dtype=float)
        self.p_foot_ref = np.array(d["p_foot_ref_W"], dtype=float)
        self.f_ref = np.array(d["f_ref_W"], dtype=float)
        w = d["weights"]
        self.Q = np.array(w["Q"], dtype=float)
        self.R_foot = np.array(w["R_foot"], dtype=float)
        self.R_force = np.array(w["R_force"], dtype=float)
        ph = d["physics"]
        self.mass = float(ph["mass"])
        self.I = np.array(ph["inertia_B"], dtype=float)
        self.hip = np.array(ph["hip_B"], dtype=float)
        self.g = float(ph["gravity"])
        self.mu = float(ph["mu"])
        self.fz_min = float(ph["f_z_min"])
        self.fz_max = float(ph["f_z_max"])
        self.tan_beta = float(ph["tan_beta"])
        self.pz_min = float(ph["p_z_min"])
        self.pz_max = float(ph["p_z_max"])
        self.ground = float(ph["ground_z"])
        lim = d.get("limits", {})
        self.rp_max = float(lim.get("roll_pitch_max", math.pi / 2))
        self.vel_max = float(lim.get("vel_max", 10.0))
        self.omega_max = float(lim.get("omega_max", 20.0))
        self.r_max = float(lim.get("r_max", 1.0))


def rot_z(psi):
    c, s = ca.cos(psi), ca.sin(psi)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def build(inst):
    """Returns (nlp dict, bounds dict, initial point, unpack function)."""
    N, L = inst.N, inst.L
    X = [ca.SX.sym("x%d" % k, 12) for k in range(N + 1)]
    Rv = [[ca.SX.sym("r%d_%d" % (k, i), 3) for i in range(L)] for k in range(N)]
    Fv = [[ca.SX.sym("f%d_%d" % (k, i), 3) for i in range(L)] for k in range(N)]
    # Variable order [x_k, r_1 f_1 ... r_L f_L] per segment, then x_N (same as the C++ layout, so solutions
    # compare entry by entry).
    blocks, lbx, ubx, guess = [], [], [], []
    for k in range(N + 1):
        blocks.append(X[k])
        if k == 0:
            lbx += list(inst.x0)
            ubx += list(inst.x0)
            guess += list(inst.x0)
        else:
            lo = [-INF] * 12
            hi = [INF] * 12
            lo[2], hi[2] = inst.pz_min, inst.pz_max
            for j in (3, 4):
                lo[j], hi[j] = -inst.rp_max, inst.rp_max
            for j in (6, 7, 8):
                lo[j], hi[j] = -inst.vel_max, inst.vel_max
            for j in (9, 10, 11):
                lo[j], hi[j] = -inst.omega_max, inst.omega_max
            lbx += lo
            ubx += hi
            guess += list(inst.x_ref[k - 1])
        if k == N:
            break
        p_guess = inst.x0[:3] if k == 0 else inst.x_ref[k - 1][:3]
        for i in range(L):
            blocks += [Rv[k][i], Fv[k][i]]
            if k == 0 and inst.planted[i]:
                r_fix = list(inst.p_foot0[i] - inst.x0[:3])
                lbx += r_fix
                ubx += r_fix
            else:
                lbx += [-inst.r_max] * 3
                ubx += [inst.r_max] * 3
            guess += list(inst.p_foot_ref[k][i] - p_guess)
            if inst.contact[k][i]:
                fxy = inst.mu * inst.fz_max
                lbx += [-fxy, -fxy, inst.fz_min]
                ubx += [fxy, fxy, inst.fz_max]
                guess += list(inst.f_ref[k][i])
            else:
                lbx += [0.0] * 3
                ubx += [0.0] * 3
                guess += [0.0] * 3
    w = ca.vertcat(*blocks)

    # Cost: state regularization on knots 1..N, world foot position and force regularization per segment.
    J = 0
    for k in range(1, N + 1):
        e = X[k] - inst.x_ref[k - 1]
        J += ca.dot(inst.Q * e, e)
    for k in range(N):
        for i in range(L):
            ep = X[k][0:3] + Rv[k][i] - inst.p_foot_ref[k][i]
            ef = Fv[k][i] - inst.f_ref[k][i]
            J += ca.dot(inst.R_foot * ep, ep) + ca.dot(inst.R_force * ef, ef)

    I_inv = np.linalg.inv(inst.I)
    gvec = np.array([0.0, 0.0, -inst.g])
    g, lbg, ubg = [], [], []
    for k in range(N):
        dt = inst.dt[k]
        xk, xn = X[k], X[k + 1]
        p, th, v, om = xk[0:3], xk[3:6], xk[6:9], xk[9:12]
        stance = [i for i in range(L) if inst.contact[k][i]]
        F = ca.SX.zeros(3)
        tau_W = ca.SX.zeros(3)
        for i in stance:
            F += Fv[k][i]
            # Lever arm at the middle of the segment: the foot stays while the CoM moves on, at the
            # velocity of x0 (k = 0) or of the reference (k >= 1), horizontal part (docs/rpc.md).
            vk = inst.x0 if k == 0 else inst.x_ref[k - 1]
            tau_W += ca.cross(Rv[k][i] - 0.5 * dt * np.array([vk[6], vk[7], 0.0]), Fv[k][i])
        acc = F / inst.mass + gvec
        # Simplified orientation dynamics (3.6, 3.8-3.11): Thetaddot = I^-1 R_z(psi)^T sum r x f.
        alpha = ca.mtimes(I_inv, ca.mtimes(rot_z(xk[5]).T, tau_W))
        dyn = ca.vertcat(xn[0:3] - p - dt * v - 0.5 * dt * dt * acc,
                         xn[3:6] - th - dt * om - 0.5 * dt * dt * alpha,
                         xn[6:9] - v - dt * acc,
                         xn[9:12] - om - dt * alpha)
        g.append(dyn)
        lbg += [0.0] * 12
        ubg += [0.0] * 12
        for i in stance:
            r, f = Rv[k][i], Fv[k][i]
            fixed = k == 0 and inst.planted[i]
            if not fixed:
                g.append(p[2] + r[2])  # foot on the ground (3.18)
                lbg.append(inst.ground)
                ubg.append(inst.ground)
                hip_W = ca.mtimes(rot_z(xk[5]), inst.hip[i])
                d = r[0:2] - hip_W[0:2]  # kinematic limit (3.19), horizontal, squared
                g.append(ca.dot(d, d) - (p[2] * inst.tan_beta) ** 2)
                lbg.append(-INF)
                ubg.append(0.0)
            for a in range(2):  # friction pyramid (3.22)
                g.append(f[a] - inst.mu * f[2])
                lbg.append(-INF)
                ubg.append(0.0)
                g.append(f[a] + inst.mu * f[2])
                lbg.append(0.0)
                ubg.append(INF)
            if k + 1 < N and inst.contact[k + 1][i]:  # no slip (3.20), x and y
                pn = xn[0:3] + Rv[k + 1][i]
                pc = p + r
                g.append(pn[0:2] - pc[0:2])
                lbg += [0.0, 0.0]
                ubg += [0.0, 0.0]
    gexpr = ca.vertcat(*g)
    guess = np.minimum(np.maximum(np.array(guess), np.array(lbx)), np.array(ubx))

    def unpack(sol):
        sol = np.asarray(sol).ravel()
        block = 12 + 6 * L
        xs = [list(sol[k * block:k * block + 12]) for k in range(N + 1)]
        rs = [[list(sol[k * block + 12 + 6 * i:k * block + 15 + 6 * i]) for i in range(L)] for k in range(N)]
        fs = [[list(sol[k * block + 15 + 6 * i:k * block + 18 + 6 * i]) for i in range(L)] for k in range(N)]
        return xs, rs, fs

    return ({"x": w, "f": J, "g": gexpr}, {"lbx": lbx, "ubx": ubx, "lbg": lbg, "ubg": ubg}, guess, unpack)


IPOPT_OPTIONS = {
    "ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
    "ipopt.linear_solver": "mumps", "ipopt.tol": 1e-6, "ipopt.acceptable_tol": 1e-4,
    "ipopt.acceptable_iter": 5, "ipopt.mu_strategy": "adaptive", "ipopt.max_iter": 200,
    "ipopt.hessian_approximation": "exact",
}


def solve_instance(inst, repeats=1):
    nlp, bounds, guess, unpack = build(inst)
    solver = ca.nlpsol("rpc", "ipopt", nlp, IPOPT_OPTIONS)
    times, cpu_times = [], []
    sol = None
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.thread_time()
        sol = solver(x0=guess, **bounds)
        cpu_times.append((time.thread_time() - c0) * 1e3)
        times.append((time.perf_counter() - t0) * 1e3)
    stats = solver.stats()
    xs, rs, fs = unpack(sol["x"])
    return {
        "name": inst.name,
        "status": stats.get("return_status", ""),
        "success": bool(stats.get("success", False)),
        "iterations": int(stats.get("iter_count", -1)),
        "cost": float(sol["f"]),
        "median_ms": float(np.median(times)),
        "p99_ms": float(np.percentile(times, 99)),
        "cpu_median_ms": float(np.median(cpu_times)),
        "x": xs, "r_W": rs, "f_W": fs,
    }


def solution_difference(inst, ours, cas):
    """Largest differences between two solutions of one instance: states, stance footsteps [m], forces
    relative to the robot's weight.  Swing footsteps enter no constraint and are compared too (both report the
    optimum p_foot_ref - p)."""
    x_a, x_b = np.array(ours["x"]), np.array(cas["x"])
    r_a, r_b = np.array(ours["r_W"]), np.array(cas["r_W"])
    f_a, f_b = np.array(ours["f_W"]), np.array(cas["f_W"])
    weight = inst.mass * inst.g
    return {"x": float(np.max(np.abs(x_a - x_b))), "r": float(np.max(np.abs(r_a - r_b))),
            "f": float(np.max(np.abs(f_a - f_b)) / weight)}


def relative_cost_difference(a, b):
    return abs(a - b) / max(1.0, abs(b))


def load(path):
    with open(path) as fh:
        return Instance(json.load(fh))


def compare(bench_bin, repeats):
    """rpc-bench's instances solved by both, one after the other in this run: wall median / p99 and the
    median CPU time of the solving thread (steadier than wall time on a shared machine), the ratios
    CasADi / ours, and the agreement of the optima.  Returns 1 when they disagree or a solve failed."""
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([bench_bin, "--write-instances", tmp], check=True, stdout=subprocess.DEVNULL)
        ours = json.loads(subprocess.run([bench_bin, "--json", "--repeats", str(repeats), "--write-solutions", tmp],
                                         check=True, stdout=subprocess.PIPE, text=True).stdout)
        rows = []
        for r in ours:
            inst = load(os.path.join(tmp, r["name"] + ".json"))
            with open(os.path.join(tmp, r["name"] + ".solution.json")) as fh:
                sol = json.load(fh)
            cas = solve_instance(inst, repeats)
            rows.append((r, cas, solution_difference(inst, sol, cas)))
    print("%-19s %4s %8s %8s %8s | %4s %8s %8s %8s | %6s %6s %6s | %8s %8s" % (
        "instance", "iter", "med", "p99", "cpu", "iter", "med", "p99", "cpu", "med", "cpu", "warm", "rel.cost",
        "max|dx|"))
    print("%-19s %31s | %31s | %20s |" % ("[ms]", "cheetah-rpc (IPOPT 3.11, C++)", "CasADi (its IPOPT, SX)",
                                          "ratio CasADi / ours"))
    worst, ok = 0.0, True
    ratios = []
    for r, c, d in rows:
        rel = relative_cost_difference(r["cost"], c["cost"])
        worst = max(worst, rel, d["x"], d["r"], d["f"])
        ok = ok and r["status"] == 0 and c["success"]
        ratios.append(c["cpu_median_ms"] / r["cpu_median_ms"])
        print("%-19s %4d %8.3f %8.3f %8.3f | %4d %8.3f %8.3f %8.3f | %5.2fx %5.2fx %5.2fx | %8.1e %8.1e" % (
            r["name"], r["iterations"], r["median_ms"], r["p99_ms"], r["cpu_median_ms"], c["iterations"],
            c["median_ms"], c["p99_ms"], c["cpu_median_ms"], c["median_ms"] / r["median_ms"], ratios[-1],
            c["median_ms"] / r["warm_median_ms"], rel, d["x"]))
    print("cold start from the references on both sides; cpu = solving thread's CPU time; warm = CasADi's cold "
          "median over our warm re-solve (previous solution and multipliers).  Geometric mean of the cpu ratio: "
          "%.2fx" % float(np.exp(np.mean(np.log(ratios)))))
    return 0 if ok and worst < 1e-4 else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("instance", nargs="?")
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--compare", action="store_true")
    ap.add_argument("--bench-bin")
    a = ap.parse_args()
    if a.repeats < 1:
        ap.error("--repeats must be >= 1")
    if a.compare:
        if not a.bench_bin:
            ap.error("--compare needs --bench-bin")
        return compare(a.bench_bin, max(a.repeats, 20))
    if not a.instance:
        ap.error("an instance file is required")
    try:
        inst = load(a.instance)
    except (OSError, ValueError, KeyError, TypeError) as e:
        print("rpc_casadi: %s: %s" % (a.instance, e), file=sys.stderr)
        return 1
    print(json.dumps(solve_instance(inst, a.repeats)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
