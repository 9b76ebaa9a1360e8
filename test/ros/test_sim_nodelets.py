#!/usr/bin/env python3
"""rostest (sim_nodelets.test): launch/sim_nodelets.launch with the four nodelets in one manager runs the
loop: the simulator's camera reaches the tracker, sonar the quantizer, both q_policy, and q_policy
answers with wheel commands and reports its latency and deadline counters on /diagnostics. No timing is
asserted (the figures are ./yamabico bench ros's); only that the nodelets loaded and work together.
"""
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray

from yamabico_rl.msg import SonarState, TargetObservation, WheelCommand

PKG = "yamabico_rl"


class SimNodelets(unittest.TestCase):
    def test_the_loop_runs_in_one_manager(self):
        got = {"obs": 0, "sonar": 0, "cmd": 0}
        diag = {}

        def count(key):
            def cb(_msg):
                got[key] += 1
            return cb

        def on_diag(msg):
            for s in msg.status:
                if s.name.endswith(": q_policy"):  # "<process>: q_policy" (the manager in one)
                    diag.update({kv.key: kv.value for kv in s.values})

        subs = [rospy.Subscriber("target/observation", TargetObservation, count("obs")),
                rospy.Subscriber("sonar/state", SonarState, count("sonar")),
                rospy.Subscriber("wheel_cmd", WheelCommand, count("cmd")),
                rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag)]
        deadline = time.time() + 60
        while time.time() < deadline and not rospy.is_shutdown():
            if min(got.values()) >= 30 and float(diag.get("latency samples total", 0)) >= 30:
                break
            time.sleep(0.1)
        for s in subs:
            s.unregister()
        self.assertGreaterEqual(got["obs"], 30, got)
        self.assertGreaterEqual(got["sonar"], 30, got)
        self.assertGreaterEqual(got["cmd"], 30, got)
        self.assertGreaterEqual(float(diag.get("latency samples total", 0)), 30, diag)
        p50 = float(diag["latency camera stamp -> command p50 [ms]"])
        p99 = float(diag["latency camera stamp -> command p99 [ms]"])
        self.assertGreater(p50, 0.0)
        self.assertGreaterEqual(p99, p50)
        self.assertIn("deadline: periods without a fresh state", diag)
        self.assertEqual(diag["deadline: on missing state"], "stop")


if __name__ == "__main__":
    rospy.init_node("test_sim_nodelets")
    rostest.rosrun(PKG, "sim_nodelets", SimNodelets)
