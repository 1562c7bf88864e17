"""The experiment runner for real: resume after a kill, pre-learned members.

Needs the hbf binaries (HBF_BUILD_DIR, default <repo>/build) and a private
network namespace with a multicast route (ctest runs it through
tests/tools/run_in_netns.sh). Tiny ensembles: 4 pendulum members of 32-32,
100 observation steps, 300 learning steps, a test episode after every
learning episode.
"""

import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
HBF_EXP = os.path.join(ROOT, "experiments", "hbf-exp")
BUILD = os.environ.get("HBF_BUILD_DIR", os.path.join(ROOT, "build"))
sys.path.insert(0, os.path.join(ROOT, "experiments"))
from hbf_exp import config as cfg  # noqa: E402

GROUP = """include = {pendulum}

[run]
members = 4

[ddpg]
layer1 = 32
layer2 = 32
observation_steps = 100

[member.1]
actor_lr = 1e-3
[member.2]
activation = softmax
[member.3]
reward_scale = 0.1
"""

GRID = """[grid]
strategies = DC, DC-ED-DC
groups = tiny: tiny.ini
modes = {modes}
seeds = {seeds}
steps = 300
{extra}
[set]
run.test_interval = 1
"""


def exp(*args, **kwargs):
    return subprocess.run([sys.executable, HBF_EXP] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, **kwargs)


def starts(out):
    """{cell: number of 'start' lines} of runner.log."""
    counts = {}
    with open(os.path.join(out, "runner.log")) as f:
        for line in f:
            m = re.search(r" start (\S+)$", line.strip())
            if m:
                counts[m.group(1)] = counts.get(m.group(1), 0) + 1
    return counts


def read(path):
    with open(path) as f:
        return f.read()


def status(folder):
    try:
        with open(os.path.join(folder, "status")) as f:
            return f.read().strip()
    except OSError:
        return ""


class RunnerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        for b in ("sim/hbf-sim", "arbiter/hbf-arbiter", "learner/hbf-learner",
                  "learner/hbf-train-single"):
            if not os.access(os.path.join(BUILD, b), os.X_OK):
                raise unittest.SkipTest("%s not built" % b)

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="hbf-exp-test-")
        with open(os.path.join(self.dir, "tiny.ini"), "w") as f:
            f.write(GROUP.format(pendulum=os.path.join(ROOT, "configs", "pendulum", "pendulum.ini")))

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def write_grid(self, name, modes="online", seeds="1-2", extra=""):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(GRID.format(modes=modes, seeds=seeds, extra=extra))
        return path

    def run_grid(self, grid, out):
        # --rerun-disturbed: a member that misses a step (a start-up race on
        # a loaded machine) changes the run; redo such runs so that every
        # run is the undisturbed run of its seed.
        done = exp("run", grid, "--out", out, "--build-dir", BUILD, "--jobs", "1",
                   "--progress-interval", "5", "--rerun-disturbed", "--retries", "3")
        self.assertEqual(done.returncode, 0, done.stdout)
        return done.stdout

    def kill_when_a_set_is_written(self, grid, out, prefix, at_least):
        """Runs `grid` into `out` and kills the runner and all it started
        (SIGKILL, as the end of a session does) once a cell whose name
        starts with `prefix` committed a set numbered `at_least` or more;
        returns that cell."""
        proc = subprocess.Popen([sys.executable, HBF_EXP, "run", grid, "--out", out, "--build-dir",
                                 BUILD, "--jobs", "1"], stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, start_new_session=True)
        deadline = time.time() + 120
        found = None
        runs = os.path.join(out, "runs")
        while found is None and time.time() < deadline and proc.poll() is None:
            for c in (os.listdir(runs) if os.path.isdir(runs) else []):
                resume = os.path.join(runs, c, "resume")
                if c.startswith(prefix) and os.path.isdir(resume) and any(
                        n.endswith(".manifest") and int(n[4:10]) >= at_least
                        for n in os.listdir(resume)):
                    found = c
            if found is None:
                time.sleep(0.02)
        if found is not None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        self.assertIsNotNone(found, "the runner ended before it could be killed")
        time.sleep(0.5)
        return found

    def report(self, out, report_dir):
        done = exp("report", out, "--out", report_dir)
        self.assertEqual(done.returncode, 0, done.stdout)
        return (read(os.path.join(report_dir, "report.md")),
                read(os.path.join(report_dir, "end_performance.csv")))

    def test_resume_after_kill_gives_the_same_report(self):
        grid = self.write_grid("grid.ini")
        whole = os.path.join(self.dir, "whole")
        output = self.run_grid(grid, whole)
        self.assertIn("4/4 runs completed, 0 failed", output)
        self.assertEqual(len(starts(whole)), 4)

        # The same grid, killed (SIGKILL to the runner and every process it
        # started) while its second run is under way.
        cut = os.path.join(self.dir, "cut")
        proc = subprocess.Popen([sys.executable, HBF_EXP, "run", grid, "--out", cut, "--build-dir",
                                 BUILD, "--jobs", "1", "--rerun-disturbed", "--retries", "3"],
                                stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, start_new_session=True)
        deadline = time.time() + 120
        killed = False
        while time.time() < deadline and proc.poll() is None:
            if os.path.exists(os.path.join(cut, "runner.log")):
                counts = starts(cut)
                folders = [os.path.join(cut, "runs", n) for n in counts]
                done = [f for f in folders if status(f) == "completed"]
                if len(counts) >= 2 and len(done) == len(counts) - 1:
                    busy = [f for f in folders if status(f) != "completed"][0]
                    if os.path.exists(os.path.join(busy, "episodes.csv")):
                        os.killpg(proc.pid, signal.SIGKILL)
                        killed = True
                        break
            time.sleep(0.05)
        proc.wait()
        self.assertTrue(killed, "the runner ended before it could be killed")
        time.sleep(0.5)
        before = starts(cut)
        finished = {n: os.stat(os.path.join(cut, "runs", n, "status")).st_mtime_ns
                    for n in before if status(os.path.join(cut, "runs", n)) == "completed"}
        half = [n for n in before if n not in finished]
        self.assertEqual(len(finished), 1)
        self.assertEqual(len(half), 1)

        output = self.run_grid(grid, cut)
        self.assertIn("1 completed before, 3 to run", output)
        after = starts(cut)
        self.assertEqual(len(after), 4)
        for name, mtime in finished.items():
            self.assertEqual(after[name], before[name], "a finished run was redone")
            self.assertEqual(os.stat(os.path.join(cut, "runs", name, "status")).st_mtime_ns, mtime)
        self.assertGreater(after[half[0]], before[half[0]], "the half-finished run was not redone")
        # A third call has nothing to do.
        output = self.run_grid(grid, cut)
        self.assertIn("4 completed before, 0 to run", output)
        self.assertEqual(starts(cut), after)

        md_whole, csv_whole = self.report(whole, os.path.join(self.dir, "report_whole"))
        md_cut, csv_cut = self.report(cut, os.path.join(self.dir, "report_cut"))
        self.assertEqual(md_whole, md_cut)
        self.assertEqual(csv_whole, csv_cut)
        self.assertIn("| BASE | DC |", md_whole)
        self.assertTrue(os.path.isfile(os.path.join(self.dir, "report_cut", "curves_pendulum_online_tiny.png")))

    def test_a_cut_off_ensemble_run_resumes_from_its_newest_set(self):
        # One ensemble run that writes a whole-run checkpoint set after
        # every learning episode (docs/resume.md).
        grid = os.path.join(self.dir, "sets.ini")
        with open(grid, "w") as f:
            f.write("[grid]\nstrategies = DC-ED-DC\ngroups = tiny: tiny.ini\n"
                    "modes = online\nseeds = 1\nsteps = 1500\n[set]\n"
                    "run.test_interval = 2\nrun.checkpoint_every_episodes = 1\n")
        whole = os.path.join(self.dir, "whole")
        self.run_grid(grid, whole)
        cut = os.path.join(self.dir, "cut")
        cell = self.kill_when_a_set_is_written(grid, cut, "", 3)
        self.assertEqual(os.listdir(os.path.join(cut, "runs")), [cell])
        self.assertNotEqual(status(os.path.join(cut, "runs", cell)), "completed")
        self.run_grid(grid, cut)
        log = read(os.path.join(cut, "runner.log"))
        self.assertIn(" resume %s at " % cell, log)
        self.assertEqual(starts(cut)[cell], 1, "the cut-off run was redone, not resumed")
        self.assertIn("resumed 1 time", read(os.path.join(cut, "runs", cell, "summary.txt")))
        md_whole, csv_whole = self.report(whole, os.path.join(self.dir, "report_whole"))
        md_cut, csv_cut = self.report(cut, os.path.join(self.dir, "report_cut"))
        self.assertEqual(csv_whole, csv_cut)
        whole_results = read(os.path.join(whole, "runs", cell, "results.csv")).splitlines()
        cut_results = read(os.path.join(cut, "runs", cell, "results.csv")).splitlines()
        strip = lambda rows: [",".join(r.split(",")[:3]) for r in rows]  # noqa: E731
        self.assertEqual(strip(whole_results), strip(cut_results))
        self.assertGreater(len(whole_results), 5)

    def test_a_cut_off_single_learner_resumes_from_its_newest_set(self):
        # The group's member 1 alone (hbf-train-single writes a set every
        # 10 learning episodes, docs/resume.md "A single learner").
        grid = os.path.join(self.dir, "single.ini")
        with open(grid, "w") as f:
            f.write("[grid]\nstrategies = DC\ngroups = tiny: tiny.ini\n"
                    "modes = online\nseeds = 1\nsteps = 4000\nsingles = tiny:1\n")
        whole = os.path.join(self.dir, "whole")
        self.run_grid(grid, whole)
        cut = os.path.join(self.dir, "cut")
        single = self.kill_when_a_set_is_written(grid, cut, "single_", 15)
        folder = os.path.join(cut, "runs", single)
        self.assertNotEqual(status(folder), "completed")
        self.run_grid(grid, cut)
        log = read(os.path.join(cut, "runner.log"))
        self.assertIn(" resume %s at " % single, log)
        self.assertEqual(starts(cut)[single], 1, "the cut-off single was redone, not resumed")
        self.assertEqual(status(folder), "completed")
        self.assertIn("resuming from checkpoint set", read(os.path.join(folder, "runner_output.log")))
        strip = lambda rows: [",".join(r.split(",")[:-1]) for r in rows]  # noqa: E731
        for name in ("results.csv", "episodes.csv"):
            a = read(os.path.join(whole, "runs", single, name)).splitlines()
            b = read(os.path.join(folder, name)).splitlines()
            self.assertEqual(strip(a), strip(b), name)
            self.assertGreater(len(a), 3)
        self.assertFalse(os.path.exists(os.path.join(folder, "resume")))

    def test_prelearned_members_load_their_checkpoints(self):
        grid = self.write_grid("pre.ini", modes="prelearned", seeds="1",
                               extra="single_steps = 1000\nprelearned_steps = 200")
        out = os.path.join(self.dir, "pre")
        output = self.run_grid(grid, out)
        # 4 singles (one per member) and 2 ensembles.
        self.assertIn("6/6 runs completed, 0 failed", output)
        runs = os.path.join(out, "runs")
        singles = sorted(n for n in os.listdir(runs) if n.startswith("single_"))
        self.assertEqual(len(singles), 4)
        for strategy in ("DC", "DC-ED-DC"):
            folder = os.path.join(runs, "prelearned_tiny_%s_n200_s1" % strategy)
            self.assertEqual(status(folder), "completed")
            config = cfg.parse_ini(read(os.path.join(folder, "config.ini")))
            for m in range(4):
                self.assertEqual(config["member.%d" % m]["learning"], "false")
                log = read(os.path.join(folder, "logs", "learner_%02d.log" % m))
                self.assertIn("learning off", log)
                self.assertIn("checkpoint.bin", log)
                # A pre-learned member never trains: 0 updates in every episode.
                rows = read(os.path.join(folder, "learner_%02d.csv" % m)).splitlines()
                header = rows[0].split(",")
                updates = header.index("updates")
                self.assertTrue(len(rows) > 2)
                self.assertEqual({r.split(",")[updates] for r in rows[1:]}, {"0"})
        # The checkpoint of member 0 is the single run of member 0's parameters.
        conf = cfg.effective_config(os.path.join(BUILD, "sim", "hbf-sim"),
                                    [os.path.join(self.dir, "tiny.ini")], [("run.test_interval", "1")])
        pid = cfg.params_hash("pendulum", False, cfg.member_params(conf, 0))
        config = cfg.parse_ini(read(os.path.join(runs, "prelearned_tiny_DC_n200_s1", "config.ini")))
        self.assertEqual(config["member.0"]["checkpoint"],
                         os.path.join(runs, "single_%s_n1000_s1" % pid, "checkpoint.bin"))
        done = exp("report", out, "--out", os.path.join(self.dir, "report"))
        self.assertEqual(done.returncode, 0, done.stdout)
        md = read(os.path.join(self.dir, "report", "report.md"))
        self.assertIn("pre-learned *tiny*", md)
        self.assertIn("Single policies", md)
        self.assertEqual(md.count("| tiny:"), 4)  # one row per single parameterization

    def test_rank_a_pool_into_table2_groups(self):
        # A pool of 24 random tiny parameterizations, one single run each.
        with open(os.path.join(self.dir, "base.ini"), "w") as f:
            f.write("include = %s\n[ddpg]\nlayer1 = 32\nlayer2 = 32\nobservation_steps = 100\n"
                    % os.path.join(ROOT, "configs", "pendulum", "pendulum.ini"))
        done = exp("random", "--include", "../base.ini", "--count", "1", "--seed", "3", "--members",
                   "24", "--out", os.path.join(self.dir, "pool"))
        self.assertEqual(done.returncode, 0, done.stdout)
        pool = os.path.join(self.dir, "pool", "random_003.ini")
        text = read(pool).replace("layer1 = ", "# layer1 = ").replace("layer2 = ", "# layer2 = ")
        with open(pool, "w") as f:
            f.write(text)  # keep every member at 32-32 (fast)
        grid = os.path.join(self.dir, "pool_grid.ini")
        with open(grid, "w") as f:
            f.write("[grid]\ngroups = pool: pool/random_003.ini\nmodes =\nseeds = 1\n"
                    "steps = 1000\nsingles = all\n")
        out = os.path.join(self.dir, "pool_runs")
        self.assertIn("24/24 runs completed", self.run_grid(grid, out))
        groups = os.path.join(self.dir, "groups")
        done = exp("rank", pool, "--runs", out, "--out", groups, "--build-dir", BUILD)
        self.assertEqual(done.returncode, 0, done.stdout)
        ranking = [line.split(",") for line in read(os.path.join(groups, "ranking.csv")).splitlines()[1:]]
        order = [int(r[1]) for r in ranking]
        ends = [float(r[3]) for r in ranking]
        self.assertEqual(sorted(order), list(range(24)))
        self.assertEqual(ends, sorted(ends, reverse=True))
        sim = os.path.join(BUILD, "sim", "hbf-sim")
        pool_conf = cfg.effective_config(sim, [pool])
        pool_params = [cfg.member_params(pool_conf, m) for m in range(24)]
        expected = {"good": order[:12] + [order[12 + p] for p in (0, 3, 6, 9)],
                    "mid": [order[p] for p in (0, 1, 3, 4, 6, 7, 9, 10)]
                    + [order[12 + p] for p in (0, 1, 3, 4, 6, 7, 9, 10)],
                    "bad": [order[p] for p in (0, 3, 6, 9)] + order[12:]}
        for name, members in expected.items():
            conf = cfg.effective_config(sim, [os.path.join(groups, name + ".ini")])
            self.assertEqual(cfg.members(conf), 16)
            got = [cfg.member_params(conf, m) for m in range(16)]
            self.assertEqual(got, [pool_params[i] for i in sorted(members)], name)


if __name__ == "__main__":
    unittest.main()
