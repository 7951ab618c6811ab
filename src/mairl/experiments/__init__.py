"""Experiments: pure ``run(config) -> results`` functions, then plotting and reports."""
