"""Speed of the inverse average-reward programs (mairl.irl), through ``mairl.irl.solve``.

Rows:

1. one traffic-sized problem (81 states, 4 actions, full policy, L1), median over repeats,
   model building included, through ``solve`` with its defaults (up to ``SMALL_STATES``
   states: values eliminated, dense dual simplex), through ``solve(..., method="full")``
   (the sparse program by HiGHS, the path before) and, side by side in the same run,
   through ``solve(..., solver="cvxpy")`` (the dense formulation: explicit ``G^{-1}``,
   cvxpy + Clarabel): a random MDP with 5 successors per row (the issue's
   instance), a traffic-like factored MDP with a decision-list expert, and a random MDP
   (10 successors) with an expert optimal for a planted reward;
2. 1,024 traffic-sized problems through ``solve_per_agent``, serial and with a process pool;
3. windy grid worlds (wind 0.3, 4 actions, lam 0.05) through ``solve`` with its defaults
   (it picks the method: ``result.method`` / ``result.solver``), N = 1,024 .. 10^5, each in
   a fresh subprocess that reports wall time and peak memory (VmHWM, and minus the RSS
   after imports); ``--compare`` adds rows per forced backend and a dense single-inverse
   formulation.

Usage: ``PYTHONPATH=src python benchmarks/irl.py [--quick] [--no-grid] [--compare]
[--sides 32,100]`` (``--no-grid``: rows 1 and 2 only).
Prints a table and writes ``benchmarks/results/irl.json`` (atomically, after every row).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results" / "irl.json"
GRID_LAM = 0.05


# --- instances -------------------------------------------------------------------------


def traffic_like_mdp(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A factored 3^4-state intersection: ``(P (4, 81, 81), decision-list expert (81,))``.

    Phase ``i``'s density level (0 low, 1 medium, 2 high) drops one level with
    probability 0.6 when it is green and rises one level with probability ``q_i`` when
    red; the phases move independently, so a row has at most 16 non-zeros.
    """
    rng = np.random.default_rng(seed)
    arrivals = np.array([0.35, 0.2, 0.15, 0.3]) * rng.uniform(0.7, 1.3, size=4)
    levels = np.array(np.unravel_index(np.arange(81), (3, 3, 3, 3))).T  # (81, 4)
    P = np.zeros((4, 81, 81))
    for a in range(4):
        # per-phase next-level distributions, shape (81, 4, 3)
        move = np.zeros((81, 4, 3))
        for i in range(4):
            lv = levels[:, i]
            if i == a:
                down = np.where(lv > 0, 0.6, 0.0)
                move[np.arange(81), i, np.maximum(lv - 1, 0)] += down
                move[np.arange(81), i, lv] += 1 - down
            else:
                up = np.where(lv < 2, arrivals[i], 0.0)
                move[np.arange(81), i, np.minimum(lv + 1, 2)] += up
                move[np.arange(81), i, lv] += 1 - up
        joint = np.einsum("si,sj,sk,sl->sijkl", *(move[:, i] for i in range(4)))
        P[a] = joint.reshape(81, 81)
    # Decision list in the seed's style: serve a high phase (1, 4, 2, 3), then a medium one.
    expert = np.full(81, 1)
    for level in (1, 2):  # later rules override earlier ones: fill low priority first
        for phase in (2, 1, 3, 0):
            expert[levels[:, phase] == level] = phase
    return P, expert


def random_planted(seed: int) -> tuple[np.ndarray, np.ndarray]:
    from mairl.mdp import policy_iteration, random_mdp

    P, _ = random_mdp(81, 4, seed=seed, branching=10)
    reward = np.random.default_rng(seed).normal(size=81)
    return P, policy_iteration(P, reward).policy


# --- timing helpers --------------------------------------------------------------------


