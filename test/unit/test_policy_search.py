#!/usr/bin/env python3
"""scripts/yamabico_policy_search on the shipped policy and the 20 fixed scenarios of the shipped-policy
rostest: the success count on the search set never falls from round to round, the written policy gives
the last count when evaluated again, every change is the greedy action of its state there, and bad
input is refused with a message. (ctest: test_policy_search; YAMABICO_EVALUATE names the evaluator.)"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SCRIPT = os.path.join(ROOT, "scripts", "yamabico_policy_search")
SHIPPED = os.path.join(ROOT, "config", "policies", "default")
SCENARIOS = os.path.join(ROOT, "test", "data", "shipped_policy_scenarios.yaml")
EVALUATE = os.environ.get("YAMABICO_EVALUATE", "")
NAMES = ["Bw/Bw", "Bw/St", "Bw/Fw", "St/Bw", "St/St", "St/Fw", "Fw/Bw", "Fw/St", "Fw/Fw"]


def search(*args):
    return subprocess.run([sys.executable, SCRIPT, "--evaluate", EVALUATE] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True, timeout=600)


class PolicySearch(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="test_policy_search_")
        cls.out = os.path.join(cls.tmp.name, "searched")
        cls.proc = search("--policy", SHIPPED, "--scenarios", SCENARIOS, "--out", cls.out, "--rounds", "2",
                          "--top", "3", "--accept", "2", "--jobs", "1")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_never_worse_and_reproduced_by_evaluate(self):
        self.assertTrue(os.access(EVALUATE, os.X_OK), "set YAMABICO_EVALUATE to yamabico_evaluate")
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        r = json.loads(self.proc.stdout.strip().splitlines()[-1])
        counts = r["successes_per_round"]
        self.assertEqual(r["scenarios"], 20)
        self.assertGreaterEqual(len(counts), 2)
        self.assertEqual(counts, sorted(counts), "a round lost successes: %s" % counts)
        self.assertGreater(counts[-1], counts[0], "no change found on a set the shipped policy fails 5 times in")
        ev = subprocess.run([EVALUATE, "--scenarios", SCENARIOS, "--policy", self.out], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, universal_newlines=True, timeout=300)
        self.assertEqual(ev.returncode, 0, ev.stderr)
        self.assertAlmostEqual(json.loads(ev.stdout.strip().splitlines()[-1])["success_rate"] * 20, counts[-1])

    def test_changes_are_the_greedy_actions(self):
        with open(os.path.join(self.out, "changes.json")) as f:
            changes = json.load(f)
        self.assertTrue(changes)
        self.assertLessEqual(len(changes), 2 * 2)
        with open(os.path.join(self.out, "q_table.txt")) as f:
            lines = f.read().split("\n")
        rows = lines[lines.index("values") + 1:]
        last = {c["state"]: c["action"] for c in changes}
        for state, action in last.items():
            q = [float(v) for v in rows[state].split()]
            self.assertEqual(NAMES[q.index(max(q))], action, "state %d" % state)
            self.assertNotIn(action, ("Bw/Bw", "Bw/St", "St/Bw"), "a masked action was chosen")


class Refused(unittest.TestCase):
    def test_missing_policy_and_empty_scenarios(self):
        with tempfile.TemporaryDirectory() as d:
            p = search("--policy", os.path.join(d, "none"), "--scenarios", SCENARIOS, "--out", os.path.join(d, "o"))
            self.assertEqual(p.returncode, 1)
            self.assertIn("no policy directory", p.stderr)
            empty = os.path.join(d, "empty.yaml")
            with open(empty, "w") as f:
                f.write("[]\n")
            p = search("--policy", SHIPPED, "--scenarios", empty, "--out", os.path.join(d, "o"))
            self.assertEqual(p.returncode, 1)
            self.assertIn("holds no scenarios", p.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "o")))

    def test_the_tables_own_config(self):
        # The shipped policy as a retraining killed before its table leaves it: config.yaml the next
        # save's, config.prev.yaml the table's. The search reads the table's and writes it with the
        # result; with config.yaml edited and no config.prev.yaml the policy is refused.
        with tempfile.TemporaryDirectory() as d:
            pol = os.path.join(d, "pol")
            shutil.copytree(SHIPPED, pol)
            with open(os.path.join(SHIPPED, "config.yaml")) as f:
                own = f.read()
            with open(os.path.join(pol, "config.prev.yaml"), "w") as f:
                f.write(own)
            with open(os.path.join(pol, "config.yaml"), "w") as f:
                f.write(own.replace("reverse_actions: false", "reverse_actions: true"))
            out = os.path.join(d, "o")
            p = search("--policy", pol, "--scenarios", SCENARIOS, "--out", out, "--rounds", "1", "--top", "1",
                       "--accept", "1", "--jobs", "1")
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(out, "config.yaml")) as f:
                self.assertEqual(f.read(), own)
            self.assertFalse(os.path.exists(os.path.join(out, "config.prev.yaml")))
            ev = subprocess.run([EVALUATE, "--scenarios", SCENARIOS, "--policy", out], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, universal_newlines=True, timeout=300)
            self.assertEqual(ev.returncode, 0, ev.stderr)
            os.remove(os.path.join(pol, "config.prev.yaml"))
            p = search("--policy", pol, "--scenarios", SCENARIOS, "--out", os.path.join(d, "o2"))
            self.assertEqual(p.returncode, 1)
            self.assertIn("edited or replaced", p.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "o2")))


if __name__ == "__main__":
    unittest.main()
