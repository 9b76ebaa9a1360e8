#!/usr/bin/env python3
"""rostest (explorer.test): the yamabico_explorer node in lockstep, fed sonar arrays by the test.

- It answers every array with one wheel command and records exactly the arrays' front ranges, one
  whole row each, and reports the count on /diagnostics.
- A write that fails while recording (here: a file size limit with SIGXFSZ ignored, which fails a
  write as a full disk does) stops the node with status 1 and a FATAL naming the rows written; the
  file is cut back to those complete rows.
- Started again on that file (as roslaunch respawns it), it continues the recording after its last
  complete row; a file that is not a recording of its sonars is refused and left as it was.
- A recording it cannot start (/dev/full) stops it at start-up with status 1.
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from roslib.packages import find_node
from yamabico_rl.msg import SonarArray, WheelCommand

PKG = "yamabico_rl"
CONFIG_ERROR = 78  # node_main.h kConfigErrorStatus: a file or parameter refused at start-up ends the launch


def ranges_of(i):
    """Array i's 12 ranges: values exact in float32 (and some infinities) that the CSV must carry exactly."""
    return [float("inf") if (i + k) % 17 == 0 else 0.125 * ((i * 7 + k) % 40) + 0.0625 for k in range(12)]


def rows_of(indices):
    """The rows the arrays `indices` make: their 7 front ranges."""
    return [ranges_of(i)[:7] for i in indices]


