"""A real short run for the Python tools' tests: 4 pendulum members of
32-32, started with launch_scripts/run_local.sh (the test runs inside a
private network namespace, tests/tools/run_in_netns.sh)."""

import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
BUILD = os.environ.get("HBF_BUILD_DIR", os.path.join(ROOT, "build"))


def make_run(folder, port, run_id, log=False, steps=600):
    """Runs a whole run into `folder`; returns run_local.sh's output.
    Raises AssertionError with the output when it does not exit 0."""
    command = [os.path.join(ROOT, "launch_scripts", "run_local.sh"),
               os.path.join(ROOT, "configs", "pendulum", "pendulum.ini"),
               "--port", str(port), "--run.run_id", str(run_id),
               "--run.members", "4", "--run.steps", str(steps),
               "--run.test_interval", "2", "--ddpg.layer1", "32",
               "--ddpg.layer2", "32", "--ddpg.observation_steps", "200",
               "--run.record_actions", "true", "--run.out", folder]
    if log:
        command.append("--log")
    env = dict(os.environ, HBF_BUILD_DIR=BUILD)
    done = subprocess.run(command, cwd=ROOT, env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=100)
    if done.returncode != 0:
        raise AssertionError("run_local.sh exited %d:\n%s"
                             % (done.returncode, done.stdout))
    return done.stdout
