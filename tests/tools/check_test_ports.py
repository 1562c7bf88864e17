#!/usr/bin/env python3
"""Every LCM port a test's runs take is that test's own.

run_local.sh holds a run's port with a lock file shared by the whole host
(network namespaces included), so two tests that name the same port
collide when ctest runs them at once (each test case of a file runs as a
ctest test of its own, so two cases of one file collide too): one of them is refused ("port ... is
in use by another hbf run on this host"). This check lists every port a
test hands to run_local.sh (`--port P`, `SmallRun(n, steps, P, ...)`,
`make_run(dir, P`, the reliability helpers) and fails when one appears in
more than one test, or lies in the range run_local.sh picks from by itself
(7700-7799). (URLs named only to be refused or parsed take no lock.)

    check_test_ports.py REPOSITORY
"""

import collections
import os
import re
import sys

AUTOMATIC = (7700, 7799)  # launch_scripts/run_local.sh without --port

PATTERNS = [
    re.compile(r"--port (\d{4,5})\b"),
    re.compile(r"SmallRun\(\d+, \d+, (\d{4,5}),"),
    re.compile(r"make_run\([^,]+, (\d{4,5})\b"),
    re.compile(r"StopWithFirst\(\"[^\"]*\", (\d{4,5}),"),
    re.compile(r"KillDuringRun\(dir, (\d{4,5}),"),
    re.compile(r"CheckConsistentRun\(\"[^\"]*\", (\d{4,5}),"),
]


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    users = collections.defaultdict(set)
    for folder, _, files in os.walk(os.path.join(root, "tests")):
        for name in files:
            if not name.endswith((".cc", ".h", ".py", ".sh")):
                continue
            path = os.path.join(folder, name)
            with open(path, errors="replace") as f:
                text = f.read()
            # Each test case of a file is a user of its own: two tests of
            # one file run in parallel too (ctest runs each case alone).
            cases = re.split(r"\n(?=TEST(?:_F)?\()", text)
            for index, case in enumerate(cases):
                name = re.match(r"TEST(?:_F)?\(\w+, (\w+)\)", case)
                user = os.path.relpath(path, root) + (
                    ":" + name.group(1) if name else "")
                for pattern in PATTERNS:
                    for port in pattern.findall(case):
                        users[int(port)].add(user)
    shared = {p: sorted(f) for p, f in users.items() if len(f) > 1}
    for port, files in sorted(shared.items()):
        print("port %d is named by %s" % (port, ", ".join(files)))
    # run_local.sh picks its own ports in 7700-7799: a fixed one there could
    # be taken by a test that lets it choose.
    automatic = sorted(p for p in users if AUTOMATIC[0] <= p <= AUTOMATIC[1])
    for port in automatic:
        print("port %d (%s) is in run_local.sh's automatic range %d-%d"
              % (port, ", ".join(sorted(users[port])), *AUTOMATIC))
    if shared or automatic:
        print("%d port(s) shared between tests, %d in the automatic "
              "range: give each test its own, in 7800-7999"
              % (len(shared), len(automatic)))
        return 1
    print("test ports: %d, none shared" % len(users))
    return 0


if __name__ == "__main__":
    sys.exit(main())
