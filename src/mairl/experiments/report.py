"""The reproduction report: findings generated from the numbers, Markdown and HTML.

:func:`findings` reads a results mapping (schema in
:mod:`mairl.experiments.reproduce`) and states what the numbers show against the
paper's claims, with confidence intervals. Nothing here is canned: every claim
is a comparison computed from ``results``, so a learner that does not beat the
expert is reported as such.
"""

from __future__ import annotations

import base64
import html
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from mairl.data.atomic import to_json, write_text

REG_NAMES = {"l1": "L1", "l2": "L2", "linf": "L-infinity", "l1+linf": "L1+L-infinity"}


def _ci(low: float, high: float, digits: int = 3) -> str:
    return f"[{low:.{digits}g}, {high:.{digits}g}]"


def _num(value: Any) -> str:
    # None: the measure is undefined for this run (e.g. no trip finished)
    return "n/a" if value is None else f"{value:.3g}"


ONE_SEED = "cannot be judged from one seed (no confidence interval)"


def _verdict(diff: Mapping[str, Any], better: str, worse: str, same: str) -> str:
    # a difference "counts" only when its 95% interval excludes zero
    if diff.get("n", 2) < 2:
        return ONE_SEED
    if diff["high"] < 0:
        return better
    if diff["low"] > 0:
        return worse
    return same


def _fig2_findings(fig2: Mapping[str, Any], *, known_signs: bool = False) -> list[str]:
    summary = fig2["summary"]
    regs = [r for r in ("l1", "l2", "linf") if r in summary]
    failed = [
        f"{REG_NAMES.get(f['regularizer'], f['regularizer'])} on seed {f['seed']} "
        f"({', '.join(f'{a}: {m}' for a, m in f['failures'].items())})"
        for f in fig2.get("failed", [])
    ]
    notes = (
        ["Programs that neither HiGHS nor Clarabel solved, left out of Figure 2: "
         + "; ".join(failed) + "."]
        if failed else []
    )  # fmt: skip
    if not regs:
        return notes
    parts = ", ".join(
        f"{REG_NAMES[r]} {summary[r]['range_mean']:.3g} (95% CI {_ci(*summary[r]['range_ci'])})"
        for r in regs
    )
    out = [*notes, f"Reward range (max - min over all states, averaged over the agents): {parts}."]
    by_range = sorted(regs, key=lambda r: summary[r]["range_mean"])
    values = [summary[r]["range_mean"] for r in regs]
    if max(values) - min(values) <= 1e-6 * max(1.0, abs(max(values))):
        why = ("known signs fix the reward's scale (the feature weights sum to 1)"
               if known_signs else "the bound |theta| <= theta_max binds for each")  # fmt: skip
        out.append(
            f"All regularisers give the same range ({values[0]:.3g}): {why}, so the range "
            "does not separate them here (the paper reports L2 smallest and L-infinity largest)."
        )
    elif len(regs) == 3:
        paper_order = by_range[0] == "l2" and by_range[-1] == "linf"
        out.append(
            f"Ordered by range: {' < '.join(REG_NAMES[r] for r in by_range)}; the paper "
            f"reports L2 smallest and L-infinity largest, which "
            f"{'this run matches' if paper_order else 'this run does not match'}."
        )
    sparse = ", ".join(f"{REG_NAMES[r]} {100 * summary[r]['sparsity_mean']:.0f}%" for r in regs)
    most = max(regs, key=lambda r: summary[r]["sparsity_mean"])
    out.append(
        f"Share of states with zero reward (averaged over the agents): {sparse}; the sparsest "
        f"is {REG_NAMES[most]}"
        f" (the paper expects L1 to be sparse)."
    )
    return out


