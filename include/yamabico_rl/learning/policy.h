#pragma once
/**
 * @file policy.h
 * @brief A learned policy on disk: a directory with
 *   - q_table.txt      the Q table (format below), naming the Kohonen map it was learned with;
 *   - som_<hash>.map   that map (sonar/som_file.h format), named by the hash of its content;
 *   - config.yaml      the configuration it was trained under (sections sim, tracker, quantizer, som, train);
 *   - summary.json     the training summary; learning_curve.csv and learning_curve.png.
 *
 * q_table.txt, version 1 (text, one value per field, '#' lines are comments):
 * @code
 *   yamabico_q_table 1
 *   vision_states 11
 *   sonar_states 224
 *   actions 9
 *   map som_0123456789abcdef.map
 *   values
 *   <vision_states * sonar_states lines of 9 numbers, row s = v * sonar_states + sonar, %.17g>
 *   end
 * @endcode
 * Saving writes the map, the config and the summary first, each atomically, and q_table.txt last,
 * atomically: it is the commit point. A save killed at any moment leaves the previous policy loadable
 * (its q_table.txt still names its own map) or the new one, never a mixture. Loading checks the
 * header, the dimensions against the map, the map's hash, and that every value is finite; anything
 * else is refused with a message naming the file and what is wrong.
 */
#include <stdexcept>
#include <string>

#include "yamabico_rl/learning/q_table.h"
#include "yamabico_rl/sonar/kohonen_map.h"

namespace yamabico_rl {
namespace learning {

constexpr int kPolicyVersion = 1;

/** @brief A policy directory that cannot be used (missing, corrupt, mismatched). */
class PolicyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Policy {
  QTable q{1, 1};
  sonar::KohonenMap map{1, 1, sonar::Topology::kRectangular, 7, 1.0};
  std::string config_yaml;   //!< the text of config.yaml ("" when absent)
  std::string summary_json;  //!< the text of summary.json ("" when absent)
};

/** @brief What a loader requires; 0 accepts anything. */
struct PolicyExpectation {
  int vision_states = 0;
  int sonar_states = 0;
};

/** @brief 64-bit FNV-1a of a string, as 16 hex digits (names the map file). */
std::string contentHash(const std::string& bytes);

/** @brief Writes a policy directory (created when missing). */
void savePolicy(const std::string& dir, const QTable& q, const sonar::KohonenMap& map, int vision_states,
                const std::string& config_yaml, const std::string& summary_json);

/** @brief Loads and checks a policy directory; throws PolicyError. */
Policy loadPolicy(const std::string& dir, const PolicyExpectation& expect = {});

}  // namespace learning
}  // namespace yamabico_rl
