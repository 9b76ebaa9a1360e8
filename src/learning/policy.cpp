#include "yamabico_rl/learning/policy.h"

#include <dirent.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/sonar/som_file.h"

namespace yamabico_rl {
namespace learning {
namespace {

bool readFile(const std::string& path, std::string& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream ss;
  ss << f.rdbuf();
  out = ss.str();
  return true;
}

std::vector<std::string> listDir(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) names.push_back(e->d_name);
    closedir(d);
  }
  return names;
}

/** True for a temporary file that writeFileAtomically() leaves when killed while writing one of a
 * policy directory's own files: "<name>.tmp.XXXXXX". */
bool isPolicyTemporary(const std::string& name) {
  const auto at = name.find(".tmp.");
  if (at == std::string::npos || name.size() != at + 5 + 6) return false;
  const std::string base = name.substr(0, at);
  static const char* const kOwn[] = {"q_table.txt", "config.yaml", "summary.json", "learning_curve.csv",
                                     "learning_curve.png"};
  for (const char* own : kOwn) {
    if (base == own) return true;
  }
  return base.rfind("som_", 0) == 0 && base.size() > 8 && base.substr(base.size() - 4) == ".map";
}

}  // namespace

void removeStaleTemporaries(const std::string& dir) {
  for (const std::string& name : listDir(dir)) {
    if (isPolicyTemporary(name)) std::remove((dir + "/" + name).c_str());
  }
}

std::string contentHash(const std::string& bytes) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void savePolicy(const std::string& dir, const QTable& q, const sonar::KohonenMap& map, int vision_states,
                const std::string& config_yaml, const std::string& summary_json) {
  try {
    makeDirectories(dir);
  } catch (const std::runtime_error& e) {
    throw PolicyError(std::string("cannot create the policy directory: ") + e.what());
  }
  const int sonar_states = map.nodeCount() + 128;
  if (q.states() != vision_states * sonar_states) throw PolicyError("the Q table does not fit the map's state space");
  const std::string map_text = sonar::somMapToString(map);
  const std::string map_name = "som_" + contentHash(map_text) + ".map";
  removeStaleTemporaries(dir);
  writeFileAtomically(dir + "/" + map_name, map_text);
  // The config rarely changes between saves into one directory (the policy node saves the same one
  // periodically): written only when it does, so that such saves have no window for a mismatch.
  std::string current_config;
  if (!config_yaml.empty() && !(readFile(dir + "/config.yaml", current_config) && current_config == config_yaml)) {
    writeFileAtomically(dir + "/config.yaml", config_yaml);
  }
  // Before the table too: q_table.txt appears last, so whoever waits for it finds the whole directory.
  if (!summary_json.empty()) writeFileAtomically(dir + "/summary.json", summary_json);

  std::string text;
  text.reserve(static_cast<size_t>(q.states()) * 9 * 12 + 256);
  text += "yamabico_q_table " + std::to_string(kPolicyVersion) + "\n";
  text += "vision_states " + std::to_string(vision_states) + "\n";
  text += "sonar_states " + std::to_string(sonar_states) + "\n";
  text += "actions " + std::to_string(q.actions()) + "\n";
  text += "map " + map_name + "\n";
  text += "config " + (config_yaml.empty() ? std::string("none") : contentHash(config_yaml)) + "\n";
  text += "summary " + (summary_json.empty() ? std::string("none") : contentHash(summary_json)) + "\n";
  text += "values\n";
  char buf[32];
  for (int s = 0; s < q.states(); ++s) {
    for (int a = 0; a < q.actions(); ++a) {
      std::snprintf(buf, sizeof(buf), a ? " %.17g" : "%.17g", q.q(s, a));
      text += buf;
    }
    text += "\n";
  }
  text += "end\n";
  writeFileAtomically(dir + "/q_table.txt", text);  // the commit point
  for (const std::string& name : listDir(dir)) {     // maps no table names any more
    if (name != map_name && name.rfind("som_", 0) == 0 && name.size() > 4 && name.substr(name.size() - 4) == ".map") {
      std::remove((dir + "/" + name).c_str());
    }
  }
}