def _fig3_findings(fig3: Mapping[str, Any]) -> list[str]:
    ex = list(fig3["examples"])
    mean = list(fig3["match_mean"])
    low, high = list(fig3["match_low"]), list(fig3["match_high"])
    out = [
        "Policy match by examples: "
        + "; ".join(
            f"{n:,}: {m:.2f} {_ci(lo, hi, 2)}"
            for n, m, lo, hi in zip(ex, mean, low, high, strict=True)
        )
        + f" (mean and 95% CI over {fig3['n_seeds']} seeds)."
    ]
    if "hlearner_match_mean" in fig3:
        h = fig3["hlearner_match_mean"]
        out.append(
            "The H-learner warm-started on the same tuples (greedy policy) matches the expert in "
            + "; ".join(
                f"{n:,}: {m:.2f} {_ci(lo, hi, 2)}"
                for n, m, lo, hi in zip(
                    ex, h, fig3["hlearner_match_low"], fig3["hlearner_match_high"], strict=True
                )
            )
            + "."
        )
    if len(ex) >= 2:
        growth = fig3["growth"]
        trend = _verdict(
            {"low": -growth["high"], "high": -growth["low"], "n": growth.get("n", 2)},
            "rose", "fell", "did not change significantly",
        )  # fmt: skip
        out.append(
            f"From {ex[0]:,} to {ex[-1]:,} examples the match {trend}: difference "
            f"{growth['difference']:+.3f}, 95% CI {_ci(growth['low'], growth['high'])}."
        )
        peak = max(range(len(ex)), key=lambda i: mean[i])
        if peak < len(ex) - 1:
            drop = fig3["after_peak"]
            out.append(
                f"The mean match peaks at {ex[peak]:,} examples ({mean[peak]:.2f}) and is "
                f"{mean[-1]:.2f} at {ex[-1]:,}; the drop after the peak is "
                f"{drop['difference']:+.3f} (95% CI {_ci(drop['low'], drop['high'])}), "
                + (
                    "a significant decline, as the paper reports beyond 8,000 examples."
                    if drop["high"] < 0
                    else "not a significant decline."
                )
            )
        else:
            out.append(
                f"The mean match is highest at the largest count ({ex[-1]:,}); no decline "
                "like the paper's beyond 8,000 examples is seen."
            )
    return out


def _fig4_findings(fig4: Mapping[str, Any], comparisons: Mapping[str, Any]) -> list[str]:
    ctrl = fig4["controllers"]
    out = []
    ranked = sorted(ctrl, key=lambda n: ctrl[n]["waiting_mean"])
    out.append(
        "Mean vehicles waiting over the run (lower is better; 95% CI over "
        f"{fig4['n_seeds']} seeds): "
        + "; ".join(
            f"{ctrl[n]['label']} {ctrl[n]['waiting_mean']:.2f} {_ci(*ctrl[n]['waiting_ci'])}"
            for n in ranked
        )
        + "."
    )
    cmp = comparisons.get("learner_vs_expert")
    if cmp is not None:
        verdict = _verdict(
            cmp,
            "the learner beats the expert",
            "the learner does worse than the expert",
            "the learner and the expert cannot be told apart at the 95% level",
        )
        out.append(
            f"Learner minus expert: {cmp['difference']:+.2f} vehicles waiting "
            f"(95% CI {_ci(cmp['low'], cmp['high'])}): {verdict}."
        )
    early = comparisons.get("learner_vs_expert_early")
    late = comparisons.get("learner_vs_expert_late")
    if early is not None and late is not None:
        out.append(
            f"Over time: in the first {early['fraction']:.0%} of the run the learner minus "
            f"expert difference is {early['difference']:+.2f} "
            f"(95% CI {_ci(early['low'], early['high'])}); in the last {late['fraction']:.0%}"
            f" it is {late['difference']:+.2f} (95% CI {_ci(late['low'], late['high'])})."
        )
    greedy = comparisons.get("greedy_learner_vs_expert")
    if greedy is not None:
        verdict = _verdict(
            greedy, "it beats the expert", "it does worse than the expert",
            "it cannot be told apart from the expert",
        )  # fmt: skip
        out.append(
            f"The same learner with greedy selection, minus the expert: "
            f"{greedy['difference']:+.2f} (95% CI {_ci(greedy['low'], greedy['high'])}): "
            f"{verdict}."
        )
    for key, name in (
        ("learner_vs_fixed_time", "fixed-time"),
        ("learner_vs_max_pressure", "max-pressure"),
        ("learner_vs_true_reward", "H-learning on the true reward"),
        ("learner_vs_expert_every_second", "the expert deciding every second"),
        ("learner_vs_paper_program_learner", "the learner on the paper's program"),
        ("learner_vs_maxent_learner", "the learner on average-reward MaxEnt rewards"),
    ):
        c = comparisons.get(key)
        if c is not None:
            verdict = _verdict(c, "learner better", "learner worse", "no significant difference")
            out.append(
                f"Learner minus {name}: {c['difference']:+.2f} "
                f"(95% CI {_ci(c['low'], c['high'])}): {verdict}."
            )
    return out


def findings(results: Mapping[str, Any]) -> list[str]:
    """Plain-language statements computed from ``results`` (one string each)."""
    out: list[str] = []
    shown = results.get("demonstrator") or {}
    if shown.get("name", "paper") != "paper":  # (the paper's lists: the findings as before)
        out.append(f"The expert, whom the learner learned from and is compared with, is "
                   f"{shown['label']}.")  # fmt: skip
    if "fig2" in results:
        signs = bool((results.get("config") or {}).get("known_signs"))
        out += _fig2_findings(results["fig2"], known_signs=signs)
    if "fig3" in results:
        out += _fig3_findings(results["fig3"])
    if "fig4" in results:
        out += _fig4_findings(results["fig4"], results.get("comparisons", {}))
    return out


