#!/usr/bin/env python3
"""rostest (train_improves.test): learning through the ROS graph (train.launch: the simulator in
lockstep, tracker, quantizer, q_policy in learn mode from an all-zero table) improves the success
rate: over the last `window` of `episodes` episodes it is higher, by at least `min_gain`, than over
the first `window` episodes. The run is deterministic for its seed (train_equivalence.test shows the
graph learns exactly the in-process table), so this is not a statistical test: it checks that what
the graph learns is worth learning.
"""
import sys
import threading
import time
import unittest

import rospy
import rostest
from yamabico_rl.msg import EpisodeEvent

PKG = "yamabico_rl"


class TrainImproves(unittest.TestCase):
    def test_success_rate_rises(self):
        rospy.init_node("test_train_improves")
        episodes = int(rospy.get_param("~episodes"))
        window = int(rospy.get_param("~window"))
        min_gain = float(rospy.get_param("~min_gain"))
        timeout = float(rospy.get_param("~timeout", 240.0))
        self.assertLessEqual(2 * window, episodes)
        outcomes = []
        lock = threading.Lock()

        def on_event(e):
            if e.outcome != EpisodeEvent.RESET:
                with lock:
                    outcomes.append(e.outcome == EpisodeEvent.SUCCESS)

        rospy.Subscriber("/episode", EpisodeEvent, on_event, queue_size=1000)
        start = time.time()
        last_report = start
        while time.time() - start < timeout and not rospy.is_shutdown():
            with lock:
                n = len(outcomes)
            if n >= episodes:
                break
            if time.time() - last_report > 10.0:
                print("%d episodes after %.0f s" % (n, time.time() - start))
                last_report = time.time()
            time.sleep(0.2)
        with lock:
            got = list(outcomes[:episodes])
        self.assertEqual(len(got), episodes, "only %d of %d episodes within %.0f s" % (len(got), episodes, timeout))
        first = sum(got[:window]) / float(window)
        last = sum(got[-window:]) / float(window)
        print("success rate: first %d episodes %.1f %%, last %d %.1f %% (%d episodes in %.0f s)" %
              (window, 100 * first, window, 100 * last, episodes, time.time() - start))
        self.assertGreaterEqual(last - first, min_gain,
                                "first %.3f, last %.3f: the graph did not learn" % (first, last))


if __name__ == "__main__":
    rostest.rosrun(PKG, "test_train_improves", TrainImproves, sys.argv)