Policy loadPolicy(const std::string& dir, const PolicyExpectation& expect) {
  const std::string qpath = dir + "/q_table.txt";
  std::string text;
  if (!readFile(qpath, text)) {
    throw PolicyError("no policy at '" + dir + "' (cannot read " + qpath + "); train one with ./yamabico train --out " + dir);
  }
  std::istringstream in(text);
  auto fail = [&](const std::string& what) -> PolicyError { return PolicyError(qpath + ": " + what); };
  std::string magic, key, map_name;
  int version = 0, vision = 0, sonar_states = 0, actions = 0;
  if (!(in >> magic >> version) || magic != "yamabico_q_table") throw fail("not a yamabico Q table");
  if (version != 1 && version != kPolicyVersion) {
    throw fail("version " + std::to_string(version) + " (this build reads 1 and " + std::to_string(kPolicyVersion) + ")");
  }
  if (!(in >> key >> vision) || key != "vision_states") throw fail("expected 'vision_states N'");
  if (!(in >> key >> sonar_states) || key != "sonar_states") throw fail("expected 'sonar_states N'");
  if (!(in >> key >> actions) || key != "actions") throw fail("expected 'actions N'");
  if (!(in >> key >> map_name) || key != "map") throw fail("expected 'map FILE'");
  std::string config_hash, summary_hash;  // version 2: the hashes of the config and summary saved with it
  if (version >= 2) {
    if (!(in >> key >> config_hash) || key != "config") throw fail("expected 'config HASH'");
    if (!(in >> key >> summary_hash) || key != "summary") throw fail("expected 'summary HASH'");
  }
  if (!(in >> key) || key != "values") throw fail("expected 'values'");
  if (vision < 1 || sonar_states < 129 || actions != kNumActions || vision > 1000 || sonar_states > 1000000) {
    throw fail("implausible dimensions " + std::to_string(vision) + " x " + std::to_string(sonar_states) + " x " + std::to_string(actions));
  }
  if (expect.vision_states > 0 && vision != expect.vision_states) {
    throw fail("learned with " + std::to_string(vision) + " vision states, this system has " + std::to_string(expect.vision_states));
  }
  if (expect.sonar_states > 0 && sonar_states != expect.sonar_states) {
    throw fail("learned with " + std::to_string(sonar_states) + " sonar states, this system has " + std::to_string(expect.sonar_states));
  }
  Policy p;
  p.q = QTable(vision * sonar_states, actions);
  for (int s = 0; s < p.q.states(); ++s) {
    for (int a = 0; a < actions; ++a) {
      std::string token;
      if (!(in >> token)) throw fail("truncated at value (" + std::to_string(s) + ", " + std::to_string(a) + ")");
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0') {
        throw fail("malformed value '" + token + "' at (" + std::to_string(s) + ", " + std::to_string(a) + ")");
      }
      if (!std::isfinite(v)) throw fail("non-finite value at (" + std::to_string(s) + ", " + std::to_string(a) + ")");
      p.q.set(s, a, v);
    }
  }
  if (!(in >> key) || key != "end") throw fail("truncated: no 'end' after the values (or too many values)");

  if (map_name.find('/') != std::string::npos) throw fail("map name must be a file in the policy directory");
  std::string map_text;
  const std::string mpath = dir + "/" + map_name;
  if (!readFile(mpath, map_text)) throw PolicyError("cannot read the policy's map " + mpath);
  if ("som_" + contentHash(map_text) + ".map" != map_name) throw PolicyError(mpath + ": content does not match its hash (corrupt)");
  sonar::SomExpectation se;
  p.map = sonar::somMapFromString(map_text, mpath, se);
  if (p.map.nodeCount() + 128 != sonar_states) {
    throw PolicyError(mpath + ": a " + std::to_string(p.map.nodeCount()) + "-node map does not give the table's " +
                      std::to_string(sonar_states) + " sonar states");
  }
  const std::string cpath = dir + "/config.yaml";
  const bool have_config = readFile(cpath, p.config_yaml);
  if (version >= 2) {
    if (config_hash == "none") {
      p.config_yaml.clear();  // saved without one: whatever config.yaml is there belongs to no table
    } else if (!have_config) {
      throw PolicyError("cannot read " + cpath + ", the configuration " + qpath + " was trained under");
    } else if (contentHash(p.config_yaml) != config_hash) {
      throw PolicyError(cpath + " is not the configuration " + qpath + " was saved with (its hash is " +
                        contentHash(p.config_yaml) + ", the table names " + config_hash +
                        "): a save into this directory was interrupted between the two files, or one was "
                        "edited; save the policy again or restore the pair");
    }
  }
  if (readFile(dir + "/summary.json", p.summary_json) && version >= 2 && contentHash(p.summary_json) != summary_hash) {
    p.summary_json.clear();  // another save's summary: not this table's
    p.summary_matches = false;
  }
  return p;
}

}  // namespace learning
}  // namespace yamabico_rl