def _answers(results: Mapping[str, Any]) -> list[str]:
    """Short answers to the two questions the paper raises."""
    out = []
    fig3 = results.get("fig3")
    if fig3 and len(fig3["examples"]) >= 2:
        g = fig3["growth"]
        word = _verdict(g, "No, it falls: ", "Yes: ", "Not significantly: ")
        out.append(
            "**Does the learner match the expert as the examples grow?** "
            + (word if word != ONE_SEED else f"This {ONE_SEED}: ")
            + f"the match goes from {fig3['match_mean'][0]:.2f} to {fig3['match_mean'][-1]:.2f}"
            f" (difference 95% CI {_ci(g['low'], g['high'])})."
        )
    cmp = results.get("comparisons", {}).get("learner_vs_expert")
    if cmp is not None:
        word = _verdict(cmp, "Yes", "No, it does worse", "No significant difference")
        out.append(
            "**Does the learner then beat the expert?** "
            + (word if word != ONE_SEED else f"This {ONE_SEED}")
            + f": learner minus expert vehicles waiting {cmp['difference']:+.2f}"
            f" (95% CI {_ci(cmp['low'], cmp['high'])})."
        )
    return out


def _method(results: Mapping[str, Any]) -> list[str]:
    """What was run, from the recorded configuration (nothing assumed)."""
    cfg = results.get("config", {})
    if "examples" not in cfg:
        return []
    seeds = results.get("seeds", {})
    sim = results.get("simulator", {})
    n_max = max(cfg["examples"])
    step = sim.get("step_seconds", 1)
    where = (f"the built-in {cfg['grid']} grid" if cfg.get("simulator", "builtin") == "builtin"
             else f"the SUMO scenario {cfg.get('scenario')}")  # fmt: skip
    learner = (
        "learning online" if cfg.get("learn_during_evaluation", True) else
        f"trained online for {cfg.get('train_episodes')} runs, then acting without learning"
        if cfg.get("train_episodes") else "acting without learning"
    )  # fmt: skip
    acting = cfg.get("act_temperature") or cfg["temperature"]
    baselines = (
        f"Fixed-time: {cfg['green_time']}-step greens; max-pressure: minimum green "
        f"{cfg['min_green']} steps." if cfg.get("simulator", "builtin") == "builtin" else
        "Fixed-time: the network's own program; actuated: SUMO's; max-pressure with the "
        "scenario's minimum green."
    )  # fmt: skip
    shown = results.get("demonstrator") or {}
    who = shown.get("label", "the decision-list experts")
    if shown.get("options"):
        who += f" ({', '.join(f'{k} {v}' for k, v in shown['options'].items() if k != 'lists')})"
    return [
        f"- Demonstrations: {cfg['seeds']} seeds x {cfg.get('demo_episodes', 1)} runs of "
        f"{cfg['demo_seconds']:,} s of {who} on {where} (one decision "
        f"every {step} s); each agent's action is replaced by a random one with "
        f"probability {cfg['epsilon']} (those rows are `exploration`, used only for the "
        "transition model).",
        f"- IRL: {_program(cfg)} per agent, lambda {cfg['lam']}, eps {cfg['eps']}, "
        f"theta_max {cfg['theta_max']}; Figure 3 uses L1 and the first n tuples per agent; the "
        "learner's policy is the optimal policy of the learned reward under the estimated "
        "model, compared with the expert's action (its decision list, or for a baseline the "
        "action it took most often) in every state the expert visited.",
        f"- Figure 4: {cfg['eval_seconds']:,} s on evaluation seeds "
        f"{seeds.get('evaluation', '?')}, vehicles waiting averaged over {cfg['window']}-s "
        f"windows. Learner: vector H-learning (one H-learner per signal, equal weights) on the L1 "
        f"rewards from {n_max:,} tuples, Boltzmann selection at temperature {acting}, "
        f"{_start(cfg)}, {learner}. "
        f"H-learning on the true reward (minus queued vehicles / {cfg['reward_scale']}) is "
        f"pre-trained for {cfg.get('pretrain_episodes', 1)} x {cfg['pretrain_seconds']:,} s. "
        f"{baselines}",
        "- Intervals are 95% Student-t intervals over seeds; learner-minus-other differences are "
        "paired by seed (all controllers see the same demand). 'Zero rewards' counts states with "
        "|theta| <= 1e-6.",
    ]


