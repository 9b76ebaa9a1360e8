#!/usr/bin/env python3
"""rostest (shipped_policy.test): the shipped policy drives the simulator through the node graph
(sim.launch in lockstep: yamabico_sim, target_tracker, sonar_quantizer, q_policy in execute mode) over
the fixed scenarios of test/data/shipped_policy_scenarios.yaml: 10 without an obstacle in the way,
then 10 with one.

It checks that the graph does exactly what the in-process evaluation (`yamabico_evaluate`, the same
core objects, the same seed, in the simulator the graph runs: `sim_config`, which may differ from the
one the policy was trained in) does with the same policy on the same scenarios -- the same outcome
after the same number of control periods, scenario by scenario -- and that the policy reaches the
target in at least `min_clear_successes` of the 10 scenarios without an obstacle in the way and in
at least `min_in_way_successes` of the 10 with it. The aim is 9 of 10 with the obstacle in the way;
the launch file sets what the shipped policy reaches today, as a floor against regressions (see
docs/LEARNING.md for where the table stands).
"""
import json
import os
import subprocess
import sys
import threading
import time
import unittest

import rospy
import rostest
import yaml
from roslib.packages import find_node
from yamabico_rl.msg import EpisodeEvent

PKG = "yamabico_rl"


class ShippedPolicy(unittest.TestCase):
    def test_graph_matches_the_in_process_evaluation(self):
        rospy.init_node("test_shipped_policy")
        scenarios = rospy.get_param("~scenarios")
        policy = rospy.get_param("~policy")
        seed = int(rospy.get_param("~seed", 1))
        min_clear = int(rospy.get_param("~min_clear_successes", 9))
        min_in_way = int(rospy.get_param("~min_in_way_successes", 9))
        timeout = float(rospy.get_param("~timeout", 200.0))
        sim_config = rospy.get_param("~sim_config")
        with open(scenarios) as f:
            count = len(yaml.safe_load(f))
        self.assertEqual(count, 20, "the scenario file must hold 10 clear and 10 in-the-way scenarios")

        events = []
        lock = threading.Lock()

        def on_event(e):
            if e.outcome != EpisodeEvent.RESET:
                with lock:
                    events.append((e.episode, e.outcome_name, e.steps))

        rospy.Subscriber("/episode", EpisodeEvent, on_event, queue_size=100)
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            with lock:
                if len(events) >= count:
                    break
            time.sleep(0.1)
        with lock:
            graph = list(events[:count])
        self.assertEqual(len(graph), count, "only %d of %d episodes ended within %.0f s" % (len(graph), count, timeout))

        exe = find_node(PKG, "yamabico_evaluate")
        self.assertTrue(exe, "yamabico_evaluate not found")
        out = subprocess.run([exe[0], "--scenarios", scenarios, "--policy", policy, "--seed", str(seed), "--verbose",
                              "--sim-config", sim_config],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=120)
        self.assertEqual(out.returncode, 0, out.stderr)
        core = [json.loads(l) for l in out.stdout.splitlines() if l.startswith('{"decisions"')]
        self.assertEqual(len(core), count, out.stdout)
        # The summary's groups agree with the per-scenario lines: by kind, and the obstacle-between
        # scenarios by shape (all 10 in-the-way ones are between).
        summary = json.loads(out.stdout.splitlines()[-1])
        between = [c for c in core if c["kind"] != "clear"]
        self.assertGreaterEqual(len(between), 10)
        for kind, group in summary["by_kind"].items():
            mine = [c for c in core if c["kind"] == kind]
            self.assertEqual(group["scenarios"], len(mine), kind)
            self.assertAlmostEqual(group["success_rate"] * max(1, len(mine)), sum(c["outcome"] == "success" for c in mine))
        self.assertEqual(sum(g["scenarios"] for g in summary["between_by_shape"].values()), len(between))
        for shape, group in summary["between_by_shape"].items():
            mine = [c for c in between if c["shape"] == shape]
            self.assertEqual(group["scenarios"], len(mine), shape)
            self.assertAlmostEqual(group["collision_rate"] * len(mine), sum(c["outcome"] == "collision" for c in mine))

        for i, ((episode, outcome, steps), c) in enumerate(zip(graph, core)):
            print("scenario %2d (%s): graph %-9s after %3d periods   in-process %-9s after %3d" %
                  (i, "clear " if i < 10 else "in way", outcome, steps, c["outcome"], c["steps"]))
        for i, ((episode, outcome, steps), c) in enumerate(zip(graph, core)):
            self.assertEqual(episode, i)
            self.assertEqual((outcome, steps), (c["outcome"], c["steps"]), "scenario %d" % i)
        clear = sum(1 for e in graph[:10] if e[1] == "success")
        in_way = sum(1 for e in graph[10:] if e[1] == "success")
        print("shipped policy through the graph: %d/10 without the obstacle in the way, %d/10 with it" % (clear, in_way))
        self.assertGreaterEqual(clear, min_clear)
        self.assertGreaterEqual(in_way, min_in_way)


if __name__ == "__main__":
    rostest.rosrun(PKG, "test_shipped_policy", ShippedPolicy, sys.argv)
