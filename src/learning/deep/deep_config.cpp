#include "yamabico_rl/learning/deep/deep_config.h"

#include <algorithm>
#include <cmath>

#include "yamabico_rl/learning/episode.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

std::vector<int> parseIntList(const std::string& text, const std::string& key, bool allow_empty) {
  std::vector<int> out;
  std::string item;
  auto flush = [&](bool last) {
    const auto b = item.find_first_not_of(" \t");
    const std::string t = b == std::string::npos ? "" : item.substr(b, item.find_last_not_of(" \t") - b + 1);
    item.clear();
    if (t.empty()) {
      if (last && out.empty()) return;  // the empty list
      throw ParamError("parameter '" + key + "' = '" + text + "' has an empty item");
    }
    size_t n = 0;
    long v = 0;
    try {
      v = std::stol(t, &n);
    } catch (const std::exception&) {
      n = 0;
    }
    if (n != t.size() || v < 1 || v > 1000000) {
      throw ParamError("parameter '" + key + "' = '" + text + "': '" + t + "' is not an integer in [1, 1000000]");
    }
    out.push_back(static_cast<int>(v));
  };
  for (char ch : text) {
    if (ch == ',') {
      flush(false);
    } else {
      item += ch;
    }
  }
  flush(true);
  if (out.empty() && !allow_empty) throw ParamError("parameter '" + key + "' must not be empty");
  return out;
}

std::vector<int> ObservationConfig::historyLags() const {
  std::vector<int> lags = parseIntList(history, "observation/history", true);
  std::vector<int> sorted = lags;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end() || sorted != lags) {
    throw ParamError("parameter 'observation/history' = '" + history + "' must be ascending without repeats");
  }
  return lags;
}

void ObservationConfig::check() const {
  historyLags();
  if (!sonar && !target && !image) {
    throw ParamError("parameters 'observation/sonar', 'observation/target' and 'observation/image' are all off: nothing to observe");
  }
}

std::vector<int> NetworkConfig::hiddenSizes() const { return parseIntList(hidden, "network/hidden", true); }

void NetworkConfig::check() const {
  const std::vector<int> h = hiddenSizes();
  if (dueling && h.empty()) throw ParamError("parameter 'network/dueling' needs at least one hidden layer");
}

unsigned DqnConfig::actionMask() const {
  LearnConfig l;
  l.reverse_actions = reverse_actions;
  return l.actionMask();
}

double DqnConfig::decisionGamma() const { return std::pow(gamma, action_repeat); }

void DqnConfig::check() const {
  if (exploration != "epsilon" && exploration != "boltzmann") {
    throw ParamError("parameter 'dqn/exploration' = '" + exploration + "' is neither 'epsilon' nor 'boltzmann'");
  }
  if (exploration == "epsilon" && (eps_start > 1.0 || eps_end > 1.0)) {
    throw ParamError("parameters 'dqn/eps_start' and 'dqn/eps_end' are probabilities with epsilon exploration (at most 1)");
  }
  if (replay_capacity < batch) throw ParamError("parameter 'dqn/replay_capacity' must be at least 'dqn/batch'");
}

void DeepConfig::check() {
  checkParams(*this);
  observation.check();
  network.check();
  dqn.check();
}

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
