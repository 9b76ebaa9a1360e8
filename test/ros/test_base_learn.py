#!/usr/bin/env python3
"""rostest (base_learn.test): learning continued from a policy through the hardware path.

robot.launch emulate:=true mode:=learn runs the base emulator (the robot), the RS232C driver, the tracker,
the quantizer and q_policy in learn mode from `policy`. After `episodes` episodes q_policy saves the
policy into `save_dir` and ends. The test waits for that save (its summary counting the episodes), then
checks that the saved table is the start table changed by learning (same dimensions and map, some values
different), that the directory loads as a policy (yamabico_evaluate runs it on one scenario), and that
its config.yaml records the world the emulator ran, not the start policy's.
"""
import json
import os
import shutil
import subprocess
import tempfile
import time
import unittest

import rospy
import rostest
import yaml
from roslib.packages import find_node
from yamabico_rl.msg import EpisodeEvent

PKG = "yamabico_rl"


def read_table(path):
    """The header (key -> value) and the rows of values of a q_table.txt."""
    header, rows, in_values = {}, [], False
    with open(path) as f:
        for line in f:
            words = line.split()
            if not words:
                continue
            if in_values:
                if words[0] == "end":
                    break
                rows.append([float(w) for w in words])
            elif words[0] == "values":
                in_values = True
            else:
                header[words[0]] = words[1] if len(words) > 1 else ""
    return header, rows


class BaseLearn(unittest.TestCase):
    def test_learning_continues_and_the_policy_is_saved(self):
        rospy.init_node("test_base_learn")
        policy = rospy.get_param("~policy")
        save_dir = rospy.get_param("~save_dir")
        episodes = int(rospy.get_param("~episodes", 3))
        timeout = float(rospy.get_param("~timeout", 240.0))
        sim_config = rospy.get_param("~sim_config")
        ends = []
        rospy.Subscriber("/episode", EpisodeEvent,
                         lambda e: ends.append(e.outcome_name) if e.outcome != EpisodeEvent.RESET else None,
                         queue_size=100)

        summary_path = os.path.join(save_dir, "summary.json")
        deadline = time.time() + timeout
        summary = {}
        while time.time() < deadline and not rospy.is_shutdown():
            try:
                with open(summary_path) as f:
                    summary = json.load(f)
            except (OSError, ValueError):
                summary = {}  # not saved yet (or a save in progress: its files are written atomically)
            if summary.get("episodes", 0) >= episodes:
                break
            time.sleep(0.2)
        self.assertGreaterEqual(summary.get("episodes", 0), episodes,
                                "no save counting %d episodes in %s within %.0f s (episode ends seen: %s)"
                                % (episodes, save_dir, timeout, ends))
        self.assertEqual(summary.get("mode"), "learn")
        self.assertEqual(summary.get("start_policy"), policy)
        self.assertGreater(summary.get("updates", 0), 0)
        self.assertGreaterEqual(len(ends), episodes)

        start_header, start_rows = read_table(os.path.join(policy, "q_table.txt"))
        header, rows = read_table(os.path.join(save_dir, "q_table.txt"))
        self.assertEqual(header["map"], start_header["map"], "the saved policy names another map")
        self.assertTrue(os.path.exists(os.path.join(save_dir, header["map"])))
        self.assertEqual(len(rows), len(start_rows))
        changed = sum(1 for a, b in zip(rows, start_rows) if a != b)
        self.assertGreater(changed, 0, "learning changed no state's values")
        self.assertLess(changed, len(rows), "learning from a policy rewrote every state")

        # The saved directory is a policy, with the world it learned in recorded.
        with open(os.path.join(save_dir, "config.yaml")) as f:
            recorded = yaml.safe_load(f)["sim"]
        with open(sim_config) as f:
            world = yaml.safe_load(f)
        self.assertEqual(recorded["sonar"]["max_incidence_deg"], world["sonar"]["max_incidence_deg"])
        self.assertEqual(recorded["sonar"]["edge_echo_range"], world["sonar"]["edge_echo_range"])
        exe = find_node(PKG, "yamabico_evaluate")
        self.assertTrue(exe, "yamabico_evaluate not found")
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write("- robot: [1.0, 1.5, 0.0]\n  target: [2.1, 1.5]\n")
            one = f.name
        try:
            out = subprocess.run([exe[0], "--scenarios", one, "--policy", save_dir], stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, universal_newlines=True, timeout=120)
        finally:
            os.unlink(one)
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertEqual(json.loads(out.stdout.splitlines()[-1])["scenarios"], 1)
        shutil.rmtree(save_dir, ignore_errors=True)


if __name__ == "__main__":
    rostest.rosrun(PKG, "base_learn", BaseLearn)
