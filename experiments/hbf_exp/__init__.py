"""hbf experiments: grids, runs, reports (docs/experiments.md)."""
