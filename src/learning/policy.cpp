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

/** True for a temporary file that a write killed in a policy directory leaves: "<file>.tmp.XXXXXX" of
 * one of its own files (writeFileAtomically), or yamabico_plot's "learning_curve.png.tmp.png". */
bool isPolicyTemporary(const std::string& name) {
  if (name == "learning_curve.png.tmp.png") return true;
  const auto at = name.find(".tmp.");
  if (at == std::string::npos || name.size() != at + 5 + 6) return false;
  const std::string base = name.substr(0, at);
  static const char* const kOwn[] = {"q_table.txt", kConfigFile, kPreviousConfigFile, "summary.json",
                                     "learning_curve.csv"};
  for (const char* own : kOwn) {
    if (base == own) return true;
  }
  return base.rfind("som_", 0) == 0 && base.size() > 8 && base.substr(base.size() - 4) == ".map";
}

/** q_table.txt's header, up to and including "values". */
struct TableHeader {
  int version = 0, vision = 0, sonar_states = 0, actions = 0;
  std::string map_name;
  std::string config_hash;  //!< version 2: the hash of the config saved with it
};

/** Reads the header from @p in; throws PolicyError("<qpath>: what is wrong"). */
TableHeader readTableHeader(std::istream& in, const std::string& qpath) {
  auto fail = [&](const std::string& what) -> PolicyError { return PolicyError(qpath + ": " + what); };
  TableHeader h;
  std::string magic, key;
  if (!(in >> magic >> h.version) || magic != "yamabico_q_table") throw fail("not a yamabico Q table");
  if (h.version != 1 && h.version != kPolicyVersion) {
    throw fail("version " + std::to_string(h.version) + " (this build reads 1 and " + std::to_string(kPolicyVersion) + ")");
  }
  if (!(in >> key >> h.vision) || key != "vision_states") throw fail("expected 'vision_states N'");
  if (!(in >> key >> h.sonar_states) || key != "sonar_states") throw fail("expected 'sonar_states N'");
  if (!(in >> key >> h.actions) || key != "actions") throw fail("expected 'actions N'");
  if (!(in >> key >> h.map_name) || key != "map") throw fail("expected 'map FILE'");
  if (h.version >= 2 && (!(in >> key >> h.config_hash) || key != "config")) throw fail("expected 'config HASH'");
  if (!(in >> key) || key != "values") throw fail("expected 'values'");
  return h;
}

/** The config the table of @p dir was saved with (see policy.h): version 2 names its hash, found in
 * config.yaml or in config.prev.yaml; version 1 takes config.prev.yaml when there, else config.yaml.
 * False, with the reason in @p why, when a version-2 table's config is in neither. */
bool findTableConfig(const std::string& dir, int version, const std::string& config_hash, std::string& out,
                     std::string& why) {
  const std::string cpath = dir + "/" + kConfigFile, ppath = dir + "/" + kPreviousConfigFile;
  out.clear();
  std::string current, previous;
  const bool have_current = readFile(cpath, current), have_previous = readFile(ppath, previous);
  if (version < 2) {
    out = have_previous ? previous : current;
    return true;
  }
  if (config_hash == "none") return true;  // saved without one: a config.yaml there belongs to no table
  if (have_current && contentHash(current) == config_hash) {
    out = current;
  } else if (have_previous && contentHash(previous) == config_hash) {
    out = previous;  // a save that changed the config was killed before its table
  } else if (!have_current) {
    why = "cannot read " + cpath + ", the configuration " + dir + "/q_table.txt was trained under";
    return false;
  } else {
    why = cpath + " is not the configuration " + dir + "/q_table.txt was saved with (its hash is " +
          contentHash(current) + ", the table names " + config_hash +
          "): it was edited or replaced; restore it, or save the policy again";
    return false;
  }
  return true;
}

