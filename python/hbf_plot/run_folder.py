"""Reading a run folder's CSV files for the figures."""

import configparser
import csv
import math
import os

# config.ini's first line, when hbf-sim was given configuration files
# (run/run_folder.h, kConfigFilesComment).
CONFIG_FILES_COMMENT = "# configuration files:"


class NotARunError(ValueError):
    """The folder is not an hbf run folder (or does not exist)."""


class RunFolder:
    """A run folder written by hbf-sim, hbf-arbiter and the learners
    (docs/running.md, "The run folder")."""

    # What every run folder holds from its start (hbf-sim writes them).
    MARKERS = ("config.ini", "status", "episodes.csv")

    def __init__(self, path):
        """Raises NotARunError naming what is missing when `path` is not a
        run folder."""
        if not os.path.isdir(path):
            raise NotARunError("%s is not a folder" % path)
        missing = [m for m in self.MARKERS
                   if not os.path.isfile(os.path.join(path, m))]
        if missing:
            raise NotARunError(
                "%s is not an hbf run folder: it has no %s (a run folder "
                "holds %s)" % (path, ", ".join(missing),
                               ", ".join(self.MARKERS)))
        self.path = path
        self._config = None  # config.ini, once read

    def file(self, name):
        """The path of `name` in the folder."""
        return os.path.join(self.path, name)

    def has(self, name):
        """True when the folder holds the file `name`."""
        return os.path.isfile(self.file(name))

    def learner_files(self):
        """(member, file name) of every learner_NN.csv, by member."""
        found = []
        for name in os.listdir(self.path):
            if (name.startswith("learner_") and name.endswith(".csv") and
                    name[8:-4].isdigit()):
                found.append((int(name[8:-4]), name))
        return sorted(found)

    def config(self):
        """config.ini as {section: {key: value}}, read once (it does not
        change after the run started). Raises configparser.Error naming the
        line of a file that does not parse."""
        if self._config is None:
            parser = configparser.ConfigParser(interpolation=None,
                                               strict=False)
            with open(self.file("config.ini")) as f:
                parser.read_string(f.read(), source=self.file("config.ini"))
            self._config = {name: dict(parser[name])
                            for name in parser.sections()}
        return self._config

    def config_files(self):
        """The configuration files the run was started with, by base name
        (config.ini's first line; [] for runs before it was written)."""
        with open(self.file("config.ini")) as f:
            first = f.readline().strip()
        if not first.startswith(CONFIG_FILES_COMMENT):
            return []
        names = first[len(CONFIG_FILES_COMMENT):].split(" (then ")[0]
        return [os.path.basename(n) for n in names.split()]

    def caption(self):
        """What the run is, in one line for every figure (a PNG copied
        into a slide still says which run it shows): the environment, the
        configuration files (or a campaign cell's group), the strategy,
        the members, the seed, the budget, the mode and the run id."""
        config = self.config()
        run = config.get("run", {})
        parts = [run.get("env", "?")]
        files = self.config_files()
        if files:
            parts.append("+".join(files))
        cell = self._cell()
        if cell.get("group"):
            parts.append("%s group" % cell["group"])
        parts.append(config.get("arbiter", {}).get("strategy", "?"))
        parts.append("%s members" % run.get("members", "?"))
        parts.append("seed %s" % run.get("seed", "?"))
        parts.append("%s steps" % run.get("steps", "?"))
        if run.get("mode") == "realtime":
            parts.append("real time: period %s ms, deadline %s ms, time "
                         "scale %s" % (run.get("control_period_ms", "?"),
                                       run.get("action_deadline_ms", "?"),
                                       run.get("time_scale", "1")))
        else:
            parts.append(run.get("mode", "lockstep"))
        parts.append("run %s" % run.get("run_id", "?"))
        return " \u00b7 ".join(parts)

    def _cell(self):
        """A campaign cell's cell.txt (hbf-exp) as a dict; {} without one."""
        if not self.has("cell.txt"):
            return {}
        cell = {}
        with open(self.file("cell.txt")) as f:
            for line in f:
                key, _, value = line.partition("=")
                cell[key.strip()] = value.strip()
        return cell

    def table(self, name, text=()):
        """The CSV file `name` as a dict column -> list of floats ("true"
        and "false" read as 1 and 0; the columns named in `text` are kept
        as strings). Raises ValueError naming the file, the line and the
        cell for a cell that is not a finite number, and for a row whose
        width differs from the header's."""
        with open(self.file(name), newline="") as f:
            rows = list(csv.reader(f))
        if not rows:
            raise ValueError("%s is empty (no header)" % self.file(name))
        header = rows[0]
        columns = {h: [] for h in header}
        for line, row in enumerate(rows[1:], start=2):
            if len(row) != len(header):
                raise ValueError("%s line %d: %d cells, the header has %d"
                                 % (self.file(name), line, len(row),
                                    len(header)))
            for h, cell in zip(header, row):
                columns[h].append(cell if h in text else
                                  _number(self.file(name), line, h, cell))
        return columns


def _number(path, line, column, cell):
    if cell == "true":
        return 1.0
    if cell == "false":
        return 0.0
    try:
        value = float(cell)
    except ValueError:
        raise ValueError("%s line %d, column %s: '%s' is not a number"
                         % (path, line, column, cell)) from None
    if not math.isfinite(value):
        raise ValueError("%s line %d, column %s: '%s' is not finite"
                         % (path, line, column, cell))
    return value
