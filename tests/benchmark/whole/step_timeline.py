#!/usr/bin/env python3
"""Where the observation-to-action latency of a run goes, step by step (a
benchmark helper for real-time runs; a lockstep run works too).

  step_timeline.py RUN_FOLDER [--warmup N] [--slowest K]

RUN_FOLDER is a run recorded with `run_local.sh ... --log`
(RUN_FOLDER/run.lcmlog). Per step after the warm-up (default: the run's
ddpg.observation_steps, from RUN_FOLDER/config.ini) it takes, in ms after
the sim published the step (the step's utime):

  * each member's receive time (its proposal's utime less its compute_us,
    the time from receiving the step to publishing) and publish time;
  * the final action's publish time (the arbiter's utime).

and prints the percentiles of: the first proposal received, the last
proposal published, the final action, a member's own time (receive to
publish) and the gap between consecutive receives (members ordered by when
they received the step); then the K slowest steps (default 1 %, at least
1), each member in the order it received the step. So a slow step says
whether the time went inside the members (long own times) or between them
(late receives: waiting for a CPU), and who answered last.

The utimes are the publishers' wall clocks: meaningful on one host, where
every process reads the same clock; across hosts the clocks' offsets add in.
Only steps with a final action and a proposal from every member count.
Needs the generated message types of a build (python/hbf_log; set
HBF_BUILD_DIR if the build is not ./build).
"""
import argparse
import collections
import configparser
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)),
                                "..", "..", "..", "python"))
import hbf_log  # noqa: E402


def percentile(values, p):
    """The nearest-rank p-quantile (0 < p <= 1) of a non-empty list."""
    ordered = sorted(values)
    rank = min(len(ordered), max(1, math.ceil(p * len(ordered))))
    return ordered[rank - 1]


def warmup_of(run):
    """The run's ddpg.observation_steps (0 if config.ini does not say)."""
    config = configparser.ConfigParser(interpolation=None)
    if not config.read(os.path.join(run, "config.ini")):
        raise SystemExit("step_timeline.py: %s has no config.ini" % run)
    return config.getint("ddpg", "observation_steps", fallback=0)


def load(run):
    """Steps, proposals and final actions of the first run in the log."""
    path = os.path.join(run, "run.lcmlog")
    if not os.path.isfile(path):
        raise SystemExit("step_timeline.py: no %s (record the run with "
                         "run_local.sh --log)" % path)
    members = None
    step_us = {}
    action_us = {}
    proposals = collections.defaultdict(dict)
    for event in hbf_log.read(path, allow_cut=True):
        m = event.message
        if m is None:
            continue
        if event.channel == "HBF_RUN" and members is None:
            members = m.num_members
        elif event.channel == "HBF_STEP" and m.needs_action:
            step_us.setdefault(m.step, m.utime)  # a resent step is later
        elif event.channel.startswith("HBF_PROPOSAL_"):
            proposals[m.step].setdefault(m.member,
                                         (m.utime - m.compute_us, m.utime))
        elif event.channel == "HBF_ACTION":
            action_us.setdefault(m.step, m.utime)
    if members is None:
        raise SystemExit("step_timeline.py: %s holds no run announcement"
                         % path)
    return members, step_us, action_us, proposals


def main():
    parser = argparse.ArgumentParser(
        description="Where a real-time run's latency goes, step by step.")
    parser.add_argument("run", help="a run folder recorded with --log")
    parser.add_argument("--warmup", type=int, default=None,
                        help="steps to skip (default: observation_steps)")
    parser.add_argument("--slowest", type=int, default=None,
                        help="slow steps to show (default: 1 %%)")
    args = parser.parse_args()
    warmup = warmup_of(args.run) if args.warmup is None else args.warmup
    members, step_us, action_us, proposals = load(args.run)

    steps = []
    for step, t0 in sorted(step_us.items()):
        answers = proposals.get(step, {})
        if step < warmup or step not in action_us or len(answers) < members:
            continue
        # (receive, publish, member) in ms after the step, by receive time.
        order = sorted(((r - t0) / 1000, (p - t0) / 1000, member)
                       for member, (r, p) in answers.items())
        steps.append(((action_us[step] - t0) / 1000, step, order))
    if not steps:
        raise SystemExit("step_timeline.py: no step after the %d-step "
                         "warm-up has a final action and all %d proposals "
                         "in the log" % (warmup, members))

    rows = [
        ("first proposal received", [o[0][0] for _, _, o in steps]),
        ("last proposal published", [max(p for _, p, _ in o)
                                     for _, _, o in steps]),
        ("final action published", [a for a, _, _ in steps]),
        ("a member's own time", [p - r for _, _, o in steps
                                 for r, p, _ in o]),
        ("gap between receives", [b[0] - a[0] for _, _, o in steps
                                  for a, b in zip(o, o[1:])]),
    ]
    print("%d steps after the %d-step warm-up, %d members (ms after the "
          "step was published)" % (len(steps), warmup, members))
    print("%-26s %7s %7s %7s %7s" % ("", "p50", "p90", "p99", "max"))
    for name, values in rows:
        if not values:  # no gaps in a one-member run
            continue
        print("%-26s %7.3f %7.3f %7.3f %7.3f" % (
            name, percentile(values, 0.5), percentile(values, 0.9),
            percentile(values, 0.99), max(values)))

    slowest = args.slowest or max(1, len(steps) // 100)
    ranked = sorted(steps, key=lambda s: (-s[0], s[1]))[:slowest]
    last = collections.Counter(max(o, key=lambda x: x[1])[2]
                               for _, _, o in ranked)
    print("the %d slowest steps: final action, then each member as "
          "member:received-published, in the order they received the step"
          % len(ranked))
    for action, step, order in ranked:
        print("  step %d: %.3f ms |%s" % (step, action, "".join(
            " %d:%.2f-%.2f" % (m, r, p) for r, p, m in order)))
    print("answered last in those steps: %s" % ", ".join(
        "member %d %d times" % (m, n) for m, n in last.most_common()))


if __name__ == "__main__":
    main()
