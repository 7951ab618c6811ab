import re

from mairl.cli import main
from mairl.experiments.example import run_example


def test_example_recovers_a_reward_that_explains_the_expert():
    text = run_example(seed=1, n_states=12, n_demos=3_000, n_explore=3_000)
    match = float(re.search(r"visited states: ([0-9.]+)", text).group(1))
    objective = float(re.search(r"objective ([-0-9.]+)", text).group(1))
    assert objective > 0  # not the trivial theta = 0
    assert match >= 0.8


def test_example_command_prints_summary(capsys):
    assert main(["example", "--seed", "0"]) == 0
    assert "policy match" in capsys.readouterr().out
