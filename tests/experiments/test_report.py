"""The report states what the numbers say, whatever they say."""

from __future__ import annotations

import copy

import pytest

from mairl.experiments.report import findings, render_html, render_markdown


def _results(learner_minus_expert: float, half_width: float = 1.0, growth: float = 0.2):
    d = learner_minus_expert
    ctrl = {
        "expert": {"label": "expert", "waiting_mean": 30.0, "waiting_ci": [29.0, 31.0]},
        "learner": {"label": "learner", "waiting_mean": 30.0 + d,
                    "waiting_ci": [29.0 + d, 31.0 + d]},
    }  # fmt: skip
    return {
        "config": {"quick": True},
        "versions": {"mairl": "0.1.0"},
        "timing": {"total_seconds": 1.0, "stages": {}},
        "fig3": {
            "examples": [1000, 2000, 4000],
            "match_mean": [0.5, 0.6, 0.5 + growth],
            "match_low": [0.4, 0.5, 0.4 + growth],
            "match_high": [0.6, 0.7, 0.6 + growth],
            "n_seeds": 5,
            "growth": {"difference": growth, "low": growth - 0.05, "high": growth + 0.05},
            "after_peak": {"difference": 0.0, "low": -0.1, "high": 0.1},
        },
        "fig4": {"controllers": ctrl, "n_seeds": 5},
        "comparisons": {
            "learner_vs_expert": {"difference": d, "low": d - half_width, "high": d + half_width}
        },
    }


@pytest.mark.parametrize(
    ("diff", "expected", "answer"),
    [
        (-5.0, "the learner beats the expert", "**Does the learner then beat the expert?** Yes"),
        (5.0, "the learner does worse than the expert", "No, it does worse"),
        (0.5, "cannot be told apart", "No significant difference"),
    ],
)
def test_verdict_follows_the_interval(diff, expected, answer):
    res = _results(diff)
    text = " ".join(findings(res))
    assert expected in text
    assert f"{diff:+.2f}" in text
    assert answer in render_markdown(res, [])


def test_match_growth_wording_follows_numbers():
    up = " ".join(findings(_results(0.0, growth=0.3)))
    assert "the match rose" in up
    flat = copy.deepcopy(_results(0.0, growth=0.0))
    flat["fig3"]["growth"] = {"difference": 0.01, "low": -0.05, "high": 0.07}
    assert "did not change significantly" in " ".join(findings(flat))
    md = render_markdown(flat, [])
    assert "Not significantly" in md


def test_html_embeds_images_and_escapes():
    md = "# Title <x>\n\n![Figure 3](fig3_match.png)\n\n| a | b |\n|---|---|\n| 1 | 2 |\n"
    html = render_html(md, {"fig3_match.png": b"\x89PNG fake"})
    assert "&lt;x&gt;" in html
    assert 'src="data:image/png;base64,iVBORyBmYWtl"' in html
    assert "<td>1</td>" in html


def _fig2(ranges):
    return {
        "fig2": {
            "agent": "S1",
            "summary": {
                r: {"range_mean": v, "range_ci": [v, v], "sparsity_mean": 0.5}
                for r, v in ranges.items()
            },
        }
    }


def test_fig2_range_wording():
    text = " ".join(findings(_fig2({"l1": 1.5, "l2": 1.0, "linf": 2.0})))
    assert "L2 < L1 < L-infinity" in text and "this run matches" in text
    text = " ".join(findings(_fig2({"l1": 1.0, "l2": 2.0, "linf": 1.5})))
    assert "does not match" in text
    text = " ".join(findings(_fig2({"l1": 2.0, "l2": 2.0 - 1e-12, "linf": 2.0})))
    assert "same range" in text and "theta_max binds" in text
    # with known signs the weights' sum, not the bound, fixes the range
    signed = {**_fig2({"l1": 4.0, "l2": 4.0, "linf": 4.0}), "config": {"known_signs": True}}
    text = " ".join(findings(signed))
    assert "known signs fix the reward's scale" in text and "theta_max" not in text


def test_one_seed_gives_no_verdict():
    res = _results(-5.0, half_width=0.0)
    res["comparisons"]["learner_vs_expert"]["n"] = 1
    res["fig3"]["growth"]["n"] = 1
    text = " ".join(findings(res))
    assert "cannot be judged from one seed" in text
    assert "beats" not in text
    md = render_markdown(res, [])
    assert "Yes" not in md.split("## Answers")[1].split("## Findings")[0]


def test_the_learner_start_names_the_safe_improvement_it_ran():
    from mairl.experiments.report import _start

    plain = _start({"learner_start": "plan"})
    assert "safe" not in plain
    demonstrated = _start({"learner_start": "plan", "safe_min_count": 10})
    assert "tried 10 times" in demonstrated and "decision lists" not in demonstrated
    assert "family" not in demonstrated and "expert's own values" not in demonstrated
    known = _start({"learner_start": "plan", "safe_min_count": 100, "safe_baseline": "known",
                    "safe_test": "baseline-bonferroni"})  # fmt: skip
    assert "tried 100 times" in known and "from its decision lists" in known
    assert "one family of tests per signal" in known and "expert's own values" in known
    # a baseline controller has no table: the known baseline falls back to the demonstrated
    fixed = _start({"learner_start": "plan", "safe_min_count": 100, "safe_baseline": "known",
                    "expert": "fixed-time"})  # fmt: skip
    assert "decision lists" not in fixed and "safe policy improvement" in fixed
