#include "yamabico_rl/sonar/som_config.h"

#include <cmath>

namespace yamabico_rl {
namespace sonar {

const char* topologyName(Topology t) { return t == Topology::kHexagonal ? "hexagonal" : "rectangular"; }

Topology parseTopology(const std::string& name) {
  if (name == "rectangular" || name == "rect") return Topology::kRectangular;
  if (name == "hexagonal" || name == "hex") return Topology::kHexagonal;
  throw ParamError("topology '" + name + "' is not one of 'rectangular', 'hexagonal'");
}

const char* decayName(Decay d) {
  switch (d) {
    case Decay::kLinear:
      return "linear";
    case Decay::kAsymptotic:
      return "asymptotic";
    default:
      return "exponential";
  }
}

Decay parseDecay(const std::string& name) {
  if (name == "exponential") return Decay::kExponential;
  if (name == "linear") return Decay::kLinear;
  if (name == "asymptotic") return Decay::kAsymptotic;
  throw ParamError("decay '" + name + "' is not one of 'exponential', 'linear', 'asymptotic'");
}

double scheduleValue(Decay decay, double start, double end, std::uint64_t t, std::uint64_t total) {
  if (total == 0) return start;
  const double f = static_cast<double>(t) / static_cast<double>(total);
  switch (decay) {
    case Decay::kLinear:
      return start + (end - start) * f;
    case Decay::kAsymptotic:
      // MiniSom: v / (1 + t / (T / 2)).
      return start / (1.0 + static_cast<double>(t) / (static_cast<double>(total) / 2.0));
    default:
      return start * std::pow(end / start, f);
  }
}

const char* initName(Init i) {
  switch (i) {
    case Init::kSamples:
      return "samples";
    case Init::kRandom:
      return "random";
    default:
      return "linear";
  }
}

Init parseInit(const std::string& name) {
  if (name == "linear") return Init::kLinear;
  if (name == "samples") return Init::kSamples;
  if (name == "random") return Init::kRandom;
  throw ParamError("init '" + name + "' is not one of 'linear', 'samples', 'random'");
}

void GridConfig::check() {
  checkParams(*this);
  try {
    parseTopology(topology);
  } catch (const ParamError& e) {
    throw ParamError(std::string("parameter 'grid/topology': ") + e.what());
  }
}

void SomTrainConfig::check() {
  checkParams(*this);
  auto named = [](const char* key, auto parse, const std::string& value) {
    try {
      parse(value);
    } catch (const ParamError& e) {
      throw ParamError(std::string("parameter '") + key + "': " + e.what());
    }
  };
  named("train/init", parseInit, init);
  named("train/learning_rate_decay", parseDecay, learning_rate_decay);
  named("train/radius_decay", parseDecay, radius_decay);
}

}  // namespace sonar
}  // namespace yamabico_rl
