"""Runs a grid: every cell a run folder, several at once, resumable.

<out>/grid.ini       a copy of the grid description
<out>/runner.log     one line per run started and finished (the run counter)
<out>/runs/<cell>/   the run folder (hbf-sim's or hbf-train-single's files)
                     plus cell.txt (what the cell is) and runner_output.log

A run folder whose `status` is `completed` is never redone. A run cut
off half-way (killed, stopped, failed) that holds a whole-run checkpoint
set of the same command is resumed from its newest set (an ensemble with
run_local.sh --resume, a single learner with hbf-train-single --resume,
docs/resume.md); any other unfinished folder of a cell (no set yet, a
resume that was refused) is deleted and run again. Single-learner folders get their `status` from the runner
(hbf-train-single writes none): `completed` once it exited 0 and wrote
checkpoint.bin.
"""

import datetime
import os
import shutil
import signal
import subprocess
import sys
import time

from . import config as cfg
from . import grid as gridmod

# Learning steps per second of one run, used for the ETA until runs of this
# session have measured better: the 16-member pendulum ensemble after its
# warm-up and a 400-300 single learner on the 2-core development machine
# (docs/experiments.md, "Budget"); pre-learned ensembles do not train, the
# figure is a guess. Other environments are slower.
PRIOR_RATE = {"online": 45.0, "prelearned": 200.0, "single": 400.0}


def now_text():
    return datetime.datetime.now().strftime("%Y-%m-%d %H:%M:%S")


