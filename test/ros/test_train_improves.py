#!/usr/bin/env python3
"""rostest (train_improves.test): learning through the ROS graph (train.launch: the simulator in
lockstep, tracker, quantizer, q_policy in learn mode from an all-zero table) improves the success
rate: over the last `window` of `episodes` episodes it is higher, by at least `min_gain`, than over
the first `window` episodes. The run is deterministic for its seed (train_equivalence.test shows the
graph learns exactly the in-process table), so this is not a statistical test: it checks that what
the graph learns is worth learning.

The wait is bounded by progress, not by a fixed time: the graph's speed varies with the machine
(2,000 episodes took 93 s on 2026-12-14 and more than 270 s on a CI machine on 2026-12-16), so the
test fails when no episode ends for `stall_timeout` seconds (the graph hangs), or, as a last guard,
after `timeout` seconds in all.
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
        stall_timeout = float(rospy.get_param("~stall_timeout", 60.0))
        timeout = float(rospy.get_param("~timeout", 840.0))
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
        last_n, last_progress = 0, start
        stalled = False
        while time.time() - start < timeout and not rospy.is_shutdown():
            with lock:
                n = len(outcomes)
            if n >= episodes:
                break
            now = time.time()
            if n > last_n:
                last_n, last_progress = n, now
            elif now - last_progress > stall_timeout:
                stalled = True
                break
            if now - last_report > 10.0:
                print("%d episodes after %.0f s" % (n, now - start))
                last_report = now
            time.sleep(0.2)
        with lock:
            got = list(outcomes[:episodes])
        elapsed = time.time() - start
        why = ("no episode ended for %.0f s: the graph stalled" % stall_timeout if stalled else
               "the %.0f s limit was reached" % timeout)
        self.assertEqual(len(got), episodes,
                         "only %d of %d episodes after %.0f s (%s)" % (len(got), episodes, elapsed, why))
        first = sum(got[:window]) / float(window)
        last = sum(got[-window:]) / float(window)
        print("success rate: first %d episodes %.1f %%, last %d %.1f %% (%d episodes in %.0f s)" %
              (window, 100 * first, window, 100 * last, episodes, elapsed))
        self.assertGreaterEqual(last - first, min_gain,
                                "first %.3f, last %.3f: the graph did not learn" % (first, last))


if __name__ == "__main__":
    rostest.rosrun(PKG, "test_train_improves", TrainImproves, sys.argv)
