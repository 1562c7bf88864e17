"""Reports from run folders only: tables, regret, learning curves.

Reads every <runs dir>/<cell>/ that has cell.txt, status `completed` and
results.csv; nothing else (not the grid file). Writes into the report
folder:

  report.md        the tables in the layout of the paper's Tables 4-7 (one
                   per environment), the single policies, Eq. 8's average
                   relative regret; no wall-clock numbers, so that the same
                   runs always give the same bytes
  end_performance.csv   every (env, kind, mode, group, strategy) cell: mean,
                   CI half-width, n, at full precision
  timing.md        wall-clock and steps/s per run (changes from run to run)
  curves_<env>_<mode>_<group>.png   learning curves (mean, 95 % band)
"""

import csv
import math
import os
import sys

from . import config as cfg
from . import grid as gridmod
from . import stats


class Run:
    """One completed run folder."""

    def __init__(self, folder, cell, results):
        self.folder = folder
        self.name = os.path.basename(folder)
        self.cell = cell
        self.steps = [r[0] for r in results]
        self.returns = [r[1] for r in results]
        self.wall = [r[2] for r in results]

    def get(self, key, default=""):
        return self.cell.get(key, default)

    def disturbed(self):
        """Member-steps missing (arbiter_summary.txt): the run is valid but
        not the undisturbed run of its seed (docs/architecture.md)."""
        try:
            with open(os.path.join(self.folder, "arbiter_summary.txt")) as f:
                for line in f:
                    parts = line.split()
                    if len(parts) == 2 and parts[0] == "member_steps_missing":
                        return int(parts[1])
        except (OSError, ValueError):
            pass
        return 0


def read_cell(folder):
    with open(os.path.join(folder, "cell.txt")) as f:
        return cfg.parse_ini("[cell]\n" + f.read())["cell"]


def read_results(folder):
    rows = []
    with open(os.path.join(folder, "results.csv")) as f:
        for row in csv.DictReader(f):
            rows.append((int(row["learning_steps"]), float(row["test_return"]), float(row["wall_s"])))
    return rows


def load_runs(run_dirs, notes):
    """Completed runs under the given folders (each a grid output or its runs/)."""
    runs = []
    for top in run_dirs:
        base = os.path.join(top, "runs") if os.path.isdir(os.path.join(top, "runs")) else top
        for name in sorted(os.listdir(base)):
            folder = os.path.join(base, name)
            if not os.path.isfile(os.path.join(folder, "cell.txt")):
                continue
            status = ""
            try:
                with open(os.path.join(folder, "status")) as f:
                    status = f.read().strip()
            except OSError:
                pass
            if not status.startswith("completed"):
                notes.append("left out %s: status '%s'" % (name, status or "none"))
                continue
            if status != "completed":
                # e.g. "completed, but members 2, 3 were lost for N steps"
                notes.append("included %s, although its status says '%s'" % (name, status))
            results = read_results(folder)
            if not results:
                notes.append("left out %s: no test episode" % name)
                continue
            run = Run(folder, read_cell(folder), results)
            if run.disturbed():
                notes.append("%s: %d member-steps missing (kept)" % (name, run.disturbed()))
            runs.append(run)
    return runs


def group_order(names):
    known = ["good", "mid", "bad"]
    return [g for g in known if g in names] + sorted(n for n in names if n not in known)


def strategy_order(names):
    return [s for s in gridmod.PAPER_STRATEGIES if s in names] + sorted(
        n for n in names if n not in gridmod.PAPER_STRATEGIES)


def decimals(value):
    """Decimals the paper would print: none for |x| >= 100, else 3 digits."""
    if value != value or value == 0:
        return 0
    if abs(value) >= 100:
        return 0
    return max(0, 2 - int(math.floor(math.log10(abs(value)))))


def fmt(value, places=None):
    if value != value:
        return "n/a"
    places = decimals(value) if places is None else places
    return "%.*f" % (places, value)


