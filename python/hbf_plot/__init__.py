"""hbf-plot: the figures of a run folder (docs/running.md, "Figures").

One function per figure in hbf_plot.figures, each registered with the files
it needs; hbf_plot.cli draws every figure whose files exist.
"""
