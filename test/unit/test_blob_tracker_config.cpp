// One name per parameter: config/tracker.yaml, cfg/Tracker.cfg and TrackerConfig::visit() list the
// same keys with the same defaults and ranges (a key spelt differently in one of them would be
// silently ignored by that reader).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <type_traits>

#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/vision/tracker_config.h"

using namespace yamabico_rl;
using namespace yamabico_rl::vision;

namespace {

struct Field {
  std::string value;  // default, as text
  double min = 0, max = 0;
  bool is_string = false;
  bool integral = false;
};

std::string text(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

struct Collector {
  std::map<std::string, Field> fields;
  template <class T>
  void operator()(const std::string& name, T& v, double min, double max, const char*) {
    fields[name] = Field{text(static_cast<double>(v)), min, max, false, std::is_integral<T>::value};
  }
  void operator()(const std::string& name, std::string& v, double, double, const char*) {
    fields[name] = Field{v, 0, 0, true, false};
  }
};

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(TrackerConfigFiles, YamlListsEveryKeyWithTheDefaults) {
  TrackerConfig defaults, loaded;
  loaded.hue_min = 0;  // so that a key missing from the file would show
  loaded.state.default_lost_side = "right";
  loadYamlParams(std::string(YAMABICO_SOURCE_DIR) + "/config/tracker.yaml", loaded);
  Collector a, b;
  defaults.visit(a);
  loaded.visit(b);
  for (const auto& [name, f] : a.fields) {
    EXPECT_EQ(b.fields[name].value, f.value) << name;
  }
  // And every key of the visitor is written in the file (not just defaulted).
  const std::string yaml = readFile(std::string(YAMABICO_SOURCE_DIR) + "/config/tracker.yaml");
  for (const auto& [name, f] : a.fields) {
    EXPECT_TRUE(std::regex_search(yaml, std::regex("(^|\\n)" + name + ":"))) << name << " missing from tracker.yaml";
  }
}

TEST(TrackerConfigFiles, DynamicReconfigureHasTheSameNamesDefaultsAndRanges) {
  const std::string cfg = readFile(std::string(YAMABICO_SOURCE_DIR) + "/cfg/Tracker.cfg");
  // .add("name", type, level, "doc", default, min, max) or .add("name", str_t, level, "doc", "default", ...)
  const std::regex add(R"re(\.add\(\s*"(\w+)"\s*,\s*(\w+)\s*,\s*\d+\s*,\s*"[^"]*"\s*,\s*)re"
                       R"re(("?[-\w.]+"?)\s*(?:,\s*([-\d.e]+)\s*,\s*([-\d.e]+))?)re");
  std::map<std::string, std::smatch> found;
  for (auto it = std::sregex_iterator(cfg.begin(), cfg.end(), add); it != std::sregex_iterator(); ++it) {
    found[(*it)[1].str()] = *it;
  }
  TrackerConfig defaults;
  Collector c;
  defaults.visit(c);
  EXPECT_EQ(found.size(), c.fields.size());
  for (const auto& [name, f] : c.fields) {
    auto it = found.find(name);
    ASSERT_NE(it, found.end()) << name << " missing from cfg/Tracker.cfg";
    const std::smatch& m = it->second;
    if (f.is_string) {
      EXPECT_EQ(m[2].str(), "str_t") << name;
      EXPECT_EQ(m[3].str(), "\"" + f.value + "\"") << name;
    } else {
      EXPECT_DOUBLE_EQ(std::stod(m[3].str()), std::stod(f.value)) << name;
      EXPECT_DOUBLE_EQ(std::stod(m[4].str()), f.min) << name;
      EXPECT_DOUBLE_EQ(std::stod(m[5].str()), f.max) << name;
      EXPECT_EQ(m[2].str(), f.integral ? "int_t" : "double_t") << name;
    }
  }
}

TEST(TrackerConfigFiles, UnknownOrBadYamlKeysAreRefused) {
  TrackerConfig c;
  EXPECT_THROW(readYamlParams(YAML::Load("hue_minimum: 10"), c, "test"), ParamError);
  EXPECT_THROW(readYamlParams(YAML::Load("hue_min: 200"), c, "test"), ParamError);
  EXPECT_THROW(readYamlParams(YAML::Load("hue_min: yellow"), c, "test"), ParamError);
  TrackerConfig d;
  readYamlParams(YAML::Load("{hue_min: 15, default_lost_side: right}"), d, "test");
  d.check();
  EXPECT_EQ(d.hue_min, 15);
  EXPECT_EQ(d.state.default_lost_side, "right");
  TrackerConfig e;
  readYamlParams(YAML::Load("default_lost_side: up"), e, "test");  // strings are checked by check()
  EXPECT_THROW(e.check(), ParamError);
}
