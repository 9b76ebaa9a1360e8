#!/usr/bin/env python3
"""scripts/yamabico_policy_search on the shipped policy and the 20 fixed scenarios of the shipped-policy
rostest: the success count on the search set never falls from round to round, the written policy gives
the last count when evaluated again, every change is the greedy action of its state there; started
from the baseline's actions, a baseline path that is a function of the state is replayed; and bad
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
SHIPPED = os.path.join(ROOT, "config", "policies", "paper")
SCENARIOS = os.path.join(ROOT, "test", "data", "shipped_policy_scenarios.yaml")
EVALUATE = os.environ.get("YAMABICO_EVALUATE", "")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from yamabico_policy_dir import read_table  # noqa: E402  the checked reader, as the tools read a policy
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
        rows = read_table(self.out).rows()
        last = {c["state"]: c["action"] for c in changes}
        for state, action in last.items():
            q = rows[state]
            self.assertEqual(NAMES[q.index(max(q))], action, "state %d" % state)
            self.assertNotIn(action, ("Bw/Bw", "Bw/St", "St/Bw"), "a masked action was chosen")


def one_scenario(d, index):
    """A scenario file holding scenario `index` of the rostest's 20."""
    import yaml
    with open(SCENARIOS) as f:
        scenarios = yaml.safe_load(f)
    path = os.path.join(d, "one_%d.yaml" % index)
    with open(path, "w") as f:
        yaml.safe_dump([scenarios[index]], f)
    return path


def outcome(policy, scenarios, *extra):
    ev = subprocess.run([EVALUATE, "--scenarios", scenarios, "--policy", policy, "--verbose"] + list(extra),
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=300)
    if ev.returncode != 0:
        raise AssertionError(ev.stderr)
    first = json.loads(ev.stdout.splitlines()[0])
    return first["outcome"], first["steps"]


class BaselineStart(unittest.TestCase):
    def project(self, d, index):
        """The baseline's table on scenario `index` alone, deciding every period: (scenarios, policy, JSON)."""
        scen, out = one_scenario(d, index), os.path.join(d, "proj")
        p = search("--policy", SHIPPED, "--scenarios", scen, "--out", out, "--start", "baseline",
                   "--rounds", "0", "--per-period", "--min-periods", "1")
        self.assertEqual(p.returncode, 0, p.stderr)
        return scen, out, json.loads(p.stdout.strip().splitlines()[-1])

    def test_a_baseline_that_is_a_function_of_the_state_is_replayed(self):
        # Scenario 3: the baseline reaches the target taking one action in each state it passes
        # through; its projection, deciding every period, drives the same path: the same outcome
        # after the same number of periods.
        with tempfile.TemporaryDirectory() as d:
            scen, out, r = self.project(d, 3)
            start = r["start"]
            self.assertEqual((start["kind"], start["baseline_successes"]), ("baseline", 1))
            self.assertEqual(start["states_with_several_actions"], 0)
            self.assertGreater(start["states_changed"], 0)
            self.assertTrue(r["per_period"])
            self.assertEqual(r["successes_per_round"], [1])
            self.assertEqual(outcome(out, scen), outcome(SHIPPED, scen, "--controller", "baseline"))
            self.assertEqual(outcome(out, scen), ("success", 33))
            with open(os.path.join(out, "config.yaml")) as f:
                config = f.read()
            self.assertIn("repeat_until_change: false", config)
            self.assertNotIn("repeat_until_change: true", config)
            # the states the baseline did not decide in keep the shipped values (up to the tie order)
            shipped, proj = read_table(SHIPPED).rows(), read_table(out).rows()
            self.assertEqual(len(shipped), len(proj))
            differing = sum(1 for a, b in zip(shipped, proj) if any(abs(x - y) > 1e-9 for x, y in zip(a, b)))
            self.assertEqual(differing, start["states_changed"])

    def test_a_state_with_several_actions_keeps_one(self):
        # Scenario 13: the baseline's counters make it act differently in 9 of the states it passes
        # through; one table action per state cannot replay it, and the start table says so.
        with tempfile.TemporaryDirectory() as d:
            scen, out, r = self.project(d, 13)
            start = r["start"]
            self.assertGreater(start["states_with_several_actions"], 0)
            self.assertEqual(start["states_used"], start["states_decided_in"])
            self.assertNotEqual(outcome(out, scen), outcome(SHIPPED, scen, "--controller", "baseline"))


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
            p = search("--policy", SHIPPED, "--scenarios", SCENARIOS, "--out", os.path.join(d, "o"), "--rounds", "-1")
            self.assertEqual(p.returncode, 1)
            self.assertIn("--rounds must be at least 0", p.stderr)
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