def fmt_summary(s):
    """'mean ± ci' with the ci at the mean's precision."""
    places = decimals(s.mean)
    if s.n < 2 or s.ci != s.ci:
        return "%s (n=1)" % fmt(s.mean, places)
    return "%s ± %s" % (fmt(s.mean, places), fmt(s.ci, places))


class EnvReport:
    """Summaries of one environment's runs."""

    def __init__(self, env, runs, window, method):
        self.env = env
        self.window = window
        self.method = method
        self.ensembles = {}  # (mode, group, strategy) -> [Run]
        self.singles = {}  # params_id -> [Run]
        for run in runs:
            if run.get("kind") == "ensemble":
                key = (run.get("mode"), run.get("group"), run.get("strategy"))
                self.ensembles.setdefault(key, []).append(run)
            else:
                self.singles.setdefault(run.get("params_id"), []).append(run)
        self.summary = {k: self.summarize(v) for k, v in self.ensembles.items()}
        self.single_summary = {k: self.summarize(v) for k, v in self.singles.items()}

    def summarize(self, runs):
        runs = sorted(runs, key=lambda r: int(r.get("seed", "0")))
        return stats.summarize_runs([r.returns for r in runs], self.window, self.method)

    def columns(self):
        # The paper's layout: pre-learned columns first, then online.
        modes = [m for m in ("prelearned", "online") if any(k[0] == m for k in self.ensembles)]
        cols = []
        for mode in modes:
            groups = group_order({k[1] for k in self.ensembles if k[0] == mode})
            cols += [(mode, g) for g in groups]
        return cols

    def strategies(self):
        return strategy_order({k[2] for k in self.ensembles})

    def best_single(self):
        """(params_id, Summary) of the best single parameterization, or None."""
        if not self.single_summary:
            return None
        pid = max(self.single_summary, key=lambda p: (self.single_summary[p].mean, p))
        return pid, self.single_summary[pid]

    def table(self):
        cols = self.columns()
        best_single = self.best_single()
        best = {}
        for col in cols:
            entries = [(s, self.summary[(col[0], col[1], s)]) for s in self.strategies()
                       if (col[0], col[1], s) in self.summary]
            if entries:
                best[col] = max(entries, key=lambda e: (e[1].mean, e[0]))[1]
        header = "| | strategy | " + " | ".join(
            "%s *%s*" % ("pre-learned" if m == "prelearned" else "online", g) for m, g in cols) + " |"
        lines = [header, "|" + "---|" * (2 + len(cols))]
        for strategy in self.strategies():
            cells = []
            for col in cols:
                s = self.summary.get((col[0], col[1], strategy))
                if s is None:
                    cells.append("")
                    continue
                text = fmt_summary(s)
                if stats.within(s.mean, best[col].mean, best[col].ci):
                    text = "**%s**" % text
                if best_single and stats.within_or_above(s.mean, best_single[1].mean, best_single[1].ci):
                    text += "\\*"
                cells.append(text)
            base = "BASE" if strategy in gridmod.BASE_STRATEGIES else ""
            lines.append("| %s | %s | %s |" % (base, strategy, " | ".join(cells)))
        return lines

    def runs_per_cell(self):
        counts = sorted({len(v) for v in self.ensembles.values()})
        return counts

    def single_rows(self):
        rows = []
        for pid, s in sorted(self.single_summary.items(), key=lambda e: (-e[1].mean, e[0])):
            run = self.singles[pid][0]
            # The ddpg.* lines of the run's cell.txt (runner.cell_text).
            params = {k[len("ddpg."):]: v for k, v in run.cell.items() if k.startswith("ddpg.")}
            members = sorted({m for r in self.singles[pid] for m in r.get("members").split()})
            rows.append((pid, cfg.describe(params), " ".join(members), s))
        return rows

    def regret_sets(self):
        sets = []
        for col in self.columns():
            sets.append(({s: self.summary[(col[0], col[1], s)].mean for s in self.strategies()
                          if (col[0], col[1], s) in self.summary}, col))
        return sets


