#pragma once
/**
 * @file policy.h
 * @brief A learned policy on disk: a directory with
 *   - q_table.txt      the Q table (format below), naming the Kohonen map it was learned with;
 *   - som_<hash>.map   that map (sonar/som_file.h format), named by the hash of its content;
 *   - config.yaml      the configuration it was trained under (sections sim, tracker, quantizer, som, train);
 *   - summary.json     the training summary; learning_curve.csv and learning_curve.png.
 *
 * q_table.txt, version 2 (text, whitespace-separated):
 * @code
 *   yamabico_q_table 2
 *   vision_states 11
 *   sonar_states 224
 *   actions 9
 *   map som_0123456789abcdef.map
 *   config 0123456789abcdef      (contentHash of the config.yaml saved with it, or none)
 *   values
 *   <vision_states * sonar_states lines of 9 numbers, row s = v * sonar_states + sonar, %.17g>
 *   end
 * @endcode
 * Saving removes the temporaries of earlier killed saves, writes the map, the config (only when it
 * changed, keeping the committed table's own config as config.prev.yaml) and the summary, each atomically, then
 * q_table.txt, atomically: it is the commit point, and the last file savePolicy writes. A save killed
 * at any moment leaves the previous table loadable with its own map (content-addressed) and its own
 * config (the table names its hash; config.yaml or, when the kill came between the two, config.prev.yaml)
 * or the new one, never a mixture. A config.yaml that is neither is refused (it was edited or replaced:
 * it decides the actions and the simulator the table is read with). summary.json ends with the table's
 * hash ("q_table": contentHash of q_table.txt): a killed save can leave the next save's summary with
 * the previous table, and the loader then gives no summary (Policy::summary_stale). Version 1
 * tables (no hash) still load, with config.prev.yaml when a save over them was killed, else with
 * config.yaml. Loading checks the header, the
 * dimensions against the map, the map's and the config's hash, and that every value is finite;
 * anything else is refused with a message naming the file and what is wrong. The table depends only
 * on the values, the map and the config: the same seed writes the same bytes.
 */
#include <stdexcept>
#include <string>

#include "yamabico_rl/learning/q_table.h"
#include "yamabico_rl/sonar/kohonen_map.h"

namespace yamabico_rl {
namespace learning {

constexpr int kPolicyVersion = 2;

/** @brief A policy directory that cannot be used (missing, corrupt, mismatched). */
class PolicyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Policy {
  QTable q{1, 1};
  sonar::KohonenMap map{1, 1, sonar::Topology::kRectangular, 7, 1.0};
  std::string config_yaml;   //!< the text of config.yaml ("" when absent)
  std::string summary_json;  //!< the text of summary.json ("" when absent or stale)
  /** @brief summary.json names another table (a save killed between its summary and its table):
   * summary_json is left empty rather than describe a table it does not belong to. */
  bool summary_stale = false;
};

constexpr const char* kConfigFile = "config.yaml";
/** @brief The committed table's config, kept while a save that changes config.yaml has not committed its table. */
constexpr const char* kPreviousConfigFile = "config.prev.yaml";

/** @brief What a loader requires; 0 accepts anything. */
struct PolicyExpectation {
  int vision_states = 0;
  int sonar_states = 0;
};

/** @brief 64-bit FNV-1a of a string, as 16 hex digits (names the map file). */
std::string contentHash(const std::string& bytes);

/** @brief Removes what killed saves left in @p dir: "<file>.tmp.XXXXXX" for the policy's own files.
 * One process saves into a policy directory at a time (savePolicy calls it first). */
void removeStaleTemporaries(const std::string& dir);

/** @brief The key under which summary.json names its table's hash (contentHash of q_table.txt). */
constexpr const char* kSummaryTableKey = "q_table";

/** @brief @p summary_json (a JSON object) with a last field "q_table": "<table_hash>"; throws
 * PolicyError for anything else or for a summary that already names a table. */
std::string withTableHash(const std::string& summary_json, const std::string& table_hash);

/** @brief The table hash a summary names, "" when it names none (a summary older than the field). */
std::string summaryTableHash(const std::string& summary_json);

/** @brief Writes a policy directory (created when missing). summary.json (when @p summary_json is not
 * empty) gains the table's hash, written before the table: the table is the commit point. */
void savePolicy(const std::string& dir, const QTable& q, const sonar::KohonenMap& map, int vision_states,
                const std::string& config_yaml, const std::string& summary_json);

/** @brief Loads and checks a policy directory; throws PolicyError. */
Policy loadPolicy(const std::string& dir, const PolicyExpectation& expect = {});

}  // namespace learning
}  // namespace yamabico_rl
