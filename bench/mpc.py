"""Benchmark: the dense QP solvers on the QPs of rovlib.mpc, and control.optimal on the same problem, as ratios.

The QPs are those the nominal model predictive design (`rl.mpc_design`) solves along its own 8 m step on SIRI,
sample time 0.5 s, horizon 46 (46 variables, 230 inequalities, 2 equalities), every linearization of every
sample of the move (the first 40 s), recorded once; the robust design's QPs (48 variables, soft constraints) too.
Each solver solves every recorded QP; the time per QP is the median over five rounds of the total over all the
QPs, divided by their number, the collector off (OSQP and Clarabel, which take tens of milliseconds per QP, on
every eighth QP). Each solver's optimum is compared with DAQP's. The candidates
are DAQP (the library's, pinned), quadprog, OSQP and Clarabel; those not installed are reported as missing
(install them outside the project, e.g. ``pip install --target /tmp/qpbench quadprog==0.1.14 osqp==1.1.3
clarabel==0.11.1`` and set ``QPBENCH=/tmp/qpbench``). `control.optimal.solve_ocp` (SLSQP on the shooting problem)
is timed on the first sample's QP posed as in tests/test_mpc.py, one linearization, the horizon cut to 20 to keep it
under a minute. Run: .venv/bin/python bench/mpc.py.

``.venv/bin/python bench/mpc.py node [SIRI-robust ...]`` measures the static labs' JavaScript law instead
(weblab/mpc.js with weblab/qp.js, in Node, by bench/mpc_node.mjs): one whole run per vehicle and design (the
book's designs, an 8 m step, 60 s), its QPs and the time per QP, beside rovlib's run (`rl.simulate`, DAQP) and
DAQP's time per QP on the same run's QPs.
"""

from __future__ import annotations

import gc
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

if os.environ.get("QPBENCH"):
    sys.path.append(os.environ["QPBENCH"])

import rovlib as rl  # noqa: E402
import rovlib.mpc as mpc  # noqa: E402

ROUNDS = 5
SUBSET = 8


def record(design, t_final=40.0):
    problems = []
    original = mpc.solve_qp

    def recording(problem):
        problems.append(problem)
        return original(problem)

    mpc.solve_qp = recording
    try:
        rl.simulate(design.model, design, rl.step(8.0), t_final)
    finally:
        mpc.solve_qp = original
    return problems


def daqp_solve(p):
    return mpc.solve_qp(p)[0]


def quadprog_solve(p):
    import quadprog

    C = np.vstack([p.E, -p.A]).T
    b = np.concatenate([p.e, -p.b])
    return quadprog.solve_qp(p.H, -p.f, C, b, len(p.e))[0]


def osqp_solve(p):
    import osqp
    from scipy import sparse

    A = sparse.csc_matrix(np.vstack([p.E, p.A]))
    lower = np.concatenate([p.e, np.full(len(p.b), -np.inf)])
    upper = np.concatenate([p.e, p.b])
    solver = osqp.OSQP()
    solver.setup(sparse.csc_matrix(np.triu(p.H)), p.f, A, lower, upper, verbose=False, eps_abs=1e-7, eps_rel=1e-7,
                 max_iter=50_000, polishing=True)
    return solver.solve().x


def clarabel_solve(p):
    import clarabel
    from scipy import sparse

    A = sparse.csc_matrix(np.vstack([p.E, p.A]))
    b = np.concatenate([p.e, p.b])
    cones = ([clarabel.ZeroConeT(len(p.e))] if len(p.e) else []) + [clarabel.NonnegativeConeT(len(p.b))]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    return np.asarray(clarabel.DefaultSolver(sparse.csc_matrix(np.triu(p.H)), p.f, A, b, cones, settings).solve().x)


SOLVERS = {"DAQP 0.11.0 (MIT)": ("daqp", daqp_solve), "quadprog 0.1.14 (GPL-2)": ("quadprog", quadprog_solve),
           "OSQP 1.1.3 (Apache-2)": ("osqp", osqp_solve), "Clarabel 0.11.1 (Apache-2)": ("clarabel", clarabel_solve)}


def per_qp(solve, problems):
    times = []
    for _ in range(ROUNDS):
        gc.collect()
        gc.disable()
        start = time.perf_counter()
        for p in problems:
            solve(p)
        times.append((time.perf_counter() - start) / len(problems))
        gc.enable()
    return statistics.median(times)


