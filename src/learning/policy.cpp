#include "yamabico_rl/learning/policy.h"

#include <dirent.h>

#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>

#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/learning/deep/deep_policy.h"
#include "yamabico_rl/learning/table_policy.h"
#include "yamabico_rl/sonar/som_file.h"

namespace yamabico_rl {
namespace learning {
namespace {

std::vector<std::string> listDir(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) names.push_back(e->d_name);
    closedir(d);
  }
  return names;
}

struct Registry {
  std::mutex mutex;
  std::vector<PolicyKind> kinds{tablePolicyKind(), deep::deepPolicyKind()};
};

Registry& registry() {
  static Registry r;
  return r;
}

std::vector<PolicyKind> kinds() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.kinds;
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/** A content-addressed file of some kind's payload ("som_<hash>.map", a kind's "<prefix><hash><suffix>"). */
bool isPayload(const std::string& name) {
  if (name.rfind("som_", 0) == 0 && name.size() > 8 && endsWith(name, ".map")) return true;
  for (const PolicyKind& k : kinds()) {
    for (const auto& pattern : k.payload_patterns) {
      if (name.size() > pattern.first.size() + pattern.second.size() && name.rfind(pattern.first, 0) == 0 &&
          endsWith(name, pattern.second)) {
        return true;
      }
    }
  }
  return false;
}

/** True for a temporary file that a write killed in a policy directory leaves: "<file>.tmp.XXXXXX" of
 * one of its own files (writeFileAtomically), or yamabico_plot's "learning_curve.png.tmp.png". */
bool isPolicyTemporary(const std::string& name) {
  if (name == "learning_curve.png.tmp.png") return true;
  const auto at = name.find(".tmp.");
  if (at == std::string::npos || name.size() != at + 5 + 6) return false;
  const std::string base = name.substr(0, at);
  static const char* const kOwn[] = {kConfigFile, kPreviousConfigFile, "summary.json", "learning_curve.csv"};
  for (const char* own : kOwn) {
    if (base == own) return true;
  }
  for (const PolicyKind& k : kinds()) {
    if (base == k.commit_file) return true;
  }
  return isPayload(base);
}

}  // namespace

void registerPolicyKind(const PolicyKind& kind) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (PolicyKind& k : r.kinds) {
    if (k.name == kind.name) {
      k = kind;
      return;
    }
  }
  r.kinds.push_back(kind);
}

std::vector<std::string> policyKinds() {
  std::vector<std::string> names;
  for (const PolicyKind& k : kinds()) names.push_back(k.name);
  return names;
}

std::string policyKindOf(const std::string& dir) {
  std::string found, files;
  for (const PolicyKind& k : kinds()) {
    std::ifstream f(dir + "/" + k.commit_file);
    if (!f) continue;
    if (!found.empty()) {
      throw PolicyError("'" + dir + "' holds policies of two kinds (" + files + " and " + k.commit_file +
                        "): keep one kind per policy directory");
    }
    found = k.name;
    files = k.commit_file;
  }
  return found;
}

LoadedPolicy loadPolicy(const std::string& dir, const PolicyExpectation& expect) {
  const std::string kind = policyKindOf(dir);
  if (kind.empty()) {
    std::string names;
    for (const PolicyKind& k : kinds()) names += (names.empty() ? "" : " or ") + k.commit_file;
    throw PolicyError("no policy at '" + dir + "' (no " + names + " there); train one with ./yamabico train --out " + dir);
  }
  for (const PolicyKind& k : kinds()) {
    if (k.name == kind) {
      LoadedPolicy p = k.load(dir, expect);
      p.dir = dir;
      return p;
    }
  }
  throw PolicyError("no loader for the policy kind '" + kind + "'");
}

std::string policyMapFile(const std::string& dir) {
  const std::string kind = policyKindOf(dir);
  if (kind.empty()) throw PolicyError("no policy at '" + dir + "'; train one with ./yamabico train --out " + dir);
  std::string commit_file;
  for (const PolicyKind& k : kinds()) {
    if (k.name == kind) commit_file = k.commit_file;
  }
  std::string text;
  if (!readWholeFile(dir + "/" + commit_file, text)) throw PolicyError("cannot read " + dir + "/" + commit_file);
  std::istringstream in(text);
  std::string line;
  for (int n = 0; n < 32 && std::getline(in, line); ++n) {
    if (line.rfind("map ", 0) != 0) continue;
    const size_t end = line.find_first_of(" \t\r", 4);
    const std::string name = line.substr(4, end == std::string::npos ? std::string::npos : end - 4);
    if (name.empty() || name.find('/') != std::string::npos) break;
    return dir + "/" + name;
  }
  throw PolicyError(dir + "/" + commit_file + ": no 'map FILE' line in its header");
}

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

std::string mapFileName(const std::string& map_text) { return "som_" + contentHash(map_text) + ".map"; }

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

