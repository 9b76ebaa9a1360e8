#!/usr/bin/env python3
"""rostest: every topic that a display of config/yamabico_rl.rviz shows is published by sim.launch.

It reads the rviz config itself (every `Topic:`, `Marker Topic:` and `Image Topic:` of an enabled
display), so a display added, renamed or pointed at a topic nobody publishes fails this test.
"""
import os
import sys
import time
import unittest

import rospy
import rostest
import yaml

PKG = "yamabico_rl"
TOPIC_KEYS = ("Topic", "Marker Topic", "Image Topic")


def display_topics(path):
    with open(path) as f:
        cfg = yaml.safe_load(f)
    found = []

    def walk(displays):
        for d in displays or []:
            if not d.get("Enabled", True):
                continue
            for k in TOPIC_KEYS:
                if isinstance(d.get(k), str) and d[k]:
                    found.append((d.get("Name", d.get("Class")), d[k]))
            walk(d.get("Displays"))

    walk(cfg["Visualization Manager"]["Displays"])
    return found


class RvizTopics(unittest.TestCase):
    def test_every_display_has_a_publisher_and_messages(self):
        path = rospy.get_param("~rviz_config")
        topics = display_topics(path)
        self.assertGreater(len(topics), 10, "the rviz config lists almost no topics: %s" % topics)
        received = {}
        subs = []
        for name, topic in topics:
            cls = None
            deadline = time.time() + 30
            while cls is None and time.time() < deadline and not rospy.is_shutdown():
                for t, type_name in rospy.get_published_topics():
                    if t == topic:
                        import roslib.message
                        cls = roslib.message.get_message_class(type_name)
                if cls is None:
                    time.sleep(0.2)
            self.assertIsNotNone(cls, "display '%s': nobody publishes %s" % (name, topic))
            subs.append(rospy.Subscriber(topic, cls, lambda m, t=topic: received.__setitem__(t, True)))
        deadline = time.time() + 30
        while len(received) < len(topics) and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.1)
        missing = [t for _, t in topics if t not in received]
        self.assertEqual(missing, [], "no message on: %s" % missing)
        self.assertTrue(rospy.has_param("/robot_description"), "the RobotModel display needs /robot_description")


if __name__ == "__main__":
    rospy.init_node("test_rviz_topics")
    rostest.rosrun(PKG, "rviz_topics", RvizTopics, sys.argv)