def _program(cfg: Mapping[str, Any]) -> str:
    """The IRL program the run used, in words."""
    if cfg.get("program", "paper") == "paper":
        return "eq. 18 (the paper's program: hard constraints, a table reward, tabular models)"
    features = cfg.get("reward_features")
    if isinstance(features, bool):  # results written before named feature sets
        features = "phase-levels" if features else "table"
    return (
        f"the recommended member of eq. 18's family (margins without a sign constraint, each "
        f"counted up to {cfg.get('margin_cap')}; "
        + {"phase-levels": "a reward linear in one-hot phase levels",
           "congestion": "a reward of phase-blind congestion costs",
           "phase-costs": "a reward of per-phase congestion costs"}.get(features, "a table reward")
        + ("; known signs: weights >= 0 summing to 1" if cfg.get("known_signs") else "")
        + ("; factored models" if cfg.get("factored") else "; tabular models")
        + ")"
    )  # fmt: skip


def _start(cfg: Mapping[str, Any]) -> str:
    safe = cfg.get("safe_min_count")
    test = cfg.get("safe_test", "planned")
    only = ("" if safe is None else
            f", leaving the expert's action only for actions its demonstrations tried {safe} "
            "times in the state and that beat it at 95% under the model"
            + (" (one family of tests per signal)" if test.endswith("-bonferroni") else "")
            + (", in the expert's own values" if test.startswith("baseline") else "")
            + (" (safe policy improvement; the expert's action in every state from its "
               "decision lists)" if cfg.get("safe_baseline") == "known"
               and _lists_demonstrate(cfg.get("expert", "paper"))
               else " (safe policy improvement)"))  # fmt: skip
    if cfg.get("learner_start", "replay") == "plan":
        return "starting from the values planned on the IRL model (its model kept)" + only
    return "warm-started by replaying its demonstrations" + only


def _lists_demonstrate(expert: str) -> bool:
    """Whether the demonstrator ``expert`` (a config's name or file) is decision lists, so
    that a known baseline is its table: the paper's lists or a file, not a baseline
    controller."""
    from mairl.experiments.demonstrate import DEMONSTRATORS

    return expert == "paper" or expert not in DEMONSTRATORS


def _table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def render_markdown(results: Mapping[str, Any], figures: Sequence[str]) -> str:
    """The Markdown report; ``figures`` are PNG file names next to it."""
    cfg = results.get("config", {})
    parts = [
        "# mairl reproduction of Natarajan et al. (2010)",
        "",
        f"Generated by mairl {results['versions'].get('mairl', '?')} in "
        f"{results['timing']['total_seconds']:.1f} s "
        f"({'quick' if cfg.get('quick') else 'full'} settings).",
        "",
        "## Method",
        "",
        *_method(results),
        "",
        "## Answers",
        "",
        *[f"- {a}" for a in _answers(results)],
        "",
        "## Findings",
        "",
        *[f"- {f}" for f in results.get("findings", findings(results))],
        "",
    ]
    if "fig2" in results:
        f2 = results["fig2"]
        parts += [
            "## Figure 2: learned rewards",
            "",
            "![Figure 2](fig2_rewards.png)" if "fig2_rewards.png" in figures else "",
            "",
            _table(
                ["regulariser", "range (max - min)", "95% CI", "zero rewards", "95% CI"],
                [
                    [
                        REG_NAMES.get(r, r),
                        f"{f2['summary'][r]['range_mean']:.4g}",
                        _ci(f2["summary"][r]["range_ci"][0], f2["summary"][r]["range_ci"][1], 4),
                        f"{100 * f2['summary'][r]['sparsity_mean']:.1f}%",
                        _ci(*(100 * v for v in f2["summary"][r]["sparsity_ci"])),
                    ]
                    for r in f2["regularizers"]
                ],
            ),
            "",
            _table(
                ["state", *[REG_NAMES.get(r, r) for r in f2["regularizers"]]],
                [
                    [label, *[f"{f2['reward_mean'][r][i]:.4g}" for r in f2["regularizers"]]]
                    for i, label in enumerate(f2["state_labels"])
                ],
            ),
            "",
        ]
    if "fig3" in results:
        f3 = results["fig3"]
        parts += [
            "## Figure 3: policy match",
            "",
            "![Figure 3](fig3_match.png)" if "fig3_match.png" in figures else "",
            "",
            _table(
                ["examples", "match (mean)", "95% CI"],
                [
                    [f"{n:,}", f"{m:.3f}", _ci(lo, hi)]
                    for n, m, lo, hi in zip(
                        f3["examples"],
                        f3["match_mean"],
                        f3["match_low"],
                        f3["match_high"],
                        strict=True,
                    )
                ],
            ),
            "",
        ]
    if "fig4" in results:
        f4 = results["fig4"]
        rows = []
        for c in f4["controllers"].values():
            rows.append(
                [c["label"], f"{c['waiting_mean']:.3f}", _ci(*c["waiting_ci"])]
                + [_num(c.get(k)) for k in ("throughput_mean", "travel_time_mean")]
            )
        parts += [
            "## Figure 4: vehicles waiting",
            "",
            "![Figure 4](fig4_vehicles.png)" if "fig4_vehicles.png" in figures else "",
            "",
            _table(
                [
                    "controller",
                    "vehicles waiting (mean)",
                    "95% CI",
                    "vehicles exited / step",
                    "mean travel time (s)",
                ],
                rows,
            ),
            "",
        ]
    parts += [
        "## Configuration, seeds and versions",
        "",
        "```json",
        to_json({"config": cfg, "seeds": results.get("seeds"),
                 "versions": results["versions"], "timing": results["timing"]}).strip(),
        "```",
        "",
        "Every number behind the figures is in `results.json`.",
        "",
    ]  # fmt: skip
    return "\n".join(parts)


