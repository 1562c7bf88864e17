#!/usr/bin/env python3
"""Checks the include side of hbf's layers (docs/architecture.md,
"Libraries"); cmake/HbfLayers.cmake checks the link side.

* common/ includes no component header (sim/, learner/, arbiter/, run/).
* common/'s hbf_base files include no LCM header.
* The algorithm libraries (hbf_envs, hbf_learner, hbf_arbiter) include no
  LCM header, no message type, nothing of run/ and no process header.
* The monitor's state and screen (hbf_monitor) know no bus and no
  terminal: only hbf_top_process does.

  check_layers.py SOURCE_DIR
"""
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)

# Files of each folder that are not part of its algorithm library: process
# adapters, mains and tools, which sit above the protocol layer.
NOT_ALGORITHMS = {
    # hbf_openloop (the open-loop tool) drives plant processes over the bus
    # with --env external.
    "sim": {"sim_process", "sim_main", "openloop", "openloop_main",
            "run_checkpointer", "resume_point"},
    "learner": {"learner_process", "learner_main", "train_single_main",
                "single_trainer", "actor_inspection", "inspect_actor_main"},
    # hbf_arbiter_offline (the offline tool) reads LCM logs.
    "arbiter": {"arbiter_process", "arbiter_main", "offline_main",
                "offline_options", "offline_replay", "lcm_log_events",
                "proposal_csv_reader", "decision_csv_writer"},
}
# Files of common/ that form hbf_bus (or are mains linking it).
COMMON_BUS = {"lcm_bus", "channel_filter", "logger_main",
              "checkpoint_request_main"}
# Files of monitor/ that form hbf_monitor (message structs only, no bus).
MONITOR_STATE = {"monitor_state", "screen"}


def includes(path):
    return INCLUDE.findall(path.read_text(encoding="utf-8"))


def main():
    root = pathlib.Path(sys.argv[1])
    problems = []
    for path in sorted((root / "common").glob("*.[ch]*")):
        for inc in includes(path):
            if inc.split("/")[0] in ("sim", "learner", "arbiter", "run"):
                problems.append(f"{path.relative_to(root)}: includes {inc}: "
                                "common/ must not know the components")
            if path.stem not in COMMON_BUS and (
                    inc.startswith("lcm/") or inc.startswith("hbf/")):
                problems.append(f"{path.relative_to(root)}: includes {inc}: "
                                "hbf_base does not know LCM")
    for folder, skip in NOT_ALGORITHMS.items():
        for path in sorted((root / folder).glob("*.[ch]*")):
            stem = path.stem
            if stem in skip:
                continue
            for inc in includes(path):
                bad = (inc.startswith("lcm/") or inc.startswith("hbf/") or
                       inc.startswith("run/") or inc.endswith("_process.h") or
                       inc == "common/lcm_bus.h")
                if bad:
                    problems.append(f"{path.relative_to(root)}: includes "
                                    f"{inc}: algorithms do not know LCM or "
                                    "the protocol layer")
    for path in sorted((root / "monitor").glob("*.[ch]*")):
        if path.stem not in MONITOR_STATE:
            continue
        for inc in includes(path):
            if (inc.startswith("lcm/") or inc == "common/lcm_bus.h" or
                    inc.endswith("_process.h") or inc == "monitor/terminal.h"):
                problems.append(f"{path.relative_to(root)}: includes {inc}: "
                                "the monitor's state and screen know no bus "
                                "and no terminal")
    for p in problems:
        print(p)
    if problems:
        print(f"layers: {len(problems)} problem(s)")
        return 1
    print("layers: no problem")
    return 0


if __name__ == "__main__":
    sys.exit(main())
