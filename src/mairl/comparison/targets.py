"""The benchmark's targets, read off its results: cells where a method's mean gain gap is
within ``tol`` of a reference method's, and transfer success rates."""

from __future__ import annotations

import math

CELL_TOLERANCE = 0.01


def cell_wins(
    summary: list[dict], method: str, reference: str, *, tol: float = CELL_TOLERANCE
) -> dict:
    """Cells (MDP, demonstrations) where ``method``'s mean gain gap is at most
    ``reference``'s + ``tol``. A cell where either mean is NaN counts as a loss.

    Returns ``{"method", "reference", "tol", "wins", "cells", "fraction", "losses"}``
    (``losses``: ``[mdp, n_demos, method gap, reference gap]`` rows).
    """
    by_cell: dict[tuple[str, int], dict[str, float]] = {}
    for e in summary:
        by_cell.setdefault((e["mdp"], e["n_demos"]), {})[e["method"]] = e["gain_gap"]
    wins, losses, cells = 0, [], 0
    for (mdp, n), gaps in sorted(by_cell.items()):
        if method not in gaps or reference not in gaps:
            continue
        cells += 1
        ours, ref = gaps[method], gaps[reference]
        if not (math.isnan(ours) or math.isnan(ref)) and ours <= ref + tol:
            wins += 1
        else:
            losses.append([mdp, n, ours, ref])
    return {
        "method": method,
        "reference": reference,
        "tol": tol,
        "wins": wins,
        "cells": cells,
        "fraction": wins / cells if cells else float("nan"),
        "losses": losses,
    }


def format_targets(results: dict) -> str:
    """Markdown: each method's cells within 0.01 of MaxEnt, then the transfer table."""
    lines = []
    summary = results.get("summary", [])
    methods = list(dict.fromkeys(e["method"] for e in summary))
    if "maxent" in methods:
        lines += [
            "| method | cells with gain gap <= MaxEnt's + 0.01 | "
            "losses (MDP, demos: gap vs MaxEnt) |",
            "|---|---:|---|",
        ]
        for m in methods:
            if m == "maxent":
                continue
            w = cell_wins(summary, m, "maxent")
            lost = "; ".join(f"{mdp} {n}: {a:.4f} vs {b:.4f}" for mdp, n, a, b in w["losses"])
            lines.append(f"| {m} | {w['wins']}/{w['cells']} ({w['fraction']:.0%}) | {lost} |")
    transfer = results.get("transfer_summary", [])
    if transfer:
        lines += [
            "",
            "| method (transfer) | runs within 0.05 of optimal | mean gap / span | max | "
            "median time (ms) | failed |",
            "|---|---:|---:|---:|---:|---:|",
        ]
        for e in transfer:
            lines.append(
                f"| {e['method']} | {e['successes']}/{e['runs']} ({e['success_rate']:.0%}) | "
                f"{e['mean_gap']:.4f} | {e['max_gap']:.4f} | {1e3 * e['median_seconds']:.1f} | "
                f"{e['failures']} |"
            )
    return "\n".join(lines)
