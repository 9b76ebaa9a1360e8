#pragma once
// Small shared helpers of the command-line tools behind ./yamabico: argument parsing, the default
// config files, and the one-JSON-line-on-stdout convention.
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "yamabico_rl/common/config_profile.h"
#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/sim/sim_config.h"

namespace yamabico_rl {
namespace cli {

/** @brief A usage error: the tool prints it with its usage text and exits with status 2. */
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/** @brief `--key value` options, `--flag` switches and positional arguments. */
class Args {
 public:
  /** @param with_value options that take a value; @param flags switches without one. */
  Args(int argc, char** argv, const std::set<std::string>& with_value, const std::set<std::string>& flags = {}) {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a.rfind("--", 0) == 0) {
        const std::string key = a.substr(2);
        if (flags.count(key)) {
          values_[key] = "1";
        } else if (with_value.count(key)) {
          if (i + 1 >= argc) throw UsageError("option --" + key + " needs a value");
          values_[key] = argv[++i];
          all_[key].push_back(values_[key]);
        } else {
          throw UsageError("unknown option " + a);
        }
      } else {
        positional_.push_back(a);
      }
    }
  }
  bool has(const std::string& k) const { return values_.count(k) > 0; }
  /** @brief Every value of an option given more than once, in order (str() is the last one). */
  std::vector<std::string> all(const std::string& k) const {
    auto it = all_.find(k);
    return it == all_.end() ? std::vector<std::string>() : it->second;
  }
  std::string str(const std::string& k, const std::string& fallback = "") const {
    auto it = values_.find(k);
    return it == values_.end() ? fallback : it->second;
  }
  long long integer(const std::string& k, long long fallback) const {
    if (!has(k)) return fallback;
    try {
      size_t n = 0;
      const long long v = std::stoll(str(k), &n);
      if (n != str(k).size()) throw std::invalid_argument(k);
      return v;
    } catch (const std::exception&) {
      throw UsageError("option --" + k + " expects an integer, got '" + str(k) + "'");
    }
  }
  double number(const std::string& k, double fallback) const {
    if (!has(k)) return fallback;
    try {
      size_t n = 0;
      const double v = std::stod(str(k), &n);
      if (n != str(k).size()) throw std::invalid_argument(k);
      return v;
    } catch (const std::exception&) {
      throw UsageError("option --" + k + " expects a number, got '" + str(k) + "'");
    }
  }
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> all_;
  std::vector<std::string> positional_;
};

/** @brief The package's share directory (installed next to the tools, else the source tree). */
inline std::string shareDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0) {
    std::string exe(buf, static_cast<size_t>(n));
    const std::string dir = exe.substr(0, exe.rfind('/'));  // <prefix>/lib/yamabico_rl
    const std::string share = dir + "/../../share/yamabico_rl";
    if (access((share + "/config/sim.yaml").c_str(), R_OK) == 0) return share;
  }
  return YAMABICO_SOURCE_DIR;
}

/** @brief A config file of the package: `name` under share/yamabico_rl/config. */
inline std::string configPath(const std::string& name) { return shareDir() + "/config/" + name; }

/** The usage lines of the two options configSet() reads (a literal, to be joined to a tool's usage text). */
#define YAMABICO_CONFIG_SET_USAGE                                                          \
  "  --config-dir DIR  the config directory (default: the package's config/)\n"            \
  "  --profile P[,Q]   lay the profile(s) DIR/profiles/P/ over its files (docs/PAPER.md;\n" \
  "                    config/profiles/: paper, onestep)\n"

/**
 * @brief The configuration of --config-dir DIR (default: the package's config/) with the profiles of
 * --profile P[,Q...] laid over it (common/config_profile.h).
 */
inline ConfigSet configSet(const Args& args) {
  return ConfigSet(args.str("config-dir", shareDir() + "/config"), args.str("profile"));
}

/**
 * @brief The simulator config: --config FILE (default: sim.yaml of the config directory) and the profiles'
 * sim.yaml over it, checked.
 */
inline sim::SimConfig loadSimConfig(const Args& args) {
  sim::SimConfig c;
  configSet(args).load("sim.yaml", c, false, args.str("config"));
  c.check();
  return c;
}

/**
 * @brief Runs a tool's body with the project's error convention: a usage error prints the usage and
 * exits 2, any other error prints "error: ..." and exits 1.
 */
template <class Body>
int run(const char* usage, Body body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << "error: " << e.what() << "\n" << usage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace cli
}  // namespace yamabico_rl
