"""python/hbf_log on a real logged run: the same events per channel as
hbf-arbiter-offline counts with LCM's own reader, the field values the run's
files hold, and clear errors for truncated and garbage logs."""

import csv
import hashlib
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib

from real_run import BUILD, ROOT, make_run

sys.path.insert(0, os.path.join(ROOT, "python"))
import hbf_log  # noqa: E402

OFFLINE = os.path.join(BUILD, "arbiter", "hbf-arbiter-offline")
TYPES = {"HBF_RUN": "run_announce_t", "HBF_STEP": "step_t",
         "HBF_ACTION": "final_action_t", "HBF_EPISODE": "episode_result_t",
         "HBF_RUN_END": "run_end_t", "HBF_READY": "ready_t",
         "HBF_ARBITER_STATUS": "arbiter_status_t"}


def offline(*args):
    return subprocess.run([OFFLINE] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, timeout=60)


class HbfLogTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="hbf_log_test.")
        cls.run_dir = os.path.join(cls.tmp, "run")
        make_run(cls.run_dir, 7921, 921, log=True)
        cls.log = os.path.join(cls.run_dir, "run.lcmlog")
        cls.events = list(hbf_log.read(cls.log))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_counts_per_channel_match_hbf_arbiter_offline(self):
        done = offline("--input", self.log, "--count-channels")
        self.assertEqual(done.returncode, 0, done.stderr)
        expected = {}
        for line in done.stdout.splitlines():
            channel, count = line.split()
            expected[channel] = int(count)
        decoded = {}
        for e in self.events:
            decoded[e.channel] = decoded.get(e.channel, 0) + 1
        self.assertEqual(decoded, expected)
        self.assertEqual(hbf_log.count_channels(self.log), expected)
        for channel in list(TYPES) + ["HBF_PROPOSAL_03",
                                      "HBF_LEARNER_STATUS_02"]:
            self.assertGreater(expected.get(channel, 0), 0, channel)
        # Every hbf channel decodes to its type; only LCM's self test is
        # foreign (None).
        for e in self.events:
            if e.channel.startswith("HBF_PROPOSAL_"):
                want = "proposal_t"
            elif e.channel.startswith("HBF_LEARNER_STATUS_"):
                want = "learner_status_t"
            else:
                want = TYPES.get(e.channel)
            if want is None:
                self.assertIsNone(e.message, e.channel)
            else:
                self.assertEqual(type(e.message).__name__, want, e.channel)
        # The decided steps, as hbf-arbiter-offline reports them.
        done = offline("--input", self.log, "--compare")
        self.assertEqual(done.returncode, 0, done.stderr)
        decided = int(re.search(r"(\d+) steps decided", done.stderr).group(1))
        steps = {e.message.step for e in self.events
                 if e.channel == "HBF_ACTION"}
        self.assertEqual(len(steps), decided)

    def test_field_values_match_the_run_files(self):
        with open(os.path.join(self.run_dir, "actions.csv")) as f:
            actions = {int(r["step"]): r for r in csv.DictReader(f)}
        executed = {}
        for e in self.events:
            if e.channel == "HBF_ACTION":
                executed.setdefault(e.message.step, e.message)
        self.assertEqual(sorted(executed), sorted(actions))
        for step in list(actions)[::97]:
            self.assertEqual(struct.pack(">f", executed[step].action[0]),
                             struct.pack(">f", float(actions[step]["a0"])),
                             "step %d" % step)
            self.assertEqual(executed[step].test,
                             actions[step]["test"] in ("1", "true"))
        with open(os.path.join(self.run_dir, "episodes.csv")) as f:
            episodes = {int(r["episode"]): r for r in csv.DictReader(f)}
        results = {e.message.episode: e.message for e in self.events
                   if e.channel == "HBF_EPISODE"}
        self.assertEqual(sorted(results), sorted(episodes))
        for episode, row in episodes.items():
            m = results[episode]
            self.assertEqual(m.episode_return, float(row["return"]))
            self.assertEqual(m.steps, int(row["steps"]))
            self.assertEqual(m.learning_steps, int(row["learning_steps"]))
        announce = next(e.message for e in self.events
                        if e.channel == "HBF_RUN")
        self.assertEqual(announce.run_id, 921)
        self.assertEqual(announce.num_members, 4)
        self.assertEqual(announce.env, "pendulum")
        self.assertIn("members = 4", announce.config_text)

    def test_a_truncated_log_names_the_offset_of_the_cut_event(self):
        raw = list(hbf_log.read_raw(self.log))
        cut_event = raw[len(raw) // 2]
        cut = os.path.join(self.tmp, "cut.lcmlog")
        with open(self.log, "rb") as f:
            data = f.read(cut_event.offset + 30)  # inside its header + body
        with open(cut, "wb") as f:
            f.write(data)
        with self.assertRaises(hbf_log.LogFormatError) as caught:
            list(hbf_log.read(cut))
        self.assertIn("truncated event at offset %d" % cut_event.offset,
                      str(caught.exception))
        self.assertIn(cut, str(caught.exception))
        # With allow_cut: the whole events, as many as LCM's reader finds.
        whole = list(hbf_log.read(cut, allow_cut=True))
        self.assertEqual(len(whole), len(raw) // 2)
        done = offline("--input", cut, "--count-channels")
        self.assertIn("only %d whole events" % len(whole), done.stderr)

    def test_garbage_is_refused_naming_the_offset(self):
        garbage = os.path.join(self.tmp, "garbage.lcmlog")
        with open(garbage, "wb") as f:
            f.write(b"this is not an LCM log at all, only text\n" * 10)
        with self.assertRaises(hbf_log.LogFormatError) as caught:
            list(hbf_log.read(garbage))
        self.assertIn("no LCM sync word at offset 0", str(caught.exception))
        # A corrupt sync word in the middle.
        raw = list(hbf_log.read_raw(self.log))
        bad = raw[10].offset
        with open(self.log, "rb") as f:
            data = bytearray(f.read())
        data[bad:bad + 4] = b"\x00\x00\x00\x00"
        corrupt = os.path.join(self.tmp, "corrupt.lcmlog")
        with open(corrupt, "wb") as f:
            f.write(data)
        with self.assertRaises(hbf_log.LogFormatError) as caught:
            list(hbf_log.read(corrupt))
        self.assertIn("no LCM sync word at offset %d" % bad,
                      str(caught.exception))

    def test_a_payload_that_does_not_decode_names_type_and_offset(self):
        action = next(e for e in hbf_log.read_raw(self.log)
                      if e.channel == "HBF_ACTION")
        short = action.data[:len(action.data) - 5]
        channel = b"HBF_ACTION"
        path = os.path.join(self.tmp, "short.lcmlog")
        with open(path, "wb") as f:
            f.write(struct.pack(">Iqqii", 0xEDA1DA01, 0, 1, len(channel),
                                len(short)) + channel + short)
        with self.assertRaises(hbf_log.LogFormatError) as caught:
            list(hbf_log.read(path))
        message = str(caught.exception)
        self.assertIn("offset 0", message)
        self.assertIn("final_action_t", message)

    def test_an_authenticated_log_reads_and_verifies_offline(self):
        # The run's log as an authenticated run's logger records it: every
        # hbf message followed by its 36-byte trailer, here signed in Python
        # (keyed BLAKE2b, as libsodium's crypto_generichash) with a key of
        # our own, one sender per channel.
        key = bytes(range(7, 39))
        key_file = os.path.join(self.tmp, "run.key")
        with open(key_file, "wb") as f:
            f.write(key)
        os.chmod(key_file, 0o600)
        signed = os.path.join(self.tmp, "signed.lcmlog")
        sequences = {}
        hbf_events = 0
        with open(signed, "wb") as out:
            for raw in hbf_log.read_raw(self.log):
                data = bytes(raw.data)
                channel = raw.channel.encode()
                if raw.channel.startswith("HBF_"):
                    sender = zlib.crc32(channel) | 1
                    sequences[sender] = sequences.get(sender, 0) + 1
                    head = data + b"HBA1" + \
                        struct.pack(">QQ", sender, sequences[sender])
                    mac = hashlib.blake2b(
                        struct.pack(">I", len(channel)) + channel + head,
                        key=key, digest_size=16).digest()
                    data = head + mac
                    hbf_events += 1
                out.write(struct.pack(">Iqqii", 0xEDA1DA01, raw.event_number,
                                      raw.timestamp_us, len(channel),
                                      len(data)) + channel + data)
        signed_events = list(hbf_log.read(signed))
        self.assertEqual(len(signed_events), len(self.events))
        for plain, authenticated in zip(self.events, signed_events):
            self.assertEqual(authenticated.channel, plain.channel)
            if plain.message is not None:
                self.assertEqual(authenticated.message.encode(),
                                 plain.message.encode())
        # hbf-arbiter-offline verifies every trailer signed here (the MAC
        # is libsodium's) and skips LCM's unsigned self test.
        done = offline("--input", signed, "--compare", "--key-file", key_file)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("authentication: %d events verified, 0 refused"
                      % hbf_events, done.stderr)

    def test_the_example_loads_the_run_into_numpy_arrays(self):
        done = subprocess.run(
            [sys.executable,
             os.path.join(ROOT, "python", "examples", "proposals_to_numpy.py"),
             self.run_dir], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
            text=True, timeout=60)
        self.assertEqual(done.returncode, 0, done.stderr)
        steps = len({e.message.step for e in self.events
                     if e.channel == "HBF_ACTION"})
        self.assertIn("proposals float32 (%d, 4, 1)" % steps, done.stdout)
        self.assertIn("received  int8 (%d, 4)" % steps, done.stdout)
        self.assertIn("member  3: %d proposals" % steps, done.stdout)

    def test_the_step_timeline_breaks_each_step_down_per_member(self):
        tool = os.path.join(ROOT, "tests", "benchmark", "whole",
                            "step_timeline.py")
        done = subprocess.run(
            [sys.executable, tool, self.run_dir, "--warmup", "0",
             "--slowest", "3"], stdout=subprocess.PIPE,
            stderr=subprocess.PIPE, text=True, timeout=60)
        self.assertEqual(done.returncode, 0, done.stderr)
        # The same steps and the same slowest one, from the events here.
        step_us, action_us, answers = {}, {}, {}
        for e in self.events:
            m = e.message
            if e.channel == "HBF_STEP" and m.needs_action:
                step_us.setdefault(m.step, m.utime)
            elif e.channel == "HBF_ACTION":
                action_us.setdefault(m.step, m.utime)
            elif e.channel.startswith("HBF_PROPOSAL_"):
                answers.setdefault(m.step, set()).add(m.member)
        full = [s for s in step_us
                if s in action_us and len(answers.get(s, ())) == 4]
        self.assertGreater(len(full), 400)
        self.assertIn("%d steps after the 0-step warm-up, 4 members"
                      % len(full), done.stdout)
        slowest = max(full, key=lambda s: (action_us[s] - step_us[s], -s))
        lines = [l for l in done.stdout.splitlines()
                 if l.startswith("  step ")]
        self.assertEqual(len(lines), 3, done.stdout)
        head, members = lines[0].split("|")
        self.assertEqual(head.split()[1], "%d:" % slowest)
        self.assertAlmostEqual(float(head.split()[2]),
                               (action_us[slowest] - step_us[slowest]) / 1000,
                               delta=0.001)
        self.assertEqual(sorted(int(x.split(":")[0]) for x in members.split()),
                         [0, 1, 2, 3])
        # A folder without a log is refused, saying what is missing.
        done = subprocess.run([sys.executable, tool, self.tmp, "--warmup",
                               "0"], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, timeout=60)
        self.assertNotEqual(done.returncode, 0)
        self.assertIn("run.lcmlog (record the run with run_local.sh --log)",
                      done.stderr)


if __name__ == "__main__":
    unittest.main()
