"""The figures of a run, one function each.

A figure is registered with @figure(FILE, needs=(CSV files, ...)); hbf-plot
draws it when the run folder holds every file it needs, into FILE in the
output folder. To add one (e.g. a latency distribution of real-time runs
from its own CSV file), write a function draw_x(run, plt) that returns a
matplotlib Figure, decorate it, and list it in docs/running.md. `required`
figures are those every run can draw; an optional one is skipped quietly
when its files are absent.
"""

import collections
import textwrap

import numpy as np

Figure = collections.namedtuple("Figure", ["file", "needs", "required",
                                           "draw", "title"])
FIGURES = []


def figure(file, needs, required=True):
    """Registers the decorated draw function for `file` (a PNG name)."""
    def register(draw):
        FIGURES.append(Figure(file, tuple(needs), required, draw,
                              (draw.__doc__ or file).strip().split("\n")[0]))
        return draw
    return register


def add_caption(fig, caption):
    """Puts the run's caption (RunFolder.caption()) above the figure's own
    titles, wrapped to the figure's width, and makes room for it."""
    width_in, height_in = fig.get_size_inches()
    lines = textwrap.wrap(caption, width=int(width_in * 15)) or [""]
    fig.suptitle("\n".join(lines), fontsize=8, color="0.3")
    fig.tight_layout(rect=(0, 0, 1, 1 - (0.04 + 0.15 * len(lines)) / height_in))


def _learning_steps_by_episode(run):
    """episode -> learning steps done at its end, from episodes.csv."""
    e = run.table("episodes.csv")
    return dict(zip((int(x) for x in e["episode"]), e["learning_steps"]))


def _members_table(run):
    """arbiter.csv as arrays over (learning episode, member): the learning
    steps at each episode's end, and the columns by member."""
    a = run.table("arbiter.csv")
    steps_at = _learning_steps_by_episode(run)
    episodes = sorted({int(e) for e, t in zip(a["episode"], a["test"])
                       if t == 0})
    members = sorted({int(m) for m in a["member"]})
    index = {e: i for i, e in enumerate(episodes)}
    shape = (len(episodes), len(members) and max(members) + 1)
    columns = {}
    for name in ("steps", "active_steps", "moving_average", "missing",
                 "invalid"):
        columns[name] = np.zeros(shape)
    totals = {"missing": np.zeros(shape[1]), "invalid": np.zeros(shape[1])}
    if "late" in a:  # arbiter.csv of runs since real time came
        totals["late"] = np.zeros(shape[1])
    for r in range(len(a["episode"])):
        m = int(a["member"][r])
        for name in totals:
            totals[name][m] += a[name][r]
        if a["test"][r] != 0:
            continue
        i = index[int(a["episode"][r])]
        for name in columns:
            columns[name][i, m] = a[name][r]
    x = np.array([steps_at.get(e, np.nan) for e in episodes])
    return x, columns, totals


def _no_data(ax, what):
    ax.text(0.5, 0.5, "no %s yet" % what, ha="center", va="center",
            transform=ax.transAxes)


