#!/usr/bin/env python3
"""How the speed of a run changes over it (a benchmark helper).

  rate_over_run.py RUN_FOLDER [--windows N]

Cuts the run's learning steps into N windows (default 8) and prints, for
each: the learning steps per second over the window alone (from
episodes.csv wall_s: the test episodes inside it count in its time, as
they do in the run), the same as the running mean since the start (what
the summary's steps/s and the old progress line gave), the members' mean
wall and thread-CPU time of one update in it (learner_NN.csv, weighted by
updates) and the updates per learning step, and the replay memory's size
at its end. So a falling rate says whether the members' updates got dearer
(the replay memory's growth: caches, TLB) or whether the mean only fell
from the cheap steps before training started (ddpg.observation_steps).
Only the files of a run folder are read: no build, no bus.
"""
import argparse
import csv
import os
import sys


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def learner_files(run):
    return sorted(os.path.join(run, n) for n in os.listdir(run)
                  if n.startswith("learner_") and n.endswith(".csv"))


def main(argv):
    parser = argparse.ArgumentParser(prog="rate_over_run.py")
    parser.add_argument("run")
    parser.add_argument("--windows", type=int, default=8)
    args = parser.parse_args(argv)
    try:
        episodes = read_csv(os.path.join(args.run, "episodes.csv"))
        learners = [read_csv(p) for p in learner_files(args.run)]
    except OSError as e:
        print("rate_over_run.py: %s" % e, file=sys.stderr)
        return 2
    if not episodes or args.windows < 1:
        print("rate_over_run.py: %s has no episodes" % args.run,
              file=sys.stderr)
        return 2
    total = int(episodes[-1]["learning_steps"])
    edges = [total * (k + 1) // args.windows for k in range(args.windows)]
    # Per episode: its end in learning steps and wall seconds.
    ends = [(int(e["learning_steps"]), float(e["wall_s"])) for e in episodes]
    print("learning steps | steps/s in the window | running mean | update "
          "us (wall / CPU) | updates per step | replay size")
    start_steps, start_wall, window = 0, 0.0, 0
    for i, (steps, wall) in enumerate(ends):
        # The window ends with the last episode that reaches its edge.
        last = i + 1 == len(ends)
        if steps < edges[window] and not last:
            continue
        updates = wall_us = cpu_us = 0.0
        replay = 0
        for rows in learners:
            for row in rows[:len(ends)]:
                episode = int(row["episode"])
                if episode >= len(ends):
                    continue
                done = ends[episode][0]
                before = ends[episode - 1][0] if episode > 0 else 0
                if before >= start_steps and done <= steps and \
                        row["test"] in ("0", "false"):
                    n = float(row["updates"])
                    updates += n
                    wall_us += n * float(row["update_us"])
                    cpu_us += n * float(row["update_cpu_us"])
                    if done == steps:
                        replay = max(replay, int(row["replay_size"]))
        span = wall - start_wall
        rate = (steps - start_steps) / span if span > 0 else float("nan")
        mean = steps / wall if wall > 0 else float("nan")
        member_steps = (steps - start_steps) * max(1, len(learners))
        print("%6d-%-6d | %8.1f | %8.1f | %7.0f / %-7.0f | %5.2f | %d" % (
            start_steps, steps, rate, mean,
            wall_us / updates if updates else 0,
            cpu_us / updates if updates else 0,
            updates / member_steps if member_steps else 0, replay))
        start_steps, start_wall = steps, wall
        window += 1
        if window == len(edges):
            break
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