def control_optimal_seconds(N=20):
    import control as ct
    import control.optimal as opt
    from scipy.optimize import LinearConstraint

    vehicle, T, r = rl.SIRI, 0.5, 8.0
    design = mpc.ModelPredictive(vehicle, T, N, False, 0.0, 0.0, overshoot_allowance=0.016)
    m, c, umax, wmax = vehicle.mass, vehicle.drag, vehicle.thrust_max, vehicle.speed_max
    sys_ = ct.ss([[1.0, T], [0.0, 1.0]], [[T * T / 2], [T]], np.eye(2), 0.0, dt=T)
    constraints = [(LinearConstraint, np.array([[0.0, 0.0, m]]), [-umax], [umax]),
                   (LinearConstraint, np.array([[0.0, 1.0, 0.0]]), [-wmax], [wmax]),
                   (LinearConstraint, np.array([[1.0, 0.0, 0.0]]), [-np.inf], [r + 0.016])]
    cost = opt.quadratic_cost(sys_, np.diag([1.0, 0.0]), [[design.effort_weight]], x0=[r, 0.0], u0=0.0)
    terminal = [opt.state_range_constraint(sys_, [r, 0.0], [r, 0.0])]
    start = time.perf_counter()
    result = opt.solve_ocp(sys_, np.arange(N + 1) * T, [0.0, 0.0], cost, constraints, terminal_constraints=terminal,
                           initial_guess=np.zeros((1, N + 1)))
    seconds = time.perf_counter() - start
    qp = design.problem(0.0, 0.0, r)
    start = time.perf_counter()
    for _ in range(20):
        x = mpc.solve_qp(qp)[0]
    daqp_seconds = (time.perf_counter() - start) / 20
    return seconds, daqp_seconds, result.success, float(np.max(np.abs(result.inputs[0, :N] - x)))


def main() -> None:
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    for robust in (False, True):
        design = rl.mpc_design(rl.SIRI, robust=robust)
        problems = record(design)
        n, rows = problems[0].H.shape[0], problems[0].A.shape[0] + problems[0].E.shape[0]
        print(f"\n{'robust' if robust else 'nominal'} design: {len(problems)} QPs of {n} variables, {rows} "
              f"constraints ({mpc.ITERATIONS} per sample)")
        reference = [daqp_solve(p) for p in problems]
        base = None
        for label, (module, solve) in SOLVERS.items():
            try:
                __import__(module)
            except ImportError:
                print(f"  {label:28s} not installed")
                continue
            # the first-order and interior-point solvers take tens of ms each: every SUBSET-th QP
            seconds = per_qp(solve, problems if module in ("daqp", "quadprog") else problems[::SUBSET])
            base = base or seconds
            gap = max(float(np.max(np.abs(solve(p) - x))) for p, x in zip(problems[::40], reference[::40]))
            print(f"  {label:28s} {1e3 * seconds:8.3f} ms per QP  {seconds / base:6.1f}x DAQP   "
                  f"{1e3 * seconds * mpc.ITERATIONS:7.2f} ms per sample   max |x - x_DAQP| {gap:.1e} m/s^2")
    seconds, daqp_seconds, success, gap = control_optimal_seconds()
    print(f"\ncontrol.optimal.solve_ocp (SLSQP), first sample, horizon 20: {seconds:.2f} s, "
          f"{seconds / daqp_seconds:.0f}x DAQP's {1e3 * daqp_seconds:.3f} ms on the same QP; success {success}, "
          f"max |v - v_DAQP| {gap:.1e} m/s^2")


def node_main(designs=(), t_final: float = 60.0) -> None:
    """The JavaScript law in Node against rovlib's run and DAQP, per vehicle and design (all six, or those named
    like ``SIRI-robust``)."""
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    script = Path(__file__).with_name("mpc_node.mjs")
    lines = subprocess.run(["node", str(script), str(t_final), *designs], check=True, capture_output=True,
                           text=True).stdout
    print(f"{'design':14s} {'N':>4s} {'Node run':>10s} {'QPs':>5s} {'Node/QP':>9s} {'longest sample':>15s} "
          f"{'rovlib run':>11s} {'DAQP/QP':>8s} {'JS/DAQP':>8s}")
    for line in lines.splitlines():
        node = json.loads(line)
        name, kind = node["design"].split("-")
        design = rl.mpc_design(getattr(rl, name), robust=kind == "robust")
        start = time.perf_counter()
        problems = record(design, t_final)
        python_run = time.perf_counter() - start
        daqp = per_qp(mpc.solve_qp, problems)
        print(f"{node['design']:14s} {design.horizon:4d} {node['run_ms'] / 1e3:9.2f}s {node['qps']:5d} "
              f"{node['ms_per_qp']:7.2f}ms {node['longest_sample_ms']:13.0f}ms {python_run:10.2f}s "
              f"{1e3 * daqp:6.3f}ms {node['ms_per_qp'] / (1e3 * daqp):7.0f}x")


if __name__ == "__main__":
    if sys.argv[1:2] == ["node"]:
        node_main(sys.argv[2:])
    else:
        main()