def format_duration(seconds):
    if seconds is None or seconds != seconds:
        return "?"
    seconds = int(round(seconds))
    if seconds >= 3600:
        return "%dh%02dm" % (seconds // 3600, (seconds % 3600) // 60)
    if seconds >= 60:
        return "%dm%02ds" % (seconds // 60, seconds % 60)
    return "%ds" % seconds


def read_status(folder):
    try:
        with open(os.path.join(folder, "status")) as f:
            return f.read().strip()
    except OSError:
        return ""


def write_atomically(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def last_learning_steps(folder):
    """Learning steps done so far, from the tail of episodes.csv (0 if none)."""
    path = os.path.join(folder, "episodes.csv")
    try:
        with open(path, "rb") as f:
            f.seek(0, os.SEEK_END)
            size = f.tell()
            f.seek(max(0, size - 4096))
            lines = f.read().decode(errors="replace").splitlines()
    except OSError:
        return 0
    for line in reversed(lines):
        fields = line.split(",")
        if len(fields) >= 7 and fields[6].strip().isdigit():
            return int(fields[6])
    return 0


def member_steps_missing(folder):
    """member_steps_missing of arbiter_summary.txt (0 when absent)."""
    try:
        with open(os.path.join(folder, "arbiter_summary.txt")) as f:
            for line in f:
                parts = line.split()
                if len(parts) == 2 and parts[0] == "member_steps_missing":
                    return int(parts[1])
    except (OSError, ValueError):
        pass
    return 0


def rate_kind(cell):
    return cell.mode if cell.kind == "ensemble" else "single"


class Runner:
    """Runs the cells of a grid under <out>."""

    def __init__(self, grid, out_dir, build_dir, root, cores=None, jobs=None, retries=1,
                 progress_interval=60.0, rerun_disturbed=False, stream=sys.stdout):
        self.grid = grid
        self.out = os.path.abspath(out_dir)
        self.runs = os.path.join(self.out, "runs")
        self.build = os.path.abspath(build_dir)
        self.root = os.path.abspath(root)
        total = cores if cores else (os.cpu_count() or 2)
        # One ensemble run (16 learners busy on every core) per 2 cores; a
        # single learner takes 1 core.
        self.slots = 2 * jobs if jobs else max(2, total - total % 2)
        self.retries = retries
        # A run in which a member missed steps is valid, but not the
        # undisturbed run of its seed; with this flag it counts as failed.
        self.rerun_disturbed = rerun_disturbed
        self.progress_interval = progress_interval
        self.stream = stream
        self.sim = os.path.join(self.build, "sim", "hbf-sim")
        self.train_single = os.path.join(self.build, "learner", "hbf-train-single")
        self.run_local = os.path.join(self.root, "launch_scripts", "run_local.sh")
        self.measured = {}  # rate kind -> [steps/s of finished runs]
        self.stop_requested = False
        # Cells whose resume was refused: the next attempt starts afresh.
        self.no_resume = set()
        self.resumed = {}  # cell name -> learning steps done when resumed

    # ----- the command of one cell -------------------------------------
    def folder(self, cell):
        return os.path.join(self.runs, cell.name)

    def command(self, cell):
        folder = self.folder(cell)
        if cell.kind == "single":
            args = [self.train_single, "--env", cell.env, "--steps", str(cell.steps),
                    "--seed", str(cell.seed), "--out", folder]
            if cell.grl_env:
                args.append("--grl-compat")
            for key in cfg.ddpg_keys(self.sim):
                args += ["--" + key, cell.params[key]]
            return args
        args = [self.run_local, cell.group_config, "--build-dir", self.build,
                "--run.out", folder, "--run.seed", str(cell.seed),
                "--run.steps", str(cell.steps), "--arbiter.strategy", cell.strategy]
        # ddpg.* overrides of the grid are inside the members' parameters
        # for singles; every override goes to the ensemble as it is.
        args += cfg.overrides_to_args(self.grid.overrides)
        for index, dep in enumerate(cell.member_cells):
            args += ["--member.%d.checkpoint" % index,
                     os.path.join(self.runs, dep, "checkpoint.bin"),
                     "--member.%d.learning" % index, "false"]
        return args

    def signature(self, cell):
        """The command with this machine's folders replaced (for cell.txt)."""
        text = " ".join(self.command(cell))
        for path, name in ((self.runs, "<runs>"), (self.build, "<build>"), (self.root, "<root>")):
            text = text.replace(path, name)
        return text

    def cell_text(self, cell):
        lines = ["kind = %s" % cell.kind, "env = %s" % cell.env,
                 "steps = %d" % cell.steps, "seed = %d" % cell.seed]
        if cell.kind == "ensemble":
            lines += ["mode = %s" % cell.mode, "group = %s" % cell.group,
                      "strategy = %s" % cell.strategy,
                      "group_config = %s" % (
                          os.path.relpath(cell.group_config, self.root)
                          if cell.group_config.startswith(self.root + os.sep) else cell.group_config)]
            if cell.member_cells:
                lines.append("member_runs = %s" % " ".join(cell.member_cells))
        else:
            lines += ["params_id = %s" % cell.params_id,
                      "members = %s" % " ".join(cell.members),
                      "grl_env = %s" % ("true" if cell.grl_env else "false")]
            lines += ["ddpg.%s = %s" % (k, cell.params[k]) for k in cfg.ddpg_keys(self.sim)]
        lines.append("command = %s" % self.signature(cell))
        return "\n".join(lines) + "\n"

    # ----- bookkeeping ---------------------------------------------------
    def log(self, text):
        with open(os.path.join(self.out, "runner.log"), "a") as f:
            f.write("%s %s\n" % (now_text(), text))

    def say(self, text):
        self.stream.write("[exp] %s\n" % text)
        self.stream.flush()

    def is_complete(self, cell):
        folder = self.folder(cell)
        status = read_status(folder)
        if not status.startswith("completed"):
            return False
        # "completed, but members ... were lost": a disturbed run.
        if self.rerun_disturbed and cell.kind == "ensemble" and (
                status != "completed" or member_steps_missing(folder)):
            return False
        try:
            with open(os.path.join(folder, "cell.txt")) as f:
                stored = cfg.parse_ini("[cell]\n" + f.read())["cell"].get("command", "")
        except OSError:
            stored = ""
        if stored and stored != self.signature(cell):
            raise RuntimeError(
                "%s is a completed run of other settings:\n  it ran:  %s\n  now:     %s\n"
                "use another --out, or delete that folder" % (folder, stored, self.signature(cell)))
        return True

    def resumable(self, cell):
        """Whether the cut-off run of `cell` can go on from a checkpoint set:
        a run of the same command with a set's manifest."""
        folder = self.folder(cell)
        if cell.name in self.no_resume:
            return False
        try:
            manifests = [n for n in os.listdir(os.path.join(folder, "resume"))
                         if n.startswith("set_") and n.endswith(".manifest")]
            with open(os.path.join(folder, "cell.txt")) as f:
                stored = cfg.parse_ini("[cell]\n" + f.read())["cell"].get("command", "")
        except OSError:
            return False
        return bool(manifests) and stored == self.signature(cell)

    def start(self, cell):
        folder = self.folder(cell)
        env = dict(os.environ)
        env["HBF_BUILD_DIR"] = self.build
        if self.resumable(cell):
            # Cut off half-way: on from its newest set, appending to its files.
            self.resumed[cell.name] = last_learning_steps(folder)
            output = open(os.path.join(folder, "runner_output.log"), "a")
            output.write("[exp] %s: resuming from its newest checkpoint set\n" % now_text())
            output.flush()
            if cell.kind == "single":
                # The same options (hbf-train-single checks them).
                args = self.command(cell) + ["--resume"]
            else:
                args = [self.run_local, "--resume", folder, "--build-dir", self.build]
            proc = subprocess.Popen(
                args, stdout=output, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                cwd=self.root, env=env)
            output.close()
            self.log("resume %s at %d learning steps" % (cell.name, self.resumed[cell.name]))
            return proc
        self.resumed.pop(cell.name, None)
        if os.path.exists(folder):
            shutil.rmtree(folder)  # half-finished, stopped or failed: redo
        os.makedirs(folder)
        write_atomically(os.path.join(folder, "cell.txt"), self.cell_text(cell))
        output = open(os.path.join(folder, "runner_output.log"), "w")
        proc = subprocess.Popen(self.command(cell), stdout=output, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, cwd=self.root, env=env)
        output.close()
        self.log("start %s" % cell.name)
        return proc

    def finish(self, cell, code, wall):
        folder = self.folder(cell)
        if cell.kind == "single":
            ok = code == 0 and os.path.isfile(os.path.join(folder, "checkpoint.bin"))
            write_atomically(os.path.join(folder, "status"),
                             "completed\n" if ok else "failed: hbf-train-single exit code %d\n" % code)
        status = read_status(folder) or "no status"
        # run_local.sh exit 4: completed, but a learner failed: a flawed run.
        if status.startswith("completed, but") and self.rerun_disturbed:
            status = "disturbed: " + status
        if status == "completed" and code != 0:
            status = "completed (run_local.sh exit code %d: see %s/runner_output.log)" % (code, cell.name)
        missing = member_steps_missing(folder) if cell.kind == "ensemble" else 0
        if status == "completed" and missing:
            if self.rerun_disturbed:
                status = "disturbed: %d member-steps missing" % missing
            else:
                status = "completed (%d member-steps missing)" % missing
        self.log("end %s code=%d wall_s=%.1f status=%s" % (cell.name, code, wall, status))
        if cell.name in self.resumed and code == 2:
            # The resume was refused (no usable set, other versions): the
            # next attempt runs the cell afresh.
            self.no_resume.add(cell.name)
            status = "resume refused (see %s/runner_output.log)" % cell.name
        if status == "completed":
            rate = (cell.steps - self.resumed.get(cell.name, 0)) / max(wall, 1e-6)
            self.measured.setdefault(rate_kind(cell), []).append(rate)
        return status

    def rate(self, kind):
        values = self.measured.get(kind)
        if values:
            return sum(values) / len(values)
        return PRIOR_RATE[kind]

    def eta(self, pending, running):
        """Seconds left: the work (core-seconds) left over the cores."""
        work = 0.0
        for cell in pending:
            work += cell.steps / self.rate(rate_kind(cell)) * cell.cores()
        for cell, proc, started in running:
            done = last_learning_steps(self.folder(cell))
            work += max(0, cell.steps - done) / self.rate(rate_kind(cell)) * cell.cores()
        return work / self.slots

    def progress(self, total, done, failed, pending, running, started_at):
        elapsed = time.time() - started_at
        parts = []
        for cell, proc, t0 in running:
            steps = last_learning_steps(self.folder(cell))
            parts.append("%s %d%%" % (cell.name, 100 * steps // max(1, cell.steps)))
        self.say("%d/%d runs done%s | %d running | elapsed %s | ETA %s%s" % (
            done, total, (", %d failed" % failed) if failed else "", len(running),
            format_duration(elapsed), format_duration(self.eta(pending, running)),
            (" | " + ", ".join(parts)) if parts else ""))

    # ----- the loop ------------------------------------------------------
    def run(self, cells, dry_run=False):
        """Runs every cell not yet completed; returns the number that failed."""
        os.makedirs(self.runs, exist_ok=True)
        shutil.copyfile(self.grid.path, os.path.join(self.out, "grid.ini"))
        done_names = set()
        pending = []
        for cell in cells:
            if self.is_complete(cell):
                done_names.add(cell.name)
            else:
                pending.append(cell)
        total = len(cells)
        self.say("%d runs in the grid: %d completed before, %d to run, %d cores in use" % (
            total, len(done_names), len(pending), self.slots))
        if dry_run:
            for cell in pending:
                self.say("would run %s: %s" % (cell.name, self.signature(cell)))
            self.say("estimated time: %s" % format_duration(self.eta(pending, [])))
            return 0
        failed_names = set()
        attempts = {}
        running = []  # (cell, Popen, start time)
        started_at = time.time()
        last_progress = 0.0

        def on_signal(signum, frame):
            self.stop_requested = True

        old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        try:
            while (pending or running) and not self.stop_requested:
                used = sum(c.cores() for c, _, _ in running)
                for cell in list(pending):
                    if any(d in failed_names for d in cell.deps):
                        pending.remove(cell)
                        failed_names.add(cell.name)
                        self.log("skip %s: a member run failed" % cell.name)
                        self.say("skipped %s: a member run failed" % cell.name)
                        continue
                    if not all(d in done_names for d in cell.deps):
                        continue
                    if used + cell.cores() > self.slots and (running or used > 0):
                        continue
                    pending.remove(cell)
                    running.append((cell, self.start(cell), time.time()))
                    used += cell.cores()
                    attempts[cell.name] = attempts.get(cell.name, 0) + 1
                changed = False
                for entry in list(running):
                    cell, proc, t0 = entry
                    code = proc.poll()
                    if code is None:
                        continue
                    running.remove(entry)
                    changed = True
                    if self.stop_requested:
                        self.log("stopped %s" % cell.name)
                        break
                    status = self.finish(cell, code, time.time() - t0)
                    if status.startswith("completed"):
                        done_names.add(cell.name)
                        self.say("finished %s in %s (%s)" % (
                            cell.name, format_duration(time.time() - t0), status))
                    elif attempts[cell.name] <= self.retries:
                        self.say("%s: %s; running it again" % (cell.name, status))
                        pending.insert(0, cell)
                    else:
                        failed_names.add(cell.name)
                        self.say("%s: %s (see %s)" % (cell.name, status, self.folder(cell)))
                now = time.time()
                if changed or now - last_progress >= self.progress_interval:
                    self.progress(total, len(done_names), len(failed_names), pending, running,
                                  started_at)
                    last_progress = now
                time.sleep(0.2)
        finally:
            if running:
                self.say("stopping %d run(s) at the end of their episodes; next time they "
                         "resume from their newest checkpoint set (a run without one is "
                         "redone)" % len(running))
                for cell, proc, _ in running:
                    if proc.poll() is None:
                        proc.send_signal(signal.SIGTERM)
                deadline = time.time() + 60
                for cell, proc, _ in running:
                    try:
                        proc.wait(timeout=max(1, deadline - time.time()))
                    except subprocess.TimeoutExpired:
                        proc.kill()
                        proc.wait()
                    self.log("stopped %s" % cell.name)
            for s, handler in old.items():
                signal.signal(s, handler)
        if self.stop_requested:
            self.say("stopped: %d/%d runs done" % (len(done_names), total))
            return -1
        self.say("all done: %d/%d runs completed, %d failed, in %s" % (
            len(done_names), total, len(failed_names), format_duration(time.time() - started_at)))
        return len(failed_names)