bool readWholeFile(const std::string& path, std::string& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream ss;
  ss << f.rdbuf();
  out = ss.str();
  return true;
}

void writePolicyDirectory(const std::string& dir, const std::string& commit_name, const std::string& commit_text,
                          const std::map<std::string, std::string>& payloads, const std::string& config_yaml,
                          const std::string& summary_json,
                          const std::function<bool(const std::string& dir, std::string& config)>& committed_config) {
  try {
    makeDirectories(dir);
  } catch (const std::runtime_error& e) {
    throw PolicyError(std::string("cannot create the policy directory: ") + e.what());
  }
  // The summary names the commit file it belongs to: a save killed between the two leaves a summary that
  // the loader recognises as another's. Built before anything is written, so a summary that is not a JSON
  // object changes nothing.
  const std::string summary = summary_json.empty() ? std::string() : withTableHash(summary_json, contentHash(commit_text));

  removeStaleTemporaries(dir);
  for (const auto& kv : payloads) writeFileAtomically(dir + "/" + kv.first, kv.second);
  // config.yaml has a fixed name, so a new one cannot appear together with the commit file. While the config
  // changes, the committed policy's own config is kept as config.prev.yaml until the new commit: a save
  // killed in between leaves the previous policy with its config there (the commit file names its hash). An
  // unchanged config (the policy node's periodic saves) is not written again.
  std::string current_config, committed;
  if (!config_yaml.empty() && !(readWholeFile(dir + "/" + kConfigFile, current_config) && current_config == config_yaml)) {
    std::string previous;
    if (committed_config && committed_config(dir, committed) && !committed.empty() && committed != config_yaml &&
        !(readWholeFile(dir + "/" + kPreviousConfigFile, previous) && previous == committed)) {
      writeFileAtomically(dir + "/" + kPreviousConfigFile, committed);
    }
    writeFileAtomically(dir + "/" + kConfigFile, config_yaml);
  }
  if (!summary.empty()) writeFileAtomically(dir + "/summary.json", summary);
  writeFileAtomically(dir + "/" + commit_name, commit_text);  // the commit point
  std::remove((dir + "/" + kPreviousConfigFile).c_str());    // the commit file names the new config now
  for (const std::string& name : listDir(dir)) {               // payloads no commit file names any more
    if (isPayload(name) && !payloads.count(name)) std::remove((dir + "/" + name).c_str());
  }
}

bool findRecordedConfig(const std::string& dir, const std::string& commit_name, int version,
                        const std::string& config_hash, std::string& out, std::string& why) {
  const std::string cpath = dir + "/" + kConfigFile, ppath = dir + "/" + kPreviousConfigFile;
  out.clear();
  std::string current, previous;
  const bool have_current = readWholeFile(cpath, current), have_previous = readWholeFile(ppath, previous);
  if (version < 2) {
    out = have_previous ? previous : current;
    return true;
  }
  if (config_hash == "none") return true;  // saved without one: a config.yaml there belongs to no policy
  if (have_current && contentHash(current) == config_hash) {
    out = current;
  } else if (have_previous && contentHash(previous) == config_hash) {
    out = previous;  // a save that changed the config was killed before its commit
  } else if (!have_current) {
    why = "cannot read " + cpath + ", the configuration " + dir + "/" + commit_name + " was trained under";
    return false;
  } else {
    why = cpath + " is not the configuration " + dir + "/" + commit_name + " was saved with (its hash is " +
          contentHash(current) + ", the " + (commit_name == kTableFile ? std::string("table") : commit_name) +
          " names " + config_hash + "): it was edited or replaced; restore it, or save the policy again";
    return false;
  }
  return true;
}

sonar::KohonenMap readPolicyMap(const std::string& dir, const std::string& map_name) {
  if (map_name.find('/') != std::string::npos) {
    throw PolicyError(dir + ": the map name must be a file in the policy directory");
  }
  std::string map_text;
  const std::string mpath = dir + "/" + map_name;
  if (!readWholeFile(mpath, map_text)) throw PolicyError("cannot read the policy's map " + mpath);
  if (mapFileName(map_text) != map_name) throw PolicyError(mpath + ": content does not match its hash (corrupt)");
  sonar::SomExpectation se;
  return sonar::somMapFromString(map_text, mpath, se);
}

void readPolicySummary(const std::string& dir, const std::string& commit_text, LoadedPolicy& loaded) {
  loaded.summary_json.clear();
  loaded.summary_stale = false;
  if (readWholeFile(dir + "/summary.json", loaded.summary_json)) {
    const std::string named = summaryTableHash(loaded.summary_json);
    if (!named.empty() && named != contentHash(commit_text)) {
      loaded.summary_json.clear();
      loaded.summary_stale = true;
    }
  }
}

}  // namespace learning
}  // namespace yamabico_rl