class ExplorerNode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_explorer_node")
        # Inherited by the nodes: a write past a file size limit then fails with EFBIG, as a write to a
        # full disk fails with ENOSPC, instead of killing the process.
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        cls.exe = find_node(PKG, "yamabico_explorer")
        cls.tmp = tempfile.mkdtemp(prefix="yamabico_explorer_test_")
        cls.cmds = []
        cls.diag = {}
        cls.lock = threading.Lock()
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diag, queue_size=100)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def on_cmd(cls, msg):
        with cls.lock:
            cls.cmds.append(msg)

    @classmethod
    def on_diag(cls, msg):
        with cls.lock:
            for st in msg.status:
                cls.diag[st.name] = (st.level, st.message, {kv.key: kv.value for kv in st.values})

    def start(self, name, record_csv, limit_bytes=None):
        """Starts the node `name` on topics of its own (/name/sonar, /name/wheel_cmd): a connection
        left from the previous case cannot pass for this node's subscription."""
        self.assertTrue(self.exe, "yamabico_explorer not found")
        with self.lock:
            del self.cmds[:]
        self.sonar_pub = rospy.Publisher("/%s/sonar" % name, SonarArray, queue_size=100)
        self.cmd_sub = rospy.Subscriber("/%s/wheel_cmd" % name, WheelCommand, self.on_cmd, queue_size=1000)
        for key, value in (("lockstep", True), ("seed", 3), ("record_csv", record_csv), ("diagnostic_period", 0.2)):
            rospy.set_param("/%s/%s" % (name, key), value)

        remaps = ["%s:=/%s/%s" % (t, name, t) for t in ("sonar", "wheel_cmd", "episode")]
        prefix = ["prlimit", "--fsize=%d" % limit_bytes] if limit_bytes is not None else []
        # restore_signals=False: Popen would otherwise give the child SIGXFSZ's default back.
        return subprocess.Popen(prefix + [self.exe[0], "__name:=" + name] + remaps, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, universal_newlines=True, restore_signals=False)

    def finish(self, proc, interrupt=True):
        """The node's exit status and output, after SIGINT when `interrupt`; killed if it hangs."""
        if interrupt and proc.poll() is None:
            proc.send_signal(signal.SIGINT)
        try:
            out, _ = proc.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, _ = proc.communicate()
            self.fail("the explorer did not exit within 20 s:\n" + out)
        return proc.returncode, out

    def status(self, node):
        """The last status of `node`'s "explorer" task ("<node>: explorer", with or without the leading /)."""
        for name, st in self.diag.items():
            if name.lstrip("/") == node + ": explorer":
                return st
        return (0, "", {})

    def wait_for(self, what, cond, timeout=20.0):
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                if cond():
                    return
            time.sleep(0.05)
        self.fail("timed out waiting for " + what)

    def wait_connected(self, proc):
        """Both ways: the node's sonar subscription and this test's wheel_cmd subscription (a lockstep
        answer sent before the latter connects would be lost, and no other would come)."""
        deadline = time.time() + 20.0
        while (self.sonar_pub.get_num_connections() == 0 or self.cmd_sub.get_num_connections() == 0) and \
                time.time() < deadline and proc.poll() is None:
            time.sleep(0.05)
        self.assertGreater(self.sonar_pub.get_num_connections(), 0, "the explorer did not subscribe to sonar")
        self.assertGreater(self.cmd_sub.get_num_connections(), 0, "no connection to the explorer's wheel_cmd")

    def publish(self, i):
        msg = SonarArray()
        msg.header.stamp = rospy.Time.now()
        msg.ranges = ranges_of(i)
        msg.max_range = 5.0
        self.sonar_pub.publish(msg)

    def read_rows(self, path):
        with open(path) as f:
            text = f.read()
        self.assertTrue(text.endswith("\n"), "the file ends in an incomplete row: %r" % text[-40:])
        lines = text.splitlines()
        self.assertEqual(lines[0], "d0,d1,d2,d3,d4,d5,d6")
        return [[float(x) for x in line.split(",")] for line in lines[1:]]

    def feed(self, proc, indices):
        """Publishes arrays `indices` one at a time, each after the node's answer to the one before."""
        for k, i in enumerate(indices):
            with self.lock:
                before = len(self.cmds)
            self.publish(i)
            self.wait_for("the answer to array %d" % i, lambda: len(self.cmds) > before or proc.poll() is not None)
            self.assertIsNone(proc.poll(), "the explorer exited after %d arrays" % k)

    def test_answers_and_records_every_array(self):
        path = os.path.join(self.tmp, "explore.csv")
        proc = self.start("explorer_rec", path)
        try:
            self.wait_connected(proc)
            n = 60
            self.feed(proc, range(n))
            self.wait_for("the explorer's diagnostics with %d rows" % n,
                          lambda: self.status("explorer_rec")[2].get("rows recorded") == str(n))
            level, message, values = self.status("explorer_rec")
            self.assertEqual(level, 0, message)
            self.assertEqual(values["sonar messages"], str(n))
            self.assertEqual(values["commands sent"], str(n))
            self.assertEqual(values["mode"], "lockstep")
            rows = self.read_rows(path)  # flushed row by row: complete while the node runs
            self.assertEqual(rows, rows_of(range(n)))
            with self.lock:
                levels = [(c.left, c.right) for c in self.cmds]
            self.assertEqual(len(levels), n)
            self.assertTrue(all(l in (-1, 0, 1) and r in (-1, 0, 1) for l, r in levels), levels)
        finally:
            status, out = self.finish(proc)
        self.assertEqual(status, 0, out)

    def test_failed_write_stops_the_node_and_keeps_whole_rows(self):
        path = os.path.join(self.tmp, "limited.csv")
        proc = self.start("explorer_full", path, limit_bytes=300)
        try:
            self.wait_connected(proc)
            for i in range(200):
                if proc.poll() is not None:
                    break
                self.publish(i)
                time.sleep(0.02)
        finally:
            status, out = self.finish(proc, interrupt=False)
        print(out)
        self.assertEqual(status, 1, out)
        self.assertIn("writing '%s' failed (File too large)" % path, out)
        self.assertIn("the file holds those rows", out)
        rows = self.read_rows(path)
        self.assertIn("after %d rows" % len(rows), out)
        self.assertGreater(len(rows), 0)
        self.assertLessEqual(os.path.getsize(path), 300)
        self.assertEqual(rows, rows_of(range(len(rows))))

        # Started again on the file, as roslaunch respawns it (the limit gone): it goes on after those rows.
        kept = len(rows)
        proc = self.start("explorer_again", path)
        try:
            self.wait_connected(proc)
            self.feed(proc, range(kept, kept + 10))
        finally:
            status, out = self.finish(proc)
        self.assertEqual(status, 0, out)
        self.assertIn("continuing the recording %s after its %d rows" % (path, kept), out)
        self.assertEqual(self.read_rows(path), rows_of(range(kept + 10)))

    def test_continues_a_recording_cut_short_mid_row(self):
        path = os.path.join(self.tmp, "cut.csv")
        with open(path, "w") as f:
            f.write("d0,d1,d2,d3,d4,d5,d6\n")
            for row in rows_of(range(3)):
                f.write(",".join(repr(v) for v in row) + "\n")
            f.write("0.0625,1.5,2.")  # a power loss mid-row
        proc = self.start("explorer_cut", path)
        try:
            self.wait_connected(proc)
            self.feed(proc, range(3, 8))
        finally:
            status, out = self.finish(proc)
        self.assertEqual(status, 0, out)
        self.assertIn("ended in an incomplete row (13 bytes): removed", out)
        self.assertEqual(self.read_rows(path), rows_of(range(8)))

    def test_refuses_a_file_that_is_not_its_recording(self):
        path = os.path.join(self.tmp, "other.csv")
        text = "time,x,y\n0,1,2\n"
        with open(path, "w") as f:
            f.write(text)
        status, out = self.finish(self.start("explorer_other", path), interrupt=False)
        self.assertEqual(status, CONFIG_ERROR, out)
        self.assertIn("exists and is not a recording of 7 sonars (its first line is 'time,x,y'", out)
        with open(path) as f:
            self.assertEqual(f.read(), text)

    def test_a_recording_it_cannot_start_stops_it_at_once(self):
        status, out = self.finish(self.start("explorer_devfull", "/dev/full"), interrupt=False)
        self.assertEqual(status, CONFIG_ERROR, out)
        self.assertIn("cannot write '/dev/full': No space left on device", out)

if __name__ == "__main__":
    rostest.rosrun(PKG, "test_explorer_node", ExplorerNode, sys.argv)
