#!/usr/bin/env python3
"""scripts/yamabico_analyze on tiny synthetic policies: 11 vision states x (4 far nodes + 128 near codes).

Each table has a known pattern; the JSON numbers it prints must be those of the pattern, the PNGs must be
written, and a missing or corrupt policy must be refused with a message naming the problem.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "yamabico_analyze")
SHIPPED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "config", "policies", "paper")
VISION = 11
FAR = 4
NEAR = 128
SONAR = FAR + NEAR
LEFT_BITS, RIGHT_BITS = 0b1110000, 0b0000111
FW_FW, FW_BW, BW_FW, ST_BW, ST_FW = 8, 6, 2, 3, 5
ALL_ACTIONS = "train:\n  learning:\n    reverse_actions: true\n"  # a recorded config with the paper's 9 actions


def fnv1a64(data, basis=1469598103934665603):
    """learning::contentHash (the names of a policy's files): FNV-1a 64 with its own offset basis; with the
    standard basis 14695981039346656037, the map file's checksum (docs/SOM.md)."""
    h = basis
    for c in data:
        h = ((h ^ c) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return "%016x" % h


def one_hot(action, value=1.0):
    row = [0.0] * 9
    row[action] = value
    return row


def pattern():
    """The Q rows of the synthetic policy, [v][s] -> 9 values."""
    q = [[[0.0] * 9 for _ in range(SONAR)] for _ in range(VISION)]
    for s in range(SONAR):  # 0 left_small: Fw/Fw everywhere, whatever the sonar says
        q[0][s] = one_hot(FW_FW, 0.5)
    for s in range(FAR):    # 1 left_medium: far zone alternates St/Bw, St/Fw; near zone never visited
        q[1][s] = one_hot(ST_BW if s % 2 == 0 else ST_FW, 0.25)
    for code in range(1, NEAR):  # 2 left_large: near zone turns away from the occupied side
        if code & LEFT_BITS and not code & RIGHT_BITS:
            a = FW_BW   # obstacle on the left: turn right
        elif code & RIGHT_BITS and not code & LEFT_BITS:
            a = BW_FW   # obstacle on the right: turn left
        else:
            a = FW_FW
        q[2][FAR + code] = one_hot(a, 0.1)
    # 3 centre_small, far node 0: a tie between St/Bw and St/Fw -> the first (St/Bw); node 1 constant
    # non-zero values (all equal: not visited).
    q[3][0] = [0.0, 0.0, 0.0, 0.7, 0.0, 0.7, 0.0, 0.0, 0.0]
    q[3][1] = [0.3] * 9
    return q


def write_policy(d, q, map_hash_ok=True, truncate=False, config=None, config_hash_ok=True):
    """Version 1 without @p config; version 2 with it: config.yaml and its hash in the header."""
    os.makedirs(d, exist_ok=True)
    weights = "\n".join(" ".join("%.3f" % (0.2 + 0.1 * ((n + i) % 8)) for i in range(7)) for n in range(FAR))
    text = ("yamabico_som 1\n# synthetic\ninputs 7\ncols 2\nrows 2\ntopology rectangular\nmax_range 2.5\n"
            "weights %d\n%s\nend\n" % (FAR, weights)).encode()
    text += b"checksum " + fnv1a64(text, 14695981039346656037).encode() + b"\n"  # docs/SOM.md
    name = "som_%s.map" % (fnv1a64(text) if map_hash_ok else "0" * 16)
    with open(os.path.join(d, name), "wb") as f:
        f.write(text)
    rows = [" ".join("%.17g" % x for x in q[v][s]) for v in range(VISION) for s in range(SONAR)]
    if truncate:
        rows = rows[:-3]
    header = "yamabico_q_table 1\nvision_states %d\nsonar_states %d\nactions 9\nmap %s\n" % (VISION, SONAR, name)
    if config is not None:
        with open(os.path.join(d, "config.yaml"), "wb") as f:
            f.write(config.encode())
        chash = fnv1a64(config.encode()) if config_hash_ok else "0" * 16
        header = header.replace("yamabico_q_table 1", "yamabico_q_table 2") + "config %s\n" % chash
    with open(os.path.join(d, "q_table.txt"), "w") as f:
        f.write("%svalues\n%s\nend\n" % (header, "\n".join(rows)))


def run(policy, out):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, SCRIPT, "--policy", policy, "--out", out], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True, env=env, timeout=120)


