#!/usr/bin/env python3
"""rostest (roswtf.test): `roswtf` finds no error in the running sim graph.

Waits until the graph is up (the quantizer's and the tracker's outputs flow, the explorer commands the
wheels), runs roswtf against it (from a neutral directory, so it checks the running graph and the
environment, not whatever package the working directory happens to be in), prints its report and
fails on any ERROR of its online (graph) checks. Warnings, and the static checks of the installation,
are printed, not failed on (see below).
"""
import os
import re
import subprocess
import tempfile
import time
import unittest

import rospy
import rostest
from yamabico_rl.msg import SonarState, TargetObservation, WheelCommand

PKG = "yamabico_rl"
ANSI = re.compile(r"\x1b\[[0-9;]*m")
GRAPH_START = "Beginning tests of your ROS graph"


class Roswtf(unittest.TestCase):
    def test_roswtf_reports_no_error(self):
        seen = set()
        subs = [rospy.Subscriber(t, c, lambda m, t=t: seen.add(t))
                for t, c in (("sonar/state", SonarState), ("target/observation", TargetObservation),
                             ("wheel_cmd", WheelCommand))]
        deadline = time.time() + 30
        while len(seen) < len(subs) and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.1)
        self.assertEqual(len(seen), len(subs), "the graph did not come up: only %s" % sorted(seen))
        for s in subs:
            s.unregister()
        time.sleep(1.0)  # let the unregistrations settle before roswtf looks at the graph
        env = dict(os.environ)
        env["PATH"] = "/usr/bin:/bin:" + env.get("PATH", "")
        with tempfile.TemporaryDirectory() as cwd:
            r = subprocess.run(["roswtf"], cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               universal_newlines=True, timeout=60)
        out = ANSI.sub("", r.stdout)
        print("roswtf (exit %d):\n%s" % (r.returncode, out))
        self.assertEqual(r.returncode, 0, "roswtf failed:\n" + out)
        static, sep, online = out.partition(GRAPH_START)
        self.assertTrue(sep and "Online checks summary" in online, "roswtf did not check the running graph:\n" + out)
        errors = [l for l in online.splitlines() if l.startswith("ERROR")]
        self.assertFalse(errors, "roswtf reports errors in the running graph:\n" + out)
        # The static checks look at the installation, not at this package's graph: on Debian 12 roswtf
        # always reports "ROS_ROOT [/usr/share/ros] does not point to a directory" (its default for an
        # unset ROS_ROOT, a directory Debian does not ship). Shown, not failed on.
        for l in static.splitlines():
            if l.startswith("ERROR"):
                print("roswtf static check (the installation, not the graph): " + l)


if __name__ == "__main__":
    rospy.init_node("roswtf_test")
    rostest.rosrun(PKG, "roswtf", Roswtf)
