"""The command line of hbf-plot."""

import argparse
import configparser
import os
import sys

from . import figures
from .run_folder import NotARunError, RunFolder

USAGE = """hbf-plot RUN_FOLDER [--out DIR] [--no-summary]

Draws the figures of an hbf run folder as PNG files (docs/running.md,
"Figures"): returns.png, active_share.png, scores.png, members.png, and
any further figure whose input files the folder holds. Adds a line naming
them to the folder's summary.txt. Exit codes: 0 every figure drawn; 1 a
figure could not be drawn (matplotlib missing, a file it needs missing);
2 not a run folder, or a file that cannot be read."""

SUMMARY_PREFIX = "[hbf-plot] figures:"


def _parse(argv):
    parser = argparse.ArgumentParser(prog="hbf-plot", usage=USAGE,
                                     description=None, add_help=False)
    parser.add_argument("run")
    parser.add_argument("--out")
    parser.add_argument("--no-summary", action="store_true")
    if any(a in ("-h", "--help") for a in argv):
        print(USAGE)
        sys.exit(0)
    return parser.parse_args(argv)


def _note_in_summary(run, written):
    """Replaces hbf-plot's line in summary.txt (atomically)."""
    path = run.file("summary.txt")
    if not os.path.isfile(path):
        return
    with open(path) as f:
        lines = [l for l in f.read().splitlines()
                 if not l.startswith(SUMMARY_PREFIX)]
    lines.append("%s %s" % (SUMMARY_PREFIX, " ".join(written)))
    tmp = path + ".tmp"
    try:
        with open(tmp, "w") as f:
            f.write("\n".join(lines) + "\n")
        os.replace(tmp, path)
    except OSError:
        _remove(tmp)
        raise


def _remove(path):
    """Removes `path` if it is there (a file cut short)."""
    try:
        os.remove(path)
    except OSError:
        pass


def main(argv=None):
    """Runs hbf-plot; returns its exit code."""
    args = _parse(sys.argv[1:] if argv is None else argv)
    try:
        run = RunFolder(args.run)
    except NotARunError as e:
        print("hbf-plot: error: %s" % e, file=sys.stderr)
        return 2
    try:
        import matplotlib
    except ImportError:
        print("hbf-plot: failed: %s has no matplotlib: install "
              "python3-matplotlib (Debian) and use Debian's python3"
              % sys.executable, file=sys.stderr)
        return 1
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = args.out or run.path
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        print("hbf-plot: failed: cannot make the folder %s: %s"
              % (out, e.strerror or e), file=sys.stderr)
        return 1
    try:
        caption = run.caption()
    except (OSError, configparser.Error) as e:
        print("hbf-plot: error: %s" % e, file=sys.stderr)
        return 2
    written, failed = [], []
    for fig_def in figures.FIGURES:
        absent = [n for n in fig_def.needs if not run.has(n)]
        if absent:
            if fig_def.required:
                failed.append(fig_def.file)
                print("hbf-plot: %s: not drawn, %s has no %s"
                      % (fig_def.file, run.path, ", ".join(absent)),
                      file=sys.stderr)
            continue
        try:
            fig = fig_def.draw(run, plt)
            figures.add_caption(fig, caption)
        except ValueError as e:
            print("hbf-plot: error: %s: %s" % (fig_def.file, e),
                  file=sys.stderr)
            return 2
        path = os.path.join(out, fig_def.file)
        try:
            # The caption is the PNG's Title too, for tools that read it.
            fig.savefig(path, dpi=80, metadata={"Title": caption})
        except OSError as e:
            _remove(path)
            print("hbf-plot: failed: cannot write %s: %s"
                  % (path, e.strerror or e), file=sys.stderr)
            return 1
        finally:
            plt.close(fig)
        written.append(fig_def.file)
        print("hbf-plot: %s (%s)" % (path, fig_def.title))
    if not args.no_summary and written and out == run.path:
        try:
            _note_in_summary(run, written)
        except OSError as e:
            print("hbf-plot: failed: cannot add the figures to %s: %s"
                  % (run.file("summary.txt"), e.strerror or e),
                  file=sys.stderr)
            return 1
    return 1 if failed else 0