class TestAnalyze(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="test_analyze_")
        cls.policy = os.path.join(cls.tmp.name, "policy")
        cls.out = os.path.join(cls.tmp.name, "plots")
        # Its config allows all 9 actions (the pattern uses backward moves; without a record the package's
        # defaults would mask them).
        write_policy(cls.policy, pattern(), config=ALL_ACTIONS)
        cls.proc = run(cls.policy, cls.out)
        lines = cls.proc.stdout.strip().splitlines()
        cls.result = json.loads(lines[-1]) if cls.proc.returncode == 0 and lines else None

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def setUp(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertIsNotNone(self.result)

    def vision(self, v):
        return self.result["per_vision"][v]

    def test_dimensions_and_visited(self):
        r = self.result
        self.assertEqual((r["vision_states"], r["sonar_states"], r["far_states"], r["near_states"]),
                         (VISION, SONAR, FAR, NEAR))
        # 132 (state 0) + 4 (state 1) + 127 (state 2, near codes 1..127) + 1 (state 3, the tie)
        self.assertEqual(r["visited_states"], SONAR + FAR + (NEAR - 1) + 1)
        self.assertEqual(r["actions"][FW_FW], "Fw/Fw")
        self.assertEqual(r["actions"][0], "Bw/Bw")
        self.assertEqual(r["actions"][FW_BW], "Fw/Bw")

    def test_constant_action_does_not_depend_on_sonar(self):
        v = self.vision(0)
        self.assertEqual(v["name"], "left_small")
        for zone, n in (("far", FAR), ("near", NEAR), ("all", SONAR)):
            self.assertEqual(v[zone]["visited"], n)
            self.assertEqual(v[zone]["mode"], "Fw/Fw")
            self.assertEqual(v[zone]["differ_share"], 0.0)
            self.assertEqual(v[zone]["entropy"], 0.0)
        self.assertFalse(v["zone_modes_differ"])
        # Prototypes (write_policy): nodes 0, 1 closer on the right, nodes 2, 3 closer on the left.
        self.assertEqual(v["far_side_obstacle"]["left"], {"visited": 2, "away": 0, "straight": 2, "toward": 0})
        self.assertEqual(v["far_side_obstacle"]["right"], {"visited": 2, "away": 0, "straight": 2, "toward": 0})

    def test_alternating_far_zone_and_unvisited_near_zone(self):
        v = self.vision(1)
        self.assertEqual(v["far"]["visited"], FAR)
        self.assertEqual(v["far"]["mode"], "St/Bw")  # 2 against 2: the first action
        self.assertAlmostEqual(v["far"]["differ_share"], 0.5)
        self.assertAlmostEqual(v["far"]["entropy"], math.log(2) / math.log(9), places=3)
        self.assertEqual(v["far"]["counts"][ST_BW], 2)
        self.assertEqual(v["far"]["counts"][ST_FW], 2)
        self.assertEqual(v["near"]["visited"], 0)
        self.assertIsNone(v["near"]["mode"])
        self.assertIsNone(v["near"]["entropy"])
        self.assertFalse(v["zone_modes_differ"])
        # St/Bw turns right, St/Fw left: node 0 (right closer) toward, 1 away; node 2 (left closer) away, 3 toward.
        self.assertEqual(v["far_side_obstacle"]["left"], {"visited": 2, "away": 1, "straight": 0, "toward": 1})
        self.assertEqual(v["far_side_obstacle"]["right"], {"visited": 2, "away": 1, "straight": 0, "toward": 1})
        self.assertEqual(v["far"]["turn_share"], {"left": 0.5, "straight": 0.0, "right": 0.5})

    def test_near_zone_turns_away(self):
        v = self.vision(2)
        self.assertEqual(v["far"]["visited"], 0)
        self.assertEqual(v["near"]["visited"], NEAR - 1)
        side = v["near_side_obstacle"]
        # Left-only codes: 7 non-empty left patterns x front sonar free/occupied = 14; the same on the right.
        self.assertEqual(side["left"], {"visited": 14, "away": 14, "straight": 0, "toward": 0})
        self.assertEqual(side["right"], {"visited": 14, "away": 14, "straight": 0, "toward": 0})
        self.assertEqual(v["near"]["counts"][FW_BW], 14)
        self.assertEqual(v["near"]["counts"][BW_FW], 14)
        self.assertEqual(v["near"]["mode"], "Fw/Fw")
        self.assertAlmostEqual(v["near"]["differ_share"], 28.0 / 127, places=3)
        self.assertAlmostEqual(v["near"]["turn_share"]["left"], 14.0 / 127, places=3)

    def test_ties_and_equal_rows(self):
        v = self.vision(3)
        self.assertEqual(v["far"]["visited"], 1)  # node 1's nine equal values are not a visit
        self.assertEqual(v["far"]["mode"], "St/Bw")
        for s in range(4, VISION):
            self.assertEqual(self.vision(s)["all"]["visited"], 0)

    def test_plots_written(self):
        self.assertEqual(len(self.result["plots"]), 3)
        for p in self.result["plots"]:
            self.assertTrue(os.path.isfile(p), p)
            with open(p, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertFalse([f for f in os.listdir(self.out) if ".tmp" in f])


class TestRefused(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="test_analyze_bad_")

    def tearDown(self):
        self.tmp.cleanup()

    def refused(self, policy, message):
        p = run(policy, os.path.join(self.tmp.name, "plots"))
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn(message, p.stderr)
        self.assertEqual(p.stdout, "")

    def test_missing_directory(self):
        self.refused(os.path.join(self.tmp.name, "nowhere"), "no policy directory")

    def test_directory_without_table(self):
        os.makedirs(os.path.join(self.tmp.name, "empty"))
        self.refused(os.path.join(self.tmp.name, "empty"), "no policy at")

    def test_truncated_table(self):
        d = os.path.join(self.tmp.name, "truncated")
        write_policy(d, pattern(), truncate=True)
        self.refused(d, "truncated")

    def test_map_hash_mismatch(self):
        d = os.path.join(self.tmp.name, "badmap")
        write_policy(d, pattern(), map_hash_ok=False)
        self.refused(d, "does not match its hash")

    def test_version_2_with_its_config(self):
        d = os.path.join(self.tmp.name, "v2")
        write_policy(d, pattern(), config="train:\n  learning:\n    reverse_actions: true\n")
        p = run(d, os.path.join(self.tmp.name, "plots"))
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_version_2_masks_with_the_tables_config(self):
        # config.yaml is the next save's (reverse actions allowed); config.prev.yaml is the table's (not):
        # left_medium's St/Bw (a backward action) is then never the greedy action.
        d = os.path.join(self.tmp.name, "v2prev")
        own = "train:\n  learning:\n    reverse_actions: false\n"
        write_policy(d, pattern(), config=own)
        with open(os.path.join(d, "config.prev.yaml"), "w") as f:
            f.write(own)
        with open(os.path.join(d, "config.yaml"), "w") as f:
            f.write("train:\n  learning:\n    reverse_actions: true\n")
        out = os.path.join(self.tmp.name, "plots_prev")
        p = run(d, out)
        self.assertEqual(p.returncode, 0, p.stderr)
        result = json.loads(p.stdout.strip().splitlines()[-1])
        far = result["per_vision"][1]["far"]
        self.assertEqual(far["counts"][ST_BW], 0, far)
        self.assertEqual(far["counts"][ST_FW], 2, far)

    def test_the_shipped_policy(self):
        # written by the C++ trainer: its config hash agrees with this tool's
        p = run(SHIPPED, os.path.join(self.tmp.name, "plots_shipped"))
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_version_2_with_another_saves_config(self):
        d = os.path.join(self.tmp.name, "v2bad")
        write_policy(d, pattern(), config="train:\n  learning:\n    reverse_actions: true\n", config_hash_ok=False)
        self.refused(d, "is not the configuration")

    def test_not_a_table(self):
        d = os.path.join(self.tmp.name, "garbage")
        os.makedirs(d)
        with open(os.path.join(d, "q_table.txt"), "w") as f:
            f.write("hello\n")
        self.refused(d, "not a yamabico Q table")


if __name__ == "__main__":
    unittest.main()
