"""Small valid files of every kind mairl reads, written once per session (fixture ``files``)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest


@dataclass(frozen=True)
class Files:
    root: Path
    demos: Path  # Parquet, 4 agents x 150 decisions of the built-in 2 x 2 grid
    csv: Path  # the same table as CSV
    rewards: Path  # learned from it (models kept)
    learner: Path  # a FactoredController trained on those rewards
    config: Path  # a valid TOML file


@pytest.fixture(scope="session")
def files(tmp_path_factory) -> Files:
    from mairl.data import write_demonstrations
    from mairl.experiments.demonstrate import record_demonstrations
    from mairl.experiments.training import train_learner
    from mairl.irl.learned import learn_rewards, save_rewards
    from mairl.rl import save_learner
    from mairl.simulators import BuiltinGrid

    root = tmp_path_factory.mktemp("reliability")
    sim = BuiltinGrid()
    demos = record_demonstrations(sim, seconds=150, epsilon=0.3, seed=1)
    write_demonstrations(root / "demos.parquet", demos)
    write_demonstrations(root / "demos.csv", demos)
    rewards = learn_rewards(demos, lam=0.1)
    save_rewards(root / "rewards.npz", rewards)
    learner, _ = train_learner(sim, rewards=rewards, seconds=40, seed=2)
    save_learner(root / "learner.npz", learner)
    (root / "config.toml").write_text('seed = 1\n[example]\nregularizer = "l2"\n')
    return Files(root, root / "demos.parquet", root / "demos.csv", root / "rewards.npz",
                 root / "learner.npz", root / "config.toml")  # fmt: skip
