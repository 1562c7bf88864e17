#!/usr/bin/python3
"""Loads a logged run's proposals and final actions into numpy arrays.

    python/examples/proposals_to_numpy.py RUN_FOLDER|LOG_FILE

steps:     (S,)       the decided steps, in order
test:      (S,)       True for a step of a test episode
final:     (S, k)     the executed action of each step
received:  (S, N)     final_action_t.received (1 usable, 0 missing, 2 invalid)
proposals: (S, N, k)  each member's proposal of each step; NaN where none
                      was logged

Prints the shapes and, per member, how far its proposals lay from the
executed action on average. Needs a build (the generated message types,
see hbf_log) and Debian's python3-numpy.
"""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)),
                                ".."))
import hbf_log  # noqa: E402


def load(path):
    """The arrays above (a dict) for the first run announced in the log."""
    run = None
    actions = {}
    proposals = []
    for event in hbf_log.read(path):
        m = event.message
        if event.channel == "HBF_RUN" and run is None:
            run = m
        elif run is None or m is None or getattr(m, "run_id", None) != run.run_id:
            continue
        elif event.channel == "HBF_ACTION":
            actions.setdefault(m.step, m)  # a repeated decision is equal
        elif event.channel.startswith("HBF_PROPOSAL_"):
            proposals.append(m)
    if run is None:
        raise ValueError("%s: no HBF_RUN announcement" % path)
    steps = np.array(sorted(actions), dtype=np.int64)
    index = {int(s): i for i, s in enumerate(steps)}
    n, k = run.num_members, run.action_dim
    final = np.array([actions[s].action for s in steps], dtype=np.float32)
    received = np.array([actions[s].received for s in steps], dtype=np.int8)
    test = np.array([actions[s].test for s in steps], dtype=bool)
    table = np.full((len(steps), n, k), np.nan, dtype=np.float32)
    for p in proposals:
        i = index.get(p.step)
        if i is not None and 0 <= p.member < n and len(p.action) == k:
            table[i, p.member, :] = p.action
    return {"run": run, "steps": steps, "test": test, "final": final.reshape(-1, k),
            "received": received.reshape(-1, n), "proposals": table}


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(sys.argv) == 2 else 2
    path = sys.argv[1]
    if os.path.isdir(path):
        path = os.path.join(path, "run.lcmlog")
    try:
        data = load(path)
    except (OSError, ValueError) as e:
        print("proposals_to_numpy.py: error: %s" % e, file=sys.stderr)
        return 2
    run = data["run"]
    print("run %d: %s, %d members, strategy %s" % (run.run_id, run.env,
                                                   run.num_members, run.strategy))
    for name in ("steps", "test", "final", "received", "proposals"):
        print("%-9s %s %s" % (name, data[name].dtype, data[name].shape))
    distance = np.abs(data["proposals"] - data["final"][:, None, :]).mean(axis=2)
    for m in range(run.num_members):
        d = distance[:, m]
        d = d[~np.isnan(d)]
        mean = "%.4f" % d.mean() if len(d) else "-"
        print("member %2d: %d proposals, mean |proposal - executed| %s"
              % (m, len(d), mean))
    return 0


if __name__ == "__main__":
    sys.exit(main())
