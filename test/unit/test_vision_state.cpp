// The 11 vision states: numbering, names, thresholds and the lost-left / lost-right memory.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include "yamabico_rl/common/params.h"
#include "yamabico_rl/vision/vision_state.h"

using namespace yamabico_rl;
using namespace yamabico_rl::vision;

TEST(VisionStateNumbering, IndexIsPositionTimesThreePlusSize) {
  EXPECT_EQ(kNumVisionStates, 11);
  EXPECT_EQ(seenState(Position::Left, Size::Small), 0);
  EXPECT_EQ(seenState(Position::Left, Size::Large), 2);
  EXPECT_EQ(seenState(Position::Centre, Size::Medium), 4);
  EXPECT_EQ(seenState(Position::Right, Size::Small), 6);
  EXPECT_EQ(seenState(Position::Right, Size::Large), 8);
  EXPECT_EQ(lostState(LostSide::Left), 9);
  EXPECT_EQ(lostState(LostSide::Right), 10);
  for (int p = 0; p < 3; ++p) {
    for (int s = 0; s < 3; ++s) {
      const int i = seenState(static_cast<Position>(p), static_cast<Size>(s));
      EXPECT_TRUE(isSeenState(i));
      EXPECT_EQ(static_cast<int>(statePosition(i)), p);
      EXPECT_EQ(static_cast<int>(stateSize(i)), s);
    }
  }
  EXPECT_FALSE(isSeenState(kStateLostLeft));
  EXPECT_FALSE(isSeenState(kStateLostRight));
  EXPECT_FALSE(validState(-1));
  EXPECT_FALSE(validState(11));
}

TEST(VisionStateNumbering, NamesAreUniqueAndParseBack) {
  std::set<std::string> names, shorts;
  for (int i = 0; i < kNumVisionStates; ++i) {
    names.insert(stateName(i));
    shorts.insert(stateShortName(i));
    EXPECT_EQ(parseState(stateName(i)), i);
    EXPECT_EQ(parseState(stateShortName(i)), i);
  }
  EXPECT_EQ(names.size(), 11u);
  EXPECT_EQ(shorts.size(), 11u);
  EXPECT_STREQ(stateName(0), "left_small");
  EXPECT_STREQ(stateName(4), "centre_medium");
  EXPECT_STREQ(stateName(8), "right_large");
  EXPECT_STREQ(stateName(9), "lost_left");
  EXPECT_STREQ(stateName(10), "lost_right");
  EXPECT_STREQ(stateShortName(0), "Lt-S");
  EXPECT_STREQ(stateShortName(5), "C-Lg");
  EXPECT_STREQ(stateShortName(7), "R-M");
  EXPECT_STREQ(stateName(11), "invalid");
  EXPECT_STREQ(positionName(Position::Centre), "centre");
  EXPECT_STREQ(sizeName(Size::Large), "large");
  EXPECT_THROW(parseState("middle"), std::invalid_argument);
  EXPECT_THROW(parseLostSide("up"), std::invalid_argument);
}

TEST(VisionState, ThresholdsCutPositionAndSize) {
  VisionStateConfig c;
  c.position_left_max = 0.3;
  c.position_right_min = 0.7;
  c.size_medium_min = 0.4;
  c.size_large_min = 0.8;
  VisionState vs(c);
  EXPECT_EQ(vs.positionFor(0.0), Position::Left);
  EXPECT_EQ(vs.positionFor(0.299), Position::Left);
  EXPECT_EQ(vs.positionFor(0.3), Position::Centre);
  EXPECT_EQ(vs.positionFor(0.7), Position::Centre);
  EXPECT_EQ(vs.positionFor(0.701), Position::Right);
  EXPECT_EQ(vs.sizeFor(0.1), Size::Small);
  EXPECT_EQ(vs.sizeFor(0.4), Size::Medium);
  EXPECT_EQ(vs.sizeFor(0.79), Size::Medium);
  EXPECT_EQ(vs.sizeFor(0.8), Size::Large);
  EXPECT_EQ(vs.sizeFor(1.0), Size::Large);
  EXPECT_EQ(vs.update(true, 0.5, 0.5), seenState(Position::Centre, Size::Medium));
  EXPECT_EQ(vs.update(true, 0.9, 0.9), seenState(Position::Right, Size::Large));
  EXPECT_EQ(vs.update(true, 0.1, 0.1), seenState(Position::Left, Size::Small));
}

TEST(VisionState, RemembersTheSideWhereTheTargetWasLost) {
  VisionState vs;  // default lost side: left
  EXPECT_FALSE(vs.everSeen());
  EXPECT_EQ(vs.update(false, 0, 0), kStateLostLeft);  // never seen: the default
  // Target drifts from the centre to the right and leaves the image there.
  const double xs[] = {0.5, 0.6, 0.75, 0.95};
  for (double x : xs) EXPECT_TRUE(isSeenState(vs.update(true, x, 0.5)));
  EXPECT_TRUE(vs.everSeen());
  EXPECT_EQ(vs.update(false, 0, 0), kStateLostRight);
  EXPECT_EQ(vs.update(false, 0, 0), kStateLostRight);  // the memory holds while it stays unseen
  EXPECT_EQ(vs.lostSide(), LostSide::Right);
  // Seen again on the left, then hidden (e.g. by the obstacle): lost left.
  EXPECT_EQ(vs.update(true, 0.2, 0.5), seenState(Position::Left, Size::Medium));
  EXPECT_EQ(vs.update(false, 0, 0), kStateLostLeft);
  // Last seen in the centre but right of the middle: lost right; left of it: lost left.
  vs.update(true, 0.55, 0.5);
  EXPECT_EQ(vs.update(false, 0, 0), kStateLostRight);
  vs.update(true, 0.45, 0.5);
  EXPECT_EQ(vs.update(false, 0, 0), kStateLostLeft);
  // A new episode forgets it.
  vs.update(true, 0.9, 0.5);
  vs.reset();
  EXPECT_FALSE(vs.everSeen());
  EXPECT_EQ(vs.update(false, 0, 0), kStateLostLeft);
}

TEST(VisionState, DefaultLostSideIsConfigurable) {
  VisionStateConfig c;
  c.default_lost_side = "right";
  VisionState vs(c);
  EXPECT_EQ(vs.update(false, 0, 0), kStateLostRight);
  vs.update(true, 0.1, 0.5);
  EXPECT_EQ(vs.update(false, 0, 0), kStateLostLeft);
  // Changing the thresholds keeps the memory.
  c.size_large_min = 0.9;
  vs.setConfig(c);
  EXPECT_EQ(vs.update(false, 0, 0), kStateLostLeft);
}

TEST(VisionState, BadConfigsAreRefusedWithTheKeyName) {
  auto refused = [](VisionStateConfig c, const std::string& key) {
    try {
      VisionState vs(c);
    } catch (const ParamError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      return true;
    }
    return false;
  };
  VisionStateConfig c;
  c.position_left_max = 0.7;
  c.position_right_min = 0.3;
  EXPECT_TRUE(refused(c, "position_left_max"));
  c = VisionStateConfig();
  c.size_medium_min = 0.8;
  c.size_large_min = 0.5;
  EXPECT_TRUE(refused(c, "size_medium_min"));
  c = VisionStateConfig();
  c.size_large_min = 1.5;
  EXPECT_TRUE(refused(c, "size_large_min"));
  c = VisionStateConfig();
  c.default_lost_side = "behind";
  EXPECT_TRUE(refused(c, "default_lost_side"));
}
