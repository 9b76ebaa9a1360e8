#!/usr/bin/env python3
"""rostest (config_errors.test): a refused file or parameter ends the launch with its message.

Each case runs scripts/yamabico_launch (the launcher of ./yamabico sim and ./yamabico robot) against
this test's master and checks that the launch ends by itself with status 78 (a node's configuration
error, include/yamabico_rl/ros/node_main.h), that the output carries the refusing node's own message,
and that the node was not respawned (its FATAL line appears once):
  - sim.launch with controller:=explorer and a truncated map (respawn:=true, the default);
  - sim.launch with a policy directory whose q_table.txt is cut short (respawn:=true);
  - robot.launch emulate:=true with an unknown private parameter of yamabico_base.
"""
import os
import shutil
import subprocess
import tempfile
import time
import unittest

import rospkg
import rostest
from roslib.packages import find_node

PKG = "yamabico_rl"
CONFIG_ERROR = 78
LIMIT = 60.0  # [s] a bound on the wait, not a speed requirement (docs/BENCHMARKS.md has the times)


class ConfigErrors(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.share = rospkg.RosPack().get_path(PKG)
        exe = find_node(PKG, "yamabico_launch")
        assert exe, "yamabico_launch not installed"
        cls.launcher = exe[0]
        # by path: under ctest the package is found both in the source and in the install space
        cls.sim_launch = os.path.join(cls.share, "launch", "sim.launch")
        cls.tmp = tempfile.mkdtemp(prefix="yamabico_config_errors_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def launch(self, *args):
        """Runs the launcher; returns (status, output, seconds). Killed (and failed) past LIMIT."""
        t0 = time.time()
        p = subprocess.Popen([self.launcher] + list(args), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             universal_newlines=True, start_new_session=True)
        try:
            out, _ = p.communicate(timeout=LIMIT)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, 2)
            try:
                out, _ = p.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, 9)
                out, _ = p.communicate()
            self.fail("the launch did not end within %.0f s:\n%s" % (LIMIT, out[-4000:]))
        return p.returncode, out, time.time() - t0

    def check_refused(self, status, out, node, text):
        self.assertEqual(status, CONFIG_ERROR, out[-4000:])
        self.assertIn(text, out)
        fatal = [l for l in out.splitlines() if "[FATAL]" in l and ("%s:" % node) in l]
        self.assertEqual(len(fatal), 1, "the refusing node ran %d times (respawned?):\n%s" % (len(fatal), out[-4000:]))
        self.assertIn("%s refused its configuration" % node, out)

    def test_truncated_map_ends_the_sim_bringup(self):
        src = os.path.join(self.share, "config", "maps", "default_12x8.map")
        bad = os.path.join(self.tmp, "truncated.map")
        with open(src, "rb") as f:
            data = f.read()
        with open(bad, "wb") as f:
            f.write(data[: len(data) // 2])
        status, out, secs = self.launch(self.sim_launch, "rviz:=false", "controller:=explorer", "map:=" + bad)
        self.check_refused(status, out, "sonar_quantizer", bad)
        print("truncated map: the launch ended after %.1f s with status %d" % (secs, status))

    def test_damaged_policy_ends_the_sim_bringup(self):
        src = os.path.join(self.share, "config", "policies", "paper")
        bad = os.path.join(self.tmp, "policy")
        shutil.copytree(src, bad)
        table = os.path.join(bad, "q_table.txt")
        with open(table) as f:
            lines = f.read().splitlines(True)
        with open(table, "w") as f:
            f.writelines(lines[: len(lines) // 2])  # the header (with its map line) and half the rows
        status, out, secs = self.launch(self.sim_launch, "rviz:=false", "policy:=" + bad)
        self.check_refused(status, out, "q_policy", "q_table.txt")
        print("damaged policy: the launch ended after %.1f s with status %d" % (secs, status))

    def test_unknown_parameter_ends_the_robot_bringup(self):
        launch = os.path.join(self.tmp, "robot_unknown_parameter.launch")
        with open(launch, "w") as f:
            f.write("""<launch>
  <include file="$(find yamabico_rl)/launch/robot.launch">
    <arg name="emulate" value="true"/>
    <arg name="emulator_link" value="%s/base"/>
  </include>
  <param name="yamabico_base/cmd_timout" value="0.5"/>
</launch>
""" % self.tmp)
        status, out, secs = self.launch(launch)
        self.check_refused(status, out, "yamabico_base", "unknown parameter '/yamabico_base/cmd_timout'")
        print("unknown parameter: the launch ended after %.1f s with status %d" % (secs, status))

    def test_refusal_while_the_launch_is_still_starting(self):
        # A node that refuses at once, while roslaunch still starts the nodes after it: roslaunch fails to
        # add the next process to the monitor that the refusal shut down, and exits 1 on its own; the
        # refusal must still decide the status.
        refuser = os.path.join(self.tmp, "refuse.sh")
        with open(refuser, "w") as f:
            f.write("#!/bin/sh\necho '[FATAL] refuser: refused its test configuration'\nexit %d\n" % CONFIG_ERROR)
        os.chmod(refuser, 0o755)
        launch = os.path.join(self.tmp, "refusal_during_start.launch")
        later = "".join('  <node pkg="%s" type="yamabico_urdf" name="later_%d" launch-prefix="sleep 30"/>\n' % (PKG, i)
                        for i in range(40))
        with open(launch, "w") as f:
            f.write('<launch>\n  <node pkg="%s" type="yamabico_urdf" name="refuser" output="screen" launch-prefix="%s"/>\n%s</launch>\n'
                    % (PKG, refuser, later))
        status, out, secs = self.launch(launch)
        self.check_refused(status, out, "refuser", "refused its test configuration")
        print("refusal during start: the launch ended after %.1f s with status %d" % (secs, status))


if __name__ == "__main__":
    rostest.rosrun(PKG, "config_errors", ConfigErrors)