def write_report(run_dirs, out_dir, window=stats.END_WINDOW, method="runs", plots=True):
    """Writes the report files; returns the list of files written."""
    notes = []
    runs = load_runs(run_dirs, notes)
    if not runs:
        raise RuntimeError("no completed runs under %s" % ", ".join(run_dirs))
    os.makedirs(out_dir, exist_ok=True)
    envs = sorted({r.get("env") for r in runs})
    reports = [EnvReport(env, [r for r in runs if r.get("env") == env], window, method) for env in envs]
    written = []

    ci_text = ("1.96 × the standard error over runs of each run's end performance"
               if method == "runs" else
               "1.96 × the mean over the last %d test points of the per-point standard errors "
               "(the original analysis script)" % window)
    md = ["# End performance", "",
          "End performance of a run: the mean of its last %d test returns (noise-free test "
          "episodes). Cells: the mean over runs ± the 95 %% interval, %s. "
          "**Bold**: within the 95 %% interval of the best ensemble of its column. "
          "\\*: within or above the 95 %% interval of the best single policy. "
          "n = number of runs (seeds)." % (window, ci_text), ""]
    all_sets = []
    for rep in reports:
        md += ["## %s" % rep.env, ""]
        if rep.ensembles:
            counts = rep.runs_per_cell()
            md.append("Ensembles (%s runs per cell; steps per run: %s):" % (
                "/".join(str(c) for c in counts),
                ", ".join(sorted({"%s %s" % (m, r.get("steps"))
                                  for (m, _, _), rs in rep.ensembles.items() for r in rs}))))
            md.append("")
            md += rep.table()
            md.append("")
        best = rep.best_single()
        if best:
            md.append("Single policies (hbf-train-single, %s runs each, %s learning steps), best first; "
                      "the best one is the reference of the \\* mark:" % (
                          "/".join(str(c) for c in sorted({len(v) for v in rep.singles.values()})),
                          "/".join(sorted({r.get("steps") for v in rep.singles.values() for r in v}))))
            md.append("")
            md.append("| rank | id | actor/critic lr, activation, layers, target interval, γ, reward scale "
                      "| group members | end performance |")
            md.append("|---|---|---|---|---|")
            for i, (pid, text, members, s) in enumerate(rep.single_rows()):
                md.append("| %d | %s | %s | %s | %s |" % (i + 1, pid, text, members, fmt_summary(s)))
            md.append("")
        for sset, col in rep.regret_sets():
            if len(sset) >= 1:
                all_sets.append((rep.env, col, sset))
    md += ["## Average relative regret (Eq. 8)", ""]
    regret = stats.average_relative_regret([s for _, _, s in all_sets]) if all_sets else []
    if regret:
        names = ", ".join("%s %s %s" % (env, "pre-learned" if m == "prelearned" else m, g)
                          for env, (m, g), _ in all_sets)
        md.append("Sets (environment, mode, group): %s. Per set and strategy "
                  "|(max − x) / max| of the end performances; the average over the sets, "
                  "lowest first (strategies present in every set)." % names)
        md.append("")
        md.append("| rank | strategy | average relative regret | per set |")
        md.append("|---|---|---|---|")
        for i, (name, avg, per) in enumerate(regret):
            md.append("| %d | %s | %.1f %% | %s |" % (
                i + 1, name, 100 * avg, " ".join("%.1f %%" % (100 * p) for p in per)))
    else:
        md.append("No ensemble runs.")
    md.append("")
    if notes:
        md += ["## Notes", ""] + ["- %s" % n for n in notes] + [""]
    path = os.path.join(out_dir, "report.md")
    with open(path, "w") as f:
        f.write("\n".join(md))
    written.append(path)

    path = os.path.join(out_dir, "end_performance.csv")
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["env", "kind", "mode", "group", "strategy_or_params", "mean", "ci95", "n"])
        for rep in reports:
            for (mode, group, strategy), s in sorted(rep.summary.items()):
                w.writerow([rep.env, "ensemble", mode, group, strategy, repr(s.mean), repr(s.ci), s.n])
            for pid, s in sorted(rep.single_summary.items()):
                w.writerow([rep.env, "single", "", "", pid, repr(s.mean), repr(s.ci), s.n])
    written.append(path)

    path = os.path.join(out_dir, "timing.md")
    lines = ["# Timing", "", "Wall-clock per run (the time from the first to the last test episode's "
             "end, results.csv wall_s) and learning steps per second.", "",
             "| run | learning steps | wall s | steps/s |", "|---|---|---|---|"]
    for run in sorted(runs, key=lambda r: r.name):
        wall = run.wall[-1] if run.wall else float("nan")
        lines.append("| %s | %d | %.0f | %.1f |" % (run.name, run.steps[-1], wall,
                                                    run.steps[-1] / wall if wall > 0 else float("nan")))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    written.append(path)

    if plots:
        written += write_curves(reports, out_dir)
    return written


