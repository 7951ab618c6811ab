"""The built-in reproduction gives the numbers of the stored run, number for number.

``tests/data/reproduce_paper_2x2.json`` is ``results.json`` of ``mairl reproduce`` (2 x 2,
5 seeds, seed 0) before the package was re-laid out as one pipeline for both simulators
(timing, versions and the executor removed). Re-laying out code must not move a number.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from mairl.experiments.reproduce import ReproduceConfig, run

STORED = Path(__file__).resolve().parents[1] / "data" / "reproduce_paper_2x2.json"


def _walk(got, want, path="results"):
    if isinstance(want, dict):
        assert isinstance(got, dict), path
        assert set(got) >= set(want), f"{path}: missing {sorted(set(want) - set(got))}"
        for key, value in want.items():
            _walk(got[key], value, f"{path}.{key}")
    elif isinstance(want, list):
        assert isinstance(got, list) and len(got) == len(want), path
        for k, (g, w) in enumerate(zip(got, want, strict=True)):
            _walk(g, w, f"{path}[{k}]")
    elif isinstance(want, float) and not isinstance(got, bool):
        assert isinstance(got, (int, float)), path
        assert math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-12) or (
            math.isnan(got) and math.isnan(want)
        ), f"{path}: {got!r} != {want!r}"
    else:
        assert got == want, f"{path}: {got!r} != {want!r}"


@pytest.mark.slow
def test_reproduction_equals_the_stored_run():
    want = json.loads(STORED.read_text())
    config = ReproduceConfig.preset(program="paper")
    got = run(config)
    got = json.loads(json.dumps({k: v for k, v in got.items() if not k.startswith("_")}))
    # the configuration's names changed with the one pipeline (durations in seconds, the
    # simulator a field); what is compared is every number the run produced
    for key in ("timing", "versions", "config", "schema"):
        got.pop(key)
        want.pop(key, None)
    _walk(got, want)
