import argparse
import json

from mairl.comparison.cli import add_bench_parser
from mairl.comparison.runner import METHODS


def _parser():
    parser = argparse.ArgumentParser(prog="mairl")
    add_bench_parser(parser.add_subparsers(dest="command"))
    return parser


def test_bench_irl_quick_prints_tables_and_writes_results(tmp_path, capsys):
    args = _parser().parse_args(["bench", "irl", "--quick", "--out", str(tmp_path)])
    assert args.func(args) == 0
    out = capsys.readouterr().out
    assert "| MDP | method | demos |" in out
    assert "| method (transfer) |" in out and "cells with gain gap <= MaxEnt's" in out
    for method in METHODS:
        assert f"| {method} |" in out
    data = json.loads((tmp_path / "results.json").read_text())
    assert {"rows", "summary", "weights", "config", "transfer_summary"} <= set(data)
    assert len(data["rows"]) == 3 * 2 * 2 * len(METHODS)  # MDPs x seeds x demos x methods
    assert len(data["transfer_rows"]) == 4 * len(METHODS)
    assert (tmp_path / "gain_gap.png").stat().st_size > 0


def test_bench_parser_options():
    args = _parser().parse_args(["bench", "irl", "--seeds", "3", "--no-plot"])
    assert args.seeds == 3 and args.no_plot and not args.quick and args.out is None
