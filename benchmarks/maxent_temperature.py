"""How the learned reward's soft policy relates to a Boltzmann controller's temperature.

``solve_maxent`` fits the expert as the soft-optimal policy of ``theta`` at temperature 1:
``pi(a | s) ~ exp(theta(s) + P_a(s) h_soft)``, ``h_soft`` the soft bias (future entropy
included). A Boltzmann controller (the project's H-learner) acts on the *hard* average-reward
values instead: ``pi_T(a | s) ~ exp((theta(s) + P_a(s) h) / T)``, ``h`` the bias of relative
value iteration. For each benchmark cell this script fits ``theta`` on the estimated model (the
restart-repaired one, for both) and
reports, over the demonstrated pairs: the mean log-likelihood of the fitted soft policy; that
of the Boltzmann controller at ``T = 1``; the temperature ``T*`` that maximises the Boltzmann
controller's likelihood and its value; and the mean total-variation distance between the soft
policy and the Boltzmann policy at ``T = 1`` and at ``T*``.

    PYTHONPATH=src python benchmarks/maxent_temperature.py [--seeds 3]

Prints a table and writes ``benchmarks/results/maxent_temperature.json`` atomically.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402

import numpy as np  # noqa: E402
from scipy.optimize import minimize_scalar  # noqa: E402

from mairl.comparison.demos import make_demo_data  # noqa: E402
from mairl.comparison.runner import MDP_FACTORIES, write_json  # noqa: E402
from mairl.irl import solve_maxent  # noqa: E402
from mairl.mdp import policy_iteration, relative_value_iteration  # noqa: E402
from mairl.mdp.soft_average_reward import SoftModel, logsumexp_rows  # noqa: E402

RESULTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results")
CELLS = (("gridworld5", 1000), ("garnet50", 1000), ("objectworld10", 1000), ("attention2x4", 1000))


def boltzmann(q: np.ndarray, temperature: float) -> np.ndarray:
    z = q / temperature
    return np.exp(z - logsumexp_rows(z)[:, None])


def measure(name: str, n_demos: int, seed: int) -> dict:
    mdp = MDP_FACTORIES[name](seed)
    expert = policy_iteration(mdp.P, mdp.reward).policy
    data = make_demo_data(mdp.P, expert, n_demos, seed=seed)
    s, a = data.expert.states, data.expert.actions
    res = solve_maxent(data.model.P, s, a)
    # hard values of the learned reward on the model the IRL used (restart rows where the
    # estimate is multichain), as an H-learner planning on that model would have them
    counts = np.bincount(s, minlength=mdp.n_states).astype(np.float64)
    model = SoftModel.create(data.model.P, restart=counts).transitions()
    q_hard = relative_value_iteration(model, res.theta).q
    visited = np.unique(s)

    def loglik(temperature: float) -> float:
        return float(np.mean(np.log(boltzmann(q_hard, temperature)[s, a])))

    best = minimize_scalar(lambda t: -loglik(t), bounds=(1e-3, 1e2), method="bounded")
    t_star = float(best.x)

    def tv(temperature: float) -> float:
        diff = np.abs(boltzmann(q_hard, temperature) - res.policy)[visited]
        return float(0.5 * diff.sum(axis=1).mean())

    return {
        "mdp": name,
        "n_demos": n_demos,
        "seed": seed,
        "soft_loglik": res.log_likelihood,
        "boltzmann_T1_loglik": loglik(1.0),
        "best_T": t_star,
        "boltzmann_best_loglik": loglik(t_star),
        "tv_T1": tv(1.0),
        "tv_best": tv(t_star),
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args()
    rows = [measure(name, n, seed) for name, n in CELLS for seed in range(args.seeds)]
    print(
        "| MDP | demos | seed | soft policy loglik | Boltzmann T=1 loglik | best T | "
        "Boltzmann best-T loglik | TV(soft, T=1) | TV(soft, best T) |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(
            f"| {r['mdp']} | {r['n_demos']} | {r['seed']} | {r['soft_loglik']:.4f} | "
            f"{r['boltzmann_T1_loglik']:.4f} | {r['best_T']:.3f} | "
            f"{r['boltzmann_best_loglik']:.4f} | {r['tv_T1']:.4f} | {r['tv_best']:.4f} |"
        )
    write_json({"rows": rows}, os.path.join(RESULTS, "maxent_temperature.json"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