def curve_caption(env, mode, group, series):
    """The cell of a curves figure and its n, in one line: "pendulum ·
    online · good group · 100000 steps · n = 3 runs per line"."""
    budgets = sorted({r.get("steps") for _, runs in series for r in runs} - {""}, key=int)
    counts = sorted({len(runs) for _, runs in series})
    n = ("%d" % counts[0]) if len(counts) == 1 else "%d to %d" % (counts[0], counts[-1])
    return " \u00b7 ".join([
        env, "pre-learned" if mode == "prelearned" else "online", "%s group" % group,
        "%s steps" % "/".join(budgets) if budgets else "? steps",
        "n = %s runs per line" % n])


def write_curves(reports, out_dir):
    """One PNG per (env, mode, group): a line per strategy (and the best single)."""
    try:
        import matplotlib
    except ImportError:
        raise RuntimeError("%s has no matplotlib: install python3-matplotlib and use Debian's "
                           "python3, or give --no-plots" % sys.executable)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    for rep in reports:
        best = rep.best_single()
        for mode, group in rep.columns():
            fig, ax = plt.subplots(figsize=(7, 4.5))
            series = [(s, rep.ensembles[(mode, group, s)]) for s in rep.strategies()
                      if (mode, group, s) in rep.ensembles]
            if best:
                series.append(("best single (%s)" % best[0], rep.singles[best[0]]))
            for label, runs in series:
                length = min(len(r.returns) for r in runs)
                xs = [stats.mean([r.steps[k] for r in runs]) for k in range(length)]
                means, widths = stats.curve_band([r.returns for r in runs])
                style = "--" if label.startswith("best single") else "-"
                line, = ax.plot(xs, means, style, label="%s (n=%d)" % (label, len(runs)))
                lo = [m - (0 if math.isnan(w) else w) for m, w in zip(means, widths)]
                hi = [m + (0 if math.isnan(w) else w) for m, w in zip(means, widths)]
                ax.fill_between(xs, lo, hi, color=line.get_color(), alpha=0.2, linewidth=0)
            ax.set_xlabel("learning steps")
            ax.set_ylabel("test return")
            ax.set_title("%s, %s, %s group (mean and 95 %% interval)" % (
                rep.env, "pre-learned" if mode == "prelearned" else "online", group))
            ax.grid(True, alpha=0.3)
            ax.legend(loc="lower right", fontsize="small")
            # What the figure is, for a copy without the report beside it.
            caption = curve_caption(rep.env, mode, group, series)
            fig.suptitle(caption, fontsize=8, color="0.3")
            fig.tight_layout(rect=(0, 0, 1, 1 - 0.2 / 4.5))
            path = os.path.join(out_dir, "curves_%s_%s_%s.png" % (rep.env, mode, group))
            fig.savefig(path, dpi=100, metadata={"Software": None, "Title": caption})
            plt.close(fig)
            written.append(path)
    return written
