"""hbf-plot on a real short run folder: run_local.sh draws every figure when
the run ends and names them in summary.txt; hbf-plot redraws them on demand
and refuses, with a clear message and a nonzero exit, a folder that is not
a run and a file it cannot read."""

import os
import shutil
import subprocess
import struct
import sys
import tempfile
import unittest
import zlib

from real_run import ROOT, make_run

HBF_PLOT = os.path.join(ROOT, "python", "hbf-plot")
FIGURES = ["returns.png", "active_share.png", "scores.png", "members.png"]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png_text(path):
    """The text chunks (tEXt, iTXt) of the PNG file `path`, {key: text}."""
    with open(path, "rb") as f:
        data = f.read()
    texts, pos = {}, 8
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"tEXt":
            key, _, text = body.partition(b"\0")
            texts[key.decode("latin-1")] = text.decode("latin-1")
        elif kind == b"iTXt":
            key, _, rest = body.partition(b"\0")
            compressed, rest = rest[0], rest[2:]
            _, _, rest = rest.partition(b"\0")  # language
            _, _, text = rest.partition(b"\0")  # translated keyword
            texts[key.decode("utf-8")] = (zlib.decompress(text) if compressed
                                          else text).decode("utf-8")
        pos += 12 + length
    return texts


def plot(*args):
    return subprocess.run([HBF_PLOT] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, timeout=60)


class HbfPlotTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="hbf_plot_test.")
        cls.run_dir = os.path.join(cls.tmp, "run")
        cls.script_output = make_run(cls.run_dir, 7922, 922)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def check_figures(self, folder):
        for name in FIGURES:
            path = os.path.join(folder, name)
            self.assertTrue(os.path.isfile(path), path)
            with open(path, "rb") as f:
                data = f.read()
            self.assertEqual(data[:8], PNG_SIGNATURE, path)
            self.assertGreater(len(data), 2000, path)

    def summary_lines(self):
        with open(os.path.join(self.run_dir, "summary.txt")) as f:
            return [l for l in f.read().splitlines()
                    if l.startswith("[hbf-plot] figures:")]

    def test_the_run_ends_with_every_figure_named_in_the_summary(self):
        self.check_figures(self.run_dir)
        self.assertEqual(self.summary_lines(),
                         ["[hbf-plot] figures: " + " ".join(FIGURES)])
        self.assertIn("run_local.sh: figures: " + " ".join(
            os.path.join(self.run_dir, f) for f in FIGURES),
            self.script_output)

    def test_every_figure_says_which_run_it_shows(self):
        # A PNG copied into a slide or a chat still names the run: its
        # title line, which is also its PNG Title.
        expected = ["pendulum", "pendulum.ini", "DC-ED-DC", "4 members",
                    "seed 1", "600 steps", "lockstep", "run 922"]
        for name in FIGURES:
            title = png_text(os.path.join(self.run_dir, name)).get("Title", "")
            for words in expected:
                self.assertIn(words, title, name)
        # The title drawn is the same caption.
        sys.path.insert(0, os.path.join(ROOT, "python"))
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from hbf_plot import figures
        from hbf_plot.run_folder import RunFolder
        run = RunFolder(self.run_dir)
        caption = run.caption()
        fig = figures.draw_returns(run, plt)
        figures.add_caption(fig, caption)
        drawn = fig._suptitle.get_text().replace("\n", " ")
        plt.close(fig)
        self.assertEqual(drawn, caption)
        for words in expected:
            self.assertIn(words, drawn)

    def test_on_demand_it_redraws_them_and_names_them_once(self):
        for name in FIGURES:
            os.remove(os.path.join(self.run_dir, name))
        done = plot(self.run_dir)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.check_figures(self.run_dir)
        for name in FIGURES:
            self.assertIn(os.path.join(self.run_dir, name), done.stdout)
        self.assertEqual(len(self.summary_lines()), 1)
        out = os.path.join(self.tmp, "elsewhere")
        done = plot(self.run_dir, "--out", out)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.check_figures(out)

    def test_a_folder_that_is_not_a_run_is_refused(self):
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty, exist_ok=True)
        done = plot(empty)
        self.assertEqual(done.returncode, 2)
        self.assertIn("is not an hbf run folder", done.stderr)
        self.assertIn("config.ini", done.stderr)
        self.assertEqual(os.listdir(empty), [])
        done = plot(os.path.join(self.tmp, "no_such_folder"))
        self.assertEqual(done.returncode, 2)
        self.assertIn("is not a folder", done.stderr)
        done = plot()
        self.assertNotEqual(done.returncode, 0)

    def test_a_broken_csv_file_is_named_with_its_line(self):
        broken = os.path.join(self.tmp, "broken")
        shutil.copytree(self.run_dir, broken)
        path = os.path.join(broken, "arbiter.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        lines[3] = lines[3].replace(",", ",abc,", 1)
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        done = plot(broken)
        self.assertEqual(done.returncode, 2)
        self.assertIn("arbiter.csv line 4", done.stderr)

    def test_a_missing_input_is_said_and_fails(self):
        partial = os.path.join(self.tmp, "partial")
        shutil.copytree(self.run_dir, partial)
        os.remove(os.path.join(partial, "arbiter.csv"))
        done = plot(partial)
        self.assertEqual(done.returncode, 1)
        self.assertIn("has no arbiter.csv", done.stderr)
        self.assertIn("returns.png", done.stdout)

    def test_a_figure_that_cannot_be_written_is_a_failure(self):
        done = plot(self.run_dir, "--out", "/proc")
        self.assertEqual(done.returncode, 1)
        self.assertIn("hbf-plot: failed: cannot write /proc/returns.png",
                      done.stderr)


if __name__ == "__main__":
    unittest.main()
