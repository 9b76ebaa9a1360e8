#!/usr/bin/env python3
"""rostest (faults_respawn.test): nodes SIGKILLed mid-run are respawned and the graph carries on.

The real-time sim graph runs with respawn on. One after the other the tracker, the quantizer and the
policy are killed with SIGKILL (their pid asked from the node itself, as `rosnode info` does). Each must
come back as a new process and publish again, wheel commands must flow again, the robot must stand
still while the policy is dead (the simulator stops the wheels after cmd_timeout), and the respawned
policy must start from the table it saved before it was killed (not from zero).
"""
import os
import shutil
import signal
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from nav_msgs.msg import Odometry
from yamabico_rl.msg import EpisodeEvent, PolicyStatus, SonarState, TargetObservation, WheelCommand

PKG = "yamabico_rl"
CALLER = "/faults_respawn_test"


def read_table(path):
    """The values of a q_table.txt, as a list of rows of floats."""
    with open(path) as f:
        lines = f.read().split("\n")
    start = lines.index("values") + 1
    end = lines.index("end")
    return [[float(x) for x in line.split()] for line in lines[start:end]]


def nonzero(table):
    return {(s, a) for s, row in enumerate(table) for a, v in enumerate(row) if v != 0.0}


class Counter:
    """Counts the messages of a topic and remembers when the last one came (wall time)."""

    def __init__(self, topic, cls, keep=None):
        self.n = 0
        self.last = 0.0
        self.keep = keep
        self.items = []
        self.sub = rospy.Subscriber(topic, cls, self.cb, queue_size=100)

    def cb(self, msg):
        self.n += 1
        self.last = time.time()
        if self.keep:
            self.items.append((self.last, self.keep(msg)))


class FaultsRespawn(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.master = rosgraph.Master(CALLER)
        cls.save_dir = rospy.get_param("~save_dir")
        cls.obs = Counter("target/observation", TargetObservation)
        cls.sonar = Counter("sonar/state", SonarState)
        cls.cmd = Counter("wheel_cmd", WheelCommand)
        cls.status = Counter("q_policy/status", PolicyStatus, keep=lambda m: m.role)
        cls.episodes = Counter("episode", EpisodeEvent)
        cls.odom = Counter("odom", Odometry,
                           keep=lambda m: abs(m.twist.twist.linear.x) + abs(m.twist.twist.angular.z))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.save_dir, ignore_errors=True)

    def wait_for(self, what, cond, timeout):
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            if cond():
                return
            time.sleep(0.05)
        self.fail("no %s within %.0f s" % (what, timeout))

    def pid(self, node):
        """The node's pid, or None while it is dead or not registered yet."""
        try:
            uri = self.master.lookupNode(node)
            code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(CALLER)
            return pid if code == 1 else None
        except Exception:
            return None

    def flowing_after(self, counter, t):
        return counter.last > t

    def kill_and_wait_back(self, node, counter, wait_back=20.0):
        old = self.pid(node)
        self.assertIsNotNone(old, "%s is not running" % node)
        t_kill = time.time()
        os.kill(old, signal.SIGKILL)
        new = []
        self.wait_for("respawned %s (old pid %d)" % (node, old),
                      lambda: new.append(self.pid(node)) or new[-1] not in (None, old), wait_back)
        t_back = time.time()
        self.wait_for("%s from the respawned %s" % (counter.sub.name, node),
                      lambda: self.flowing_after(counter, t_back), 15.0)
        self.wait_for("wheel_cmd after %s came back" % node, lambda: self.flowing_after(self.cmd, t_back), 15.0)
        rospy.loginfo("%s: pid %d killed, pid %d back after %.1f s, publishing after %.1f s", node, old, new[-1],
                      t_back - t_kill, counter.last - t_kill)
        return t_kill, t_back

    def test_killed_nodes_come_back_and_the_graph_carries_on(self):
        t0 = time.time()
        table_path = os.path.join(self.save_dir, "q_table.txt")
        # The graph runs: states, commands, and a first save of the table.
        self.wait_for("states and commands", lambda: self.obs.n > 5 and self.sonar.n > 5 and self.cmd.n > 5, 30.0)
        self.wait_for("a saved table in %s" % self.save_dir, lambda: os.path.exists(table_path), 15.0)

        self.kill_and_wait_back("/target_tracker", self.obs)
        self.kill_and_wait_back("/sonar_quantizer", self.sonar)

        # The policy: let it learn some entries, take the table it saved last, kill it.
        def learned():
            try:
                return len(nonzero(read_table(table_path)))
            except (OSError, ValueError):
                return 0
        self.wait_for("a saved table with 5 learned entries", lambda: learned() >= 5, 30.0)
        old_pid = self.pid("/q_policy")
        self.assertIsNotNone(old_pid)
        os.kill(old_pid, signal.SIGSTOP)  # freeze it so that the table on disk is its last one
        saved = read_table(table_path)
        saved_mtime = os.stat(table_path).st_mtime
        before = nonzero(saved)
        self.assertGreater(len(before), 0, "the policy saved an all-zero table: it did not learn")
        self.assertEqual(rospy.get_param("/q_policy/policy"), "", "the first q_policy should learn from zero")
        t_kill = time.time()
        os.kill(old_pid, signal.SIGKILL)

        # Dead (respawn_delay 3 s): no commands, and the simulator stops the wheels after cmd_timeout.
        cmd_timeout = rospy.get_param("/yamabico_sim/cmd_timeout")
        time.sleep(cmd_timeout + 1.5)
        self.assertIsNone(self.pid("/q_policy"), "q_policy came back before respawn_delay")
        self.assertLess(self.cmd.last, t_kill + 0.5, "wheel commands while the policy is dead")
        stopped = [v for t, v in self.odom.items if t > t_kill + cmd_timeout + 0.5]
        self.assertGreater(len(stopped), 3, "no odometry while the policy is dead")
        self.assertLess(max(stopped), 1e-6, "the robot moves while the policy is dead: %s" % stopped)

        # Back: a new process that loaded the saved table, commands again, and its next save keeps
        # every entry the old one had learned (a start from zero would have lost most of them).
        self.wait_for("the respawned q_policy", lambda: self.pid("/q_policy") not in (None, old_pid), 20.0)
        t_back = time.time()
        self.assertEqual(rospy.get_param("/q_policy/policy"), self.save_dir,
                         "the respawned q_policy did not load the saved table")
        self.wait_for("wheel_cmd from the respawned q_policy", lambda: self.flowing_after(self.cmd, t_back), 15.0)
        self.wait_for("decisions of the respawned q_policy",
                      lambda: any(t > t_back and r == "decide" for t, r in self.status.items), 15.0)
        self.wait_for("a save by the respawned q_policy", lambda: os.stat(table_path).st_mtime > saved_mtime
                      and os.stat(table_path).st_mtime > t_back, 15.0)
        after = nonzero(read_table(table_path))
        lost = before - after
        self.assertFalse(lost, "%d of %d learned entries lost on respawn" % (len(lost), len(before)))
        self.assertGreaterEqual(len(after), len(before))
        self.wait_for("the robot moving again", lambda: any(v > 1e-3 for t, v in self.odom.items if t > t_back), 15.0)
        rospy.loginfo("policy: %d learned entries saved, %d after the respawn; %d episode events; %.1f s in all",
                      len(before), len(after), self.episodes.n, time.time() - t0)


if __name__ == "__main__":
    rospy.init_node("faults_respawn_test")
    rostest.rosrun(PKG, "faults_respawn", FaultsRespawn)