def _md_to_html(markdown: str, images: Mapping[str, bytes]) -> str:
    """Render the small Markdown subset the report uses (headings, lists, tables, code)."""
    out: list[str] = []
    lines = markdown.splitlines()
    i = 0

    def inline(text: str) -> str:
        text = html.escape(text)
        while "**" in text:
            text = text.replace("**", "<strong>", 1).replace("**", "</strong>", 1)
        while text.count("`") >= 2:
            text = text.replace("`", "<code>", 1).replace("`", "</code>", 1)
        return text

    while i < len(lines):
        line = lines[i]
        if line.startswith("#"):
            level = len(line) - len(line.lstrip("#"))
            out.append(f"<h{level}>{inline(line[level:].strip())}</h{level}>")
        elif line.startswith("!["):
            name = line[line.index("(") + 1 : line.rindex(")")]
            alt = line[2 : line.index("]")]
            data = base64.b64encode(images[name]).decode("ascii") if name in images else ""
            out.append(f'<p><img alt="{html.escape(alt)}" src="data:image/png;base64,{data}"></p>')
        elif line.startswith("- "):
            out.append("<ul>")
            while i < len(lines) and lines[i].startswith("- "):
                out.append(f"<li>{inline(lines[i][2:])}</li>")
                i += 1
            out.append("</ul>")
            continue
        elif line.startswith("|"):
            rows = []
            while i < len(lines) and lines[i].startswith("|"):
                rows.append([c.strip() for c in lines[i].strip("|").split("|")])
                i += 1
            out.append("<table>")
            out.append("<tr>" + "".join(f"<th>{inline(c)}</th>" for c in rows[0]) + "</tr>")
            for row in rows[2:]:
                out.append("<tr>" + "".join(f"<td>{inline(c)}</td>" for c in row) + "</tr>")
            out.append("</table>")
            continue
        elif line.startswith("```"):
            i += 1
            block = []
            while i < len(lines) and not lines[i].startswith("```"):
                block.append(lines[i])
                i += 1
            out.append("<pre>" + html.escape("\n".join(block)) + "</pre>")
        elif line.strip():
            out.append(f"<p>{inline(line)}</p>")
        i += 1
    return "\n".join(out)


STYLE = (
    "body{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.45}"
    "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:.25em .6em}"
    "img{max-width:100%}pre{background:#f4f4f4;padding:1em;overflow-x:auto}"
)


def render_html(markdown: str, images: Mapping[str, bytes]) -> str:
    """A self-contained HTML page of the Markdown report with PNGs embedded as base64."""
    body = _md_to_html(markdown, images)
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        "<title>mairl reproduction report</title>"
        f"<style>{STYLE}</style></head><body>\n{body}\n</body></html>\n"
    )


def write_report(
    results: Mapping[str, Any], out: str | os.PathLike[str], *, figures: Mapping[str, Path]
) -> dict[str, Path]:
    """Write ``report.md`` and ``report.html`` into ``out`` (atomically)."""
    folder = Path(out)
    markdown = render_markdown(results, list(figures))
    images = {name: Path(p).read_bytes() for name, p in figures.items()}
    return {
        "report.md": write_text(folder / "report.md", markdown),
        "report.html": write_text(folder / "report.html", render_html(markdown, images)),
    }