def random_sparse(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A random MDP with 5 successors per row and an expert optimal for a planted reward."""
    from mairl.mdp import policy_iteration, random_mdp

    P, _ = random_mdp(81, 4, seed=seed, branching=5)
    reward = np.random.default_rng(seed).normal(size=81)
    return P, policy_iteration(P, reward).policy


def time_single(P, policy, *, repeats: int, **kw) -> dict:
    """Median wall and CPU ms of ``solve(P, policy, **kw)`` (model building included)."""
    from mairl.irl import solve

    solve(P, policy, **kw)  # warm-up: imports, HiGHS banner
    wall, cpu = [], []
    for _ in range(repeats):
        t, c = time.perf_counter(), time.process_time()
        res = solve(P, policy, **kw)
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return {
        "median_ms": 1e3 * statistics.median(wall),
        "median_cpu_ms": 1e3 * statistics.median(cpu),
        "iterations": res.iterations,
        "objective": res.objective,
        "method": res.method,
        "solver": res.solver,
    }


def time_many(n: int, executor: str) -> dict:
    from mairl.irl import solve_per_agent

    problems = {f"agent{i}": traffic_like_mdp(i) for i in range(n)}
    cpu = _cpu_seconds()
    t = time.perf_counter()
    out = solve_per_agent(problems, executor=executor, n_jobs=2)
    wall = time.perf_counter() - t
    cpu = _cpu_seconds() - cpu
    return {
        "n_problems": len(out),
        "total_s": wall,
        "per_problem_ms": 1e3 * wall / n,
        "cpu_s": cpu,
        "cpu_per_problem_ms": 1e3 * cpu / n,
    }


def _cpu_seconds() -> float:
    """CPU seconds of this process and its reaped children (a process pool's workers are
    reaped when ``solve_per_agent`` closes it): on a shared machine a steadier measure
    than wall time."""
    me = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def time_parts(P, policy, *, repeats: int, lam: float) -> dict:
    """Median CPU ms of each step of one ``solve`` by its default (values eliminated, dense
    dual simplex) and of the sparse program by HiGHS (``method="full"``): the profile of a
    small program."""
    from mairl.irl import solve
    from mairl.irl.dense_simplex import dual_simplex
    from mairl.irl.highs_backend import build_program, solve_program
    from mairl.irl.problem import build_problem
    from mairl.irl.small import DUAL_TOL, PIVOT_TOL, PRIMAL_TOL, _start, solve_dense

    kw = dict(regularizer="l1", lam=lam, eps=0.01, theta_max=1.0)
    family = dict(slack_penalty=np.inf, margin_cap=np.inf, state_weights=None, known_signs=False)
    steps = {
        "build_problem": lambda: build_problem(P, policy),
        "inverse + assemble": lambda: _eliminated_program(problem, lam, family),
        "dense simplex": lambda: _run_kernel(prog),
        "solve_dense (start+simplex+proof)": lambda: solve_dense(prog),
        "solve": lambda: solve(P, policy, lam=lam),
        "full: build_program": lambda: build_program(problem, **kw),
        "full: HiGHS (load+basis+run)": lambda: solve_program(program),
        "full: solve": lambda: solve(P, policy, lam=lam, method="full"),
    }
    problem = build_problem(P, policy)
    prog = _eliminated_program(problem, lam, family)
    program = build_program(problem, **kw)

    def _run_kernel(prog):
        st = _start(prog)
        return dual_simplex(
            st.TD, st.TS, st.d, st.basic, st.slot, st.paired, st.partner, st.cost, st.at_upper,
            prog.lo, prog.hi, 10**6, PRIMAL_TOL, DUAL_TOL, PIVOT_TOL,
        )  # fmt: skip

    out = {}
    for name, step in steps.items():
        step()
        cpu = []
        for _ in range(repeats):
            c = time.process_time()
            step()
            cpu.append(time.process_time() - c)
        out[name] = 1e3 * statistics.median(cpu)
    out["iterations"] = solve(P, policy, lam=lam).iterations
    out["full: iterations"] = solve_program(program).iterations
    return out


def _eliminated_program(problem, lam: float, family: dict):
    from mairl.irl.small import build_dense

    g = -0.99 * problem.p_pi_dense
    g.flat[:: problem.n_states + 1] += 1.0
    H = np.linalg.inv(g)
    return build_dense(problem, H, regularizer="l1", lam=lam, theta_max=1.0, **family)


# HiGHS options tried on the small programs; the defaults stay unless one is faster at the
# same vertex (the paper's program must give the same solution as before).
OPTION_TRIALS: tuple[dict, ...] = (
    {},
    {"presolve": "off"},
    {"simplex_strategy": 1},
    {"simplex_strategy": 4},
    {"simplex_price_strategy": 1},
    {"simplex_dual_edge_weight_strategy": 0},
    {"simplex_dual_edge_weight_strategy": 1},
    {"solver": "ipm"},
)


def time_options(P, policy, *, repeats: int, lam: float) -> list[dict]:
    from mairl.irl.highs_backend import build_program, solve_program
    from mairl.irl.problem import build_problem

    program = build_program(
        build_problem(P, policy), regularizer="l1", lam=lam, eps=0.01, theta_max=1.0
    )
    base = solve_program(program)
    rows = []
    for opts in OPTION_TRIALS:
        cpu = []
        for _ in range(repeats):
            c = time.process_time()
            sol = solve_program(program, opts)
            cpu.append(time.process_time() - c)
        rows.append(
            {
                "options": opts,
                "median_cpu_ms": 1e3 * statistics.median(cpu),
                "iterations": sol.iterations,
                "same_solution": bool(np.array_equal(sol.x, base.x)),
                "relative_objective_difference": abs(sol.objective - base.objective)
                / max(1.0, abs(base.objective)),
            }
        )
    return rows


# --- grid rows, one subprocess each ----------------------------------------------------


def _peak_rss_mb() -> float:
    """Peak resident memory of this process (VmHWM; ru_maxrss survives exec on Linux)."""
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def dense_inverse_solve(P: list, policy: np.ndarray, *, lam: float, eps: float) -> dict:
    """Eq. 18 with an explicit dense ``G^{-1}``: an LP in (theta, t) with dense rows."""
    from scipy.optimize import linprog

    n_actions, n = len(P), P[0].shape[0]
    dense = [m.toarray() for m in P]
    rows = np.arange(n)
    p_pi = np.stack([dense[policy[s]][s] for s in rows])
    g_inv = np.linalg.inv(np.eye(n) - (1 - eps) * p_pi)
    alts = [(policy + j) % n_actions for j in range(1, n_actions)]
    m_blocks = [(p_pi - np.stack([dense[a[s]][s] for s in rows])) @ g_inv for a in alts]
    m = np.vstack(m_blocks)  # (n, n); block j, row s
    t_sel = np.tile(np.eye(n), (n_actions - 1, 1))
    # variables: p (n), q (n), t (n); theta = p - q; rows: t - M theta <= 0
    a_ub = np.hstack([-m, m, t_sel])
    c = np.concatenate([np.full(2 * n, lam), -np.ones(n)])
    bounds = [(0, 1.0)] * (2 * n) + [(0, None)] * n
    res = linprog(c, A_ub=a_ub, b_ub=np.zeros(a_ub.shape[0]), bounds=bounds, method="highs")
    if res.status != 0:
        raise RuntimeError(res.message)
    return {"objective": -float(res.fun), "nnz": int(np.count_nonzero(a_ub))}


def grid_row(side: int, method: str) -> dict:
    """Runs inside a fresh subprocess."""
    import clarabel  # noqa: F401 - load the solvers before the baseline measurement
    import highspy  # noqa: F401
    import scipy.optimize  # noqa: F401

    from mairl.irl import solve
    from mairl.mdp.gridworld import windy_gridworld

    g = windy_gridworld(side, side, wind=0.3)
    base = _peak_rss_mb()
    t, cpu = time.perf_counter(), time.process_time()
    if method == "dense-inverse":
        out = dense_inverse_solve(g.P, g.expert, lam=GRID_LAM, eps=0.01)
    else:
        kw = {
            "auto": {},
            "highs-simplex": {"solver": "highs", "method": "full"},
            "highs-ipm": {"solver": "highs-ipm", "method": "full"},
            "clarabel-full": {"solver": "clarabel", "method": "full"},
            "clarabel-generate": {"solver": "clarabel", "method": "generate"},
        }[method]
        res = solve(g.P, g.expert, lam=GRID_LAM, eps=0.01, **kw)
        out = {
            "objective": res.objective,
            "iterations": res.iterations,
            "chosen": f"{res.method}/{res.solver}/{res.rounds}",
        }
    out["seconds"] = time.perf_counter() - t
    out["cpu_seconds"] = time.process_time() - cpu
    out["peak_rss_mb"] = _peak_rss_mb()
    out["rss_after_imports_mb"] = base
    out["transition_nnz"] = int(sum(m.nnz for m in g.P))
    return out


def run_grid_row(side: int, method: str, timeout: float) -> dict:
    cmd = [sys.executable, __file__, "--grid-row", str(side), method]
    env = dict(os.environ)
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    except subprocess.TimeoutExpired:
        return {"status": f"timeout after {timeout:.0f} s"}
    if proc.returncode != 0:
        return {"status": "error: " + proc.stderr.strip().splitlines()[-1]}
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    out["status"] = "ok"
    return out


# --- main ------------------------------------------------------------------------------


def write_json(data: dict) -> None:
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=RESULTS.parent, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(data, fh, indent=2)
    os.replace(tmp, RESULTS)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats, smaller grids")
    parser.add_argument("--grid-row", nargs=2, metavar=("SIDE", "METHOD"), help=argparse.SUPPRESS)
    parser.add_argument("--compare", action="store_true", help="add rows per forced backend")
    parser.add_argument("--no-grid", action="store_true", help="skip the grid-world rows (3.)")
    parser.add_argument("--sides", help="grid sides, e.g. 32,64,100,317 (the default)")
    parser.add_argument(
        "--timeout", type=float, default=240.0, help="seconds per grid row (x4 for 10^5)"
    )
    args = parser.parse_args(argv)
    if args.grid_row:
        print(json.dumps(grid_row(int(args.grid_row[0]), args.grid_row[1])))
        return 0

    repeats = 10 if args.quick else 40
    load = os.getloadavg()[0]
    data: dict = {
        "cpu_count": os.cpu_count(),
        "load_average_at_start": load,
        "single": [],
        "per_agent": [],
        "grid": [],
    }
    print(f"load average at start: {load:.1f} on {os.cpu_count()} cores (timings are wall clock)")
    print("\n1. one 81-state, 4-action problem, L1, eps 0.01 (build + solve), median ms")
    head = f"{'instance':<30}{'lam':>5}{'solve':>8}{'cpu':>7}{'iters':>6}{'full cpu':>9}"
    print(head + f"{'cvxpy':>9}{'ratio':>7}{'objective':>12}{'rel diff':>10}  chosen")
    for name, maker in (
        ("random 5-successor, planted", random_sparse),
        ("traffic-like, decision list", traffic_like_mdp),
        ("random 10-successor, planted", random_planted),
    ):
        P, pol = maker(0)
        for lam in (1.0, 0.1):
            row = {"instance": name, "lam": lam, **time_single(P, pol, repeats=repeats, lam=lam)}
            full = time_single(P, pol, repeats=max(5, repeats // 4), lam=lam, method="full")
            row["full_median_cpu_ms"] = full["median_cpu_ms"]
            row["full_iterations"] = full["iterations"]
            dense = time_single(P, pol, repeats=max(3, repeats // 8), lam=lam, solver="cvxpy")
            row["cvxpy_median_ms"] = dense["median_ms"]
            row["cvxpy_objective"] = dense["objective"]
            row["speedup"] = dense["median_ms"] / row["median_ms"]
            gap = abs(row["objective"] - dense["objective"]) / max(1.0, abs(dense["objective"]))
            row["relative_difference"] = gap
            data["single"].append(row)
            print(
                f"{name:<30}{lam:>5}{row['median_ms']:>8.2f}{row['median_cpu_ms']:>7.2f}"
                f"{row['iterations']:>6}{row['full_median_cpu_ms']:>9.2f}"
                f"{row['cvxpy_median_ms']:>9.1f}{row['speedup']:>6.0f}x"
                f"{row['objective']:>12.4f}{gap:>10.1e}  {row['method']}/{row['solver']}"
            )
            write_json(data)
    targets = [r for r in data["single"] if not r["instance"].startswith("random 10")]
    worst = max(r["median_ms"] for r in targets)
    worst_cpu = max(r["median_cpu_ms"] for r in targets)
    fewest = min(r["speedup"] for r in targets)
    print(
        f"target rows (5-successor and traffic-like): slowest median {worst:.2f} ms wall, "
        f"{worst_cpu:.2f} ms CPU (target < 3 ms); smallest cvxpy ratio {fewest:.0f}x "
        "(target >= 100x)"
    )

    print("\n1b. where one solve's time goes (random 5-successor, lam 1), median CPU ms")
    P, pol = random_sparse(0)
    parts = time_parts(P, pol, repeats=repeats, lam=1.0)
    data["profile"] = parts
    for key, value in parts.items():
        print(f"  {key:<36}{value:>8.2f}" if "iterations" not in key else f"  {key:<36}{value:>8}")

    print("\n1c. HiGHS options on the same program (traffic-like, lam 1), median cpu ms")
    P, pol = traffic_like_mdp(0)
    data["options"] = time_options(P, pol, repeats=repeats, lam=1.0)
    for row in data["options"]:
        print(
            f"{str(row['options']) or 'defaults':<48}{row['median_cpu_ms']:>8.2f}"
            f"{row['iterations']:>6}  same solution: {row['same_solution']}"
        )
    write_json(data)

    n_many = 256 if args.quick else 1024
    print(f"\n2. {n_many} traffic-like problems through solve_per_agent (lam 1, L1)")
    for executor in ("serial", "process"):
        row = {"executor": executor, **time_many(n_many, executor)}
        data["per_agent"].append(row)
        print(
            f"{executor:<10} total {row['total_s']:7.2f} s "
            f"  {row['per_problem_ms']:6.2f} ms/problem"
            f"   cpu {row['cpu_s']:7.2f} s  {row['cpu_per_problem_ms']:6.2f} ms/problem"
        )
        write_json(data)
    print(f"(target: 1,024 serial < 2 s; {n_many} here)")

    if args.no_grid:
        data["load_average_at_end"] = os.getloadavg()[0]
        write_json(data)
        print(f"\nwrote {RESULTS}")
        return 0
    print(f"\n3. windy grid world, wind 0.3, lam {GRID_LAM}, eps 0.01 (fresh subprocess per row)")
    print(
        f"{'method':<18}{'N':>7}{'seconds':>10}{'cpu s':>9}{'peak MB':>10}{'+MB':>8}"
        f"{'objective':>14}"
        "  chosen (method/solver/rounds)"
    )
    sides = tuple(int(x) for x in args.sides.split(",")) if args.sides else (32, 64, 100, 317)
    if args.quick and not args.sides:
        sides = (32, 64, 100)
    plan = [("auto", s) for s in sides]
    if args.compare:
        for side in (32, 64, 100):
            plan += [(m, side) for m in ("clarabel-full", "highs-ipm", "highs-simplex")]
        plan += [("dense-inverse", s) for s in (16, 32, 45)]
    for method, side in plan:
        if method == "highs-simplex" and side >= 100:
            row = {"status": "skipped: simplex iterations grow ~3.5 N (206 s at N = 10^4)"}
        else:
            row = run_grid_row(side, method, args.timeout * (4 if side > 200 else 1))
        row.update(method=method, n_states=side * side)
        data["grid"].append(row)
        if row["status"] == "ok":
            extra = row["peak_rss_mb"] - row["rss_after_imports_mb"]
            print(
                f"{method:<18}{side * side:>7}{row['seconds']:>10.2f}"
                f"{row.get('cpu_seconds', float('nan')):>9.2f}{row['peak_rss_mb']:>10.0f}"
                f"{extra:>8.0f}{row['objective']:>14.4f}  {row.get('chosen', '')}"
            )
        else:
            print(f"{method:<18}{side * side:>7}{'':>51}  {row['status']}")
        write_json(data)
    data["load_average_at_end"] = os.getloadavg()[0]
    write_json(data)
    print(f"\nwrote {RESULTS}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