@figure("returns.png", needs=("results.csv", "episodes.csv"))
def draw_returns(run, plt):
    """Test returns over learning steps, learning-episode returns behind."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    e = run.table("episodes.csv")
    r = run.table("results.csv")
    learn = [i for i, t in enumerate(e["test"]) if t == 0]
    ax.plot([e["learning_steps"][i] for i in learn],
            [e["return"][i] for i in learn], ".", color="0.7", markersize=3,
            label="learning episodes")
    if r["learning_steps"]:
        ax.plot(r["learning_steps"], r["test_return"], "o-", color="C0",
                markersize=4, label="test episodes")
    if not learn and not r["learning_steps"]:
        _no_data(ax, "episodes")
    ax.set_xlabel("learning steps")
    ax.set_ylabel("episode return")
    ax.set_title("Returns")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    return fig


@figure("active_share.png", needs=("arbiter.csv", "episodes.csv"))
def draw_active_share(run, plt):
    """Each member's share of the active set over the run."""
    x, c, _ = _members_table(run)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    if len(x) == 0:
        _no_data(ax, "learning episodes")
    else:
        # Shares of the active set's member-steps, over a few episodes at a
        # time so that the bands are readable.
        window = max(1, len(x) // 40)
        kernel = np.ones(window)
        active = np.array([np.convolve(c["active_steps"][:, m], kernel,
                                       mode="same")
                           for m in range(c["active_steps"].shape[1])])
        total = active.sum(axis=0)
        share = np.divide(active, total, out=np.zeros_like(active),
                          where=total > 0)
        colors = plt.get_cmap("tab20").colors
        ax.stackplot(x, share, labels=["%d" % m for m in range(len(share))],
                     colors=[colors[m % len(colors)]
                             for m in range(len(share))])
        ax.set_ylim(0, 1)
        ax.set_xlim(x[0], x[-1])
        ax.legend(title="member", loc="center left", bbox_to_anchor=(1, 0.5),
                  fontsize="small", ncol=1 + len(share) // 17)
    ax.set_xlabel("learning steps")
    ax.set_ylabel("share of the active set")
    ax.set_title("Who is in the active set (learning episodes)")
    fig.tight_layout()
    return fig


@figure("scores.png", needs=("arbiter.csv", "episodes.csv"))
def draw_scores(run, plt):
    """The members' moving-average scores over the run (a heat map)."""
    x, c, _ = _members_table(run)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    if len(x) == 0:
        _no_data(ax, "learning episodes")
    else:
        scores = c["moving_average"].T
        x0 = 0.0
        x1 = x[-1] if x[-1] > x0 else 1.0
        image = ax.imshow(scores, aspect="auto", interpolation="nearest",
                          origin="lower", cmap="viridis",
                          extent=(x0, x1, -0.5, scores.shape[0] - 0.5))
        fig.colorbar(image, ax=ax, label="moving-average score")
        ax.set_yticks(range(scores.shape[0]))
    ax.set_xlabel("learning steps")
    ax.set_ylabel("member")
    ax.set_title("Moving-average scores at each learning episode's end")
    fig.tight_layout()
    return fig


@figure("members.png", needs=("arbiter.csv", "episodes.csv"))
def draw_members(run, plt):
    """Per member: the update cost and the missing / invalid proposals."""
    _, _, totals = _members_table(run)
    n = len(totals["missing"])
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    wall = np.zeros(n)
    cpu = np.zeros(n)
    for m, name in run.learner_files():
        if m >= n:
            continue
        t = run.table(name)
        updates = np.array(t["updates"])
        if updates.sum() > 0:
            wall[m] = np.dot(updates, t["update_us"]) / updates.sum()
            cpu[m] = np.dot(updates, t["update_cpu_us"]) / updates.sum()
    members = np.arange(n)
    top.bar(members - 0.2, wall, 0.4, label="wall")
    top.bar(members + 0.2, cpu, 0.4, label="thread CPU")
    top.set_ylabel("µs per update")
    top.set_title("Update cost (mean over the run)")
    top.legend(fontsize="small")
    bottom.bar(members, totals["missing"], 0.6,
               label="missing (late or lost)")
    bottom.bar(members, totals["invalid"], 0.6, bottom=totals["missing"],
               label="invalid (NaN, inf, width)")
    if "late" in totals and totals["late"].sum() > 0:
        bottom.plot(members, totals["late"], "k_", markersize=14,
                    label="late (came after the decision)")
    bottom.set_ylabel("proposals")
    bottom.set_xlabel("member")
    bottom.set_title("Proposals the arbiter could not use")
    bottom.set_xticks(members)
    bottom.legend(fontsize="small")
    if totals["missing"].sum() + totals["invalid"].sum() == 0:
        bottom.set_ylim(0, 1)
    fig.tight_layout()
    return fig


@figure("realtime.png", needs=("ticks.csv", "config.ini"), required=False)
def draw_realtime(run, plt):
    """Real time: the latency distribution and the missed deadlines."""
    t = run.table("ticks.csv", text=("source",))
    step = np.array(t["step"])
    late = np.array(t["tick_late_us"]) / 1000.0
    latency = np.array(t["latency_us"]) / 1000.0
    missed = latency < 0
    run_keys = run.config().get("run", {})
    deadline = _number(run_keys, "action_deadline_ms") / \
        _number(run_keys, "time_scale", 1.0)
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    if len(step) == 0:
        _no_data(left, "ticks")
        _no_data(right, "ticks")
        return fig
    top = max(latency.max(initial=0), late.max(initial=0), deadline or 0)
    bins = np.linspace(0, top * 1.05 + 1e-3, 60)
    # The ticks right after the machine's memory monitor ran, apart
    # (docs/real-time.md, "The machine's memory monitor"; runs before the
    # column have none).
    after = np.array(t.get("monitor_ran", np.zeros(len(step)))) > 0
    if after.any():
        left.hist([latency[~missed & ~after], latency[~missed & after]],
                  bins=bins, alpha=0.7, stacked=True,
                  label=["observation to action",
                         "the same, right after the memory monitor ran "
                         "(%d)" % after.sum()])
    else:
        left.hist(latency[~missed], bins=bins, alpha=0.7,
                  label="observation to action")
    left.hist(late, bins=bins, alpha=0.7, label="tick lateness")
    if deadline:
        left.axvline(deadline, color="red", linestyle="--",
                     label="action deadline (%.3g ms)" % deadline)
    left.set_yscale("log")
    left.set_xlabel("ms (wall clock)")
    left.set_ylabel("ticks")
    left.set_title("Latency of %d ticks" % len(step))
    left.legend(fontsize="small")
    right.plot(step, np.cumsum(missed), label="missed deadlines")
    right.set_xlabel("step")
    right.set_ylabel("missed deadlines, cumulative")
    right.set_title("%d missed (%.3f %%)" % (missed.sum(),
                                             100.0 * missed.mean()))
    if missed.sum() == 0:
        right.set_ylim(0, 1)
    fig.tight_layout()
    return fig


def _number(keys, key, default=0.0):
    """The value of `key` of a config.ini section (RunFolder.config()) as a
    number ("", absent and not a number give `default`)."""
    try:
        return float(keys.get(key) or default)
    except ValueError:
        return default
