"""``mairl irl --program / --features / --known-signs``: the CLI gives the same rewards as
``learn_rewards`` called with the member's options, and refuses what cannot apply."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.cli import main
from mairl.data import read_demonstrations
from mairl.envs.traffic.state_codec import congestion_features, level_features, phase_factors
from mairl.irl.learned import learn_rewards, load_rewards


@pytest.fixture(scope="module")
def demos_file(tmp_path_factory):
    root = tmp_path_factory.mktemp("irlprog")
    path = root / "demos.parquet"
    assert main(["demonstrate", "--steps", "2000", "--decision-interval", "5", "--seed", "4",
                 "--out", str(path)]) == 0  # fmt: skip
    return path


def test_recommended_program_equals_learn_rewards_with_its_options(demos_file, tmp_path):
    out = tmp_path / "r.npz"
    assert main(["irl", "--demos", str(demos_file), "--program", "recommended",
                 "--out", str(out)]) == 0  # fmt: skip
    got = load_rewards(out)
    demos = read_demonstrations(demos_file)
    want = learn_rewards(
        demos, lam=0.1, slack_penalty=0.0, margin_cap=0.05, known_signs=True,
        features={a: congestion_features(4) for a in demos.agents},
        structures={a: phase_factors(4) for a in demos.agents}, prefer_expert=True,
    )  # fmt: skip
    assert got.meta["known_signs"] and got.meta["features"] == dict.fromkeys(demos.agents, 2)
    for a, b in zip(got.theta, want.theta, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-9)
        # a reward of phase-blind costs: 0 with every phase at L, -1 with one phase at H
        assert a[0] == pytest.approx(0.0, abs=1e-9) and a[2] == pytest.approx(-1.0)


def test_overrides_take_precedence(demos_file, tmp_path):
    out = tmp_path / "levels.npz"
    assert main(["irl", "--demos", str(demos_file), "--program", "recommended",
                 "--features", "phase-levels", "--known-signs", "no", "--margin-cap", "inf",
                 "--out", str(out)]) == 0  # fmt: skip
    got = load_rewards(out)
    demos = read_demonstrations(demos_file)
    want = learn_rewards(
        demos, lam=0.1, slack_penalty=0.0, features={a: level_features(4) for a in demos.agents},
        structures={a: phase_factors(4) for a in demos.agents}, prefer_expert=True,
    )  # fmt: skip
    assert not got.meta["known_signs"] and got.meta["margin_cap"] == "inf"
    for a, b in zip(got.theta, want.theta, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-9)


def test_refusals(demos_file, tmp_path, capsys):
    assert main(["irl", "--demos", str(demos_file), "--known-signs", "yes"]) == 2
    assert "--known-signs yes needs --features" in capsys.readouterr().err
    # a table that is not a traffic table (5 states, 2 actions)
    other = tmp_path / "small.csv"
    demos = read_demonstrations(demos_file)
    small = demos.to_table().to_pandas().head(40).copy()
    small["state"] = small["state"] % 5
    small["next_state"] = small["next_state"] % 5
    small["action"] = small["action"] % 2
    small.to_csv(other, index=False)
    code = main(["irl", "--demos", str(other), "--n-states", "5", "--n-actions", "2",
                 "--program", "recommended", "--out", str(tmp_path / "x.npz")])  # fmt: skip
    assert code == 2
    err = capsys.readouterr().err
    assert "need 3^K states for K phases; agent" in err and "5 states and 2 actions" in err
    assert not (tmp_path / "x.npz").exists()


def test_inf_options_take_inf_but_not_nan_or_out_of_range():
    import argparse
    import math

    from mairl.cli.config import nonnegative_float, nonnegative_float_or_inf, positive_float_or_inf

    assert nonnegative_float_or_inf("inf") == math.inf and nonnegative_float_or_inf("0") == 0.0
    assert positive_float_or_inf("0.05") == 0.05
    for parse, text in [(nonnegative_float_or_inf, "nan"), (nonnegative_float_or_inf, "-1"),
                        (nonnegative_float_or_inf, "-inf"), (positive_float_or_inf, "0"),
                        (nonnegative_float, "inf")]:  # fmt: skip
        with pytest.raises(argparse.ArgumentTypeError, match="expected a number"):
            parse(text)