/** The config the committed table of @p dir was saved with; false when there is no readable table. */
bool committedConfig(const std::string& dir, std::string& out) {
  std::string text, why;
  if (!readFile(dir + "/q_table.txt", text)) return false;
  std::istringstream in(text);
  TableHeader h;
  try {
    h = readTableHeader(in, dir + "/q_table.txt");
  } catch (const PolicyError&) {
    return false;  // no readable table: nothing to keep
  }
  return findTableConfig(dir, h.version, h.config_hash, out, why);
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

std::string withTableHash(const std::string& summary_json, const std::string& table_hash) {
  const size_t open = summary_json.find_first_not_of(" \t\r\n");
  const size_t close = summary_json.find_last_not_of(" \t\r\n");
  if (open == std::string::npos || summary_json[open] != '{' || summary_json[close] != '}') {
    throw PolicyError("the training summary is not a JSON object");
  }
  if (!summaryTableHash(summary_json).empty()) throw PolicyError("the training summary already names a table");
  const std::string field = std::string("\"") + kSummaryTableKey + "\": \"" + table_hash + "\"";
  const size_t last = summary_json.find_last_not_of(" \t\r\n", close - 1);  // the last value's end, or the '{'
  if (last == open) return summary_json.substr(0, close) + field + summary_json.substr(close);
  return summary_json.substr(0, last + 1) + ",\n  " + field + summary_json.substr(last + 1);
}

std::string summaryTableHash(const std::string& summary_json) {
  const std::string key = std::string("\"") + kSummaryTableKey + "\": \"";
  const size_t at = summary_json.find(key);
  if (at == std::string::npos) return "";
  const size_t start = at + key.size(), end = summary_json.find('"', start);
  return end == std::string::npos ? std::string() : summary_json.substr(start, end - start);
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
  std::string text;
  text.reserve(static_cast<size_t>(q.states()) * 9 * 12 + 256);
  text += "yamabico_q_table " + std::to_string(kPolicyVersion) + "\n";
  text += "vision_states " + std::to_string(vision_states) + "\n";
  text += "sonar_states " + std::to_string(sonar_states) + "\n";
  text += "actions " + std::to_string(q.actions()) + "\n";
  text += "map " + map_name + "\n";
  text += "config " + (config_yaml.empty() ? std::string("none") : contentHash(config_yaml)) + "\n";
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
  // The summary names the table it belongs to: a save killed between the two leaves a summary that
  // loadPolicy recognises as another table's. Built before anything is written, so a summary that is
  // not a JSON object changes nothing.
  const std::string summary = summary_json.empty() ? std::string() : withTableHash(summary_json, contentHash(text));

  removeStaleTemporaries(dir);
  writeFileAtomically(dir + "/" + map_name, map_text);
  // config.yaml has a fixed name, so a new one cannot appear together with the table. While the config
  // changes, the committed table's own config is kept as config.prev.yaml until the new table is
  // committed: a save killed in between leaves the previous table with its config there (the table
  // names its hash). An unchanged config (the policy node's periodic saves) is not written again.
  std::string current_config, committed;
  if (!config_yaml.empty() && !(readFile(dir + "/" + kConfigFile, current_config) && current_config == config_yaml)) {
    std::string previous;
    if (committedConfig(dir, committed) && !committed.empty() && committed != config_yaml &&
        !(readFile(dir + "/" + kPreviousConfigFile, previous) && previous == committed)) {
      writeFileAtomically(dir + "/" + kPreviousConfigFile, committed);
    }
    writeFileAtomically(dir + "/" + kConfigFile, config_yaml);
  }
  if (!summary.empty()) writeFileAtomically(dir + "/summary.json", summary);
  writeFileAtomically(dir + "/q_table.txt", text);  // the commit point
  std::remove((dir + "/" + kPreviousConfigFile).c_str());  // the table names the new config now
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
  const TableHeader h = readTableHeader(in, qpath);
  const int version = h.version, vision = h.vision, sonar_states = h.sonar_states, actions = h.actions;
  const std::string& map_name = h.map_name;
  const std::string& config_hash = h.config_hash;
  std::string key;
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
  std::string why;
  if (!findTableConfig(dir, version, config_hash, p.config_yaml, why)) throw PolicyError(why);
  if (readFile(dir + "/summary.json", p.summary_json)) {
    const std::string named = summaryTableHash(p.summary_json);
    if (!named.empty() && named != contentHash(text)) {
      p.summary_json.clear();
      p.summary_stale = true;
    }
  }
  return p;
}

}  // namespace learning
}  // namespace yamabico_rl
