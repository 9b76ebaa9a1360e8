#pragma once
/**
 * @file policy.h
 * @brief What decides and what learns: the policy interface that the decision loop (runEpisode, the
 * trainer, evaluate), the q_policy node (through learning::OnlineAgent) and the tools speak to, and the
 * policy directory on disk, whose commit file names the policy's kind.
 *
 * A policy is a model (the paper's Q table, or a network) that
 *  - hands out controllers (Controller, episode.h): the object that picks the actions of one episode, greedy
 *    or exploring; several controllers may act at once, from several threads, on a policy that is not
 *    learning at that moment (the trainer's batches);
 *  - learns from the decisions the loop completes (learn(), endEpisode()), and can take the last one back
 *    (retractLast(): the node's late episode events);
 *  - tells its action values for monitoring, saves itself into a policy directory.
 *
 * A policy directory holds
 *   - the kind's commit file (q_table.txt for "table"), a small text file whose first word names the kind and
 *     which names every other file of the policy by content: written last, atomically, it is the commit point;
 *   - som_<hash>.map, the Kohonen map of the perception the policy was made with (every kind has one: the
 *     quantizer runs it);
 *   - config.yaml, the configuration it was trained under (trainSetupToYaml), named by the commit file's hash
 *     (config.prev.yaml while a save that changes it has not committed);
 *   - summary.json (naming the commit file's hash), learning_curve.csv and learning_curve.png.
 * loadPolicy() finds the kind from the commit file present and hands the directory to that kind's loader
 * (registerPolicyKind()); writePolicyDirectory() and readPolicyRecord() are the layer every kind shares.
 */
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "yamabico_rl/learning/episode.h"
#include "yamabico_rl/sonar/kohonen_map.h"

namespace yamabico_rl {
namespace learning {

/** @brief A policy directory that cannot be used (missing, corrupt, mismatched). */
class PolicyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/** @brief How a controller acts. */
struct ActingMode {
  bool explore = false;      //!< the policy's own exploration for learning (the Boltzmann schedule of the table)
  double temperature = 0.0;  //!< !explore: 0 greedy (ties at random), > 0 Boltzmann sampling at this temperature
  long long episode = 0;     //!< index of the episode (schedules that decay per episode)
};

/** @brief The interface of a learned policy (see the file comment). */
class Policy {
 public:
  virtual ~Policy() = default;
  /** @brief The kind a policy directory names: "table", "deep". */
  virtual std::string kind() const = 0;
  /**
   * @brief The learning rule, the decision structure's options that concern the policy (the action mask,
   * timeouts) and the exploration it learns with: the recorded training configuration, or the node's.
   */
  virtual void configure(const LearnConfig& learn) = 0;
  /** @brief Throws std::invalid_argument when the policy was not made for @p space. */
  virtual void checkFits(const StateSpace& space) const = 0;
  /** @brief A controller for one episode; it reads the policy, which must outlive it. */
  virtual std::unique_ptr<Controller> controller(const ActingMode& mode) const = 0;
  /** @brief Whether learn() and endEpisode() learn (false: the kind is trained offline; the node refuses learn mode). */
  virtual bool learnsOnline() const { return true; }
  /** @brief One completed decision, in the order of the episode (online learning). */
  virtual void learn(const Transition& tr) = 0;
  /** @brief The end of an episode: every transition of it, in order, after its last learn(). */
  virtual void endEpisode(const std::vector<Transition>& episode) = 0;
  /**
   * @brief Takes back the last learn() (a decision that turned out to end the episode): the policy is as
   * before it. Only the last one, and only before endEpisode().
   */
  virtual void retractLast() = 0;
  /** @brief The value of each action in the observed state, for monitoring (values[kNumActions]). */
  virtual void actionValues(const Observation& obs, double* values) const = 0;
  /** @brief Bit a set: action a may be chosen. */
  virtual unsigned actionMask() const = 0;
  /** @brief The map of the perception the policy was made with (the quantizer must run it). */
  virtual const sonar::KohonenMap& map() const = 0;
  /**
   * @brief Saves into the policy directory @p dir (created when missing), atomically and commit file last
   * (writePolicyDirectory()); @p summary_json, when not empty, is a JSON object.
   */
  virtual void save(const std::string& dir, const std::string& config_yaml, const std::string& summary_json) const = 0;
  /** @brief A short JSON description (dimensions, layout) for `./yamabico policy info`. */
  virtual std::string describe() const = 0;
};

/** @brief What a loader requires; 0 accepts anything. */
struct PolicyExpectation {
  int vision_states = 0;
  int sonar_states = 0;
};

/** @brief A policy read from its directory with what was recorded beside it. */
struct LoadedPolicy {
  std::unique_ptr<Policy> policy;
  std::string dir;
  std::string config_yaml;   //!< the config it was saved with ("" when none)
  std::string summary_json;  //!< summary.json ("" when absent or stale)
  /** @brief summary.json names another commit file (a save killed between the two): left empty. */
  bool summary_stale = false;
};

/** @brief A kind of policy: the name, its commit file in a policy directory, its loader. */
struct PolicyKind {
  std::string name;
  std::string commit_file;
  std::function<LoadedPolicy(const std::string& dir, const PolicyExpectation& expect)> load;
  /** @brief (prefix, suffix) of the kind's content-addressed files beside the map ("model_", ".pt"). */
  std::vector<std::pair<std::string, std::string>> payload_patterns;
};

/** @brief Makes a kind known to loadPolicy(); the table and deep kinds are always known. */
void registerPolicyKind(const PolicyKind& kind);
/** @brief The names of the kinds known to this program. */
std::vector<std::string> policyKinds();
/** @brief The kind of the policy in @p dir ("" when there is none); throws PolicyError when it is ambiguous. */
std::string policyKindOf(const std::string& dir);

/** @brief Loads and checks the policy in @p dir, of whichever kind it names; throws PolicyError. */
LoadedPolicy loadPolicy(const std::string& dir, const PolicyExpectation& expect = {});

/**
 * @brief The path of the map file the policy in @p dir names (every kind's commit file has a line
 * "map som_<hash>.map"), without loading the policy: what a sonar quantizer must run. Throws PolicyError.
 */
std::string policyMapFile(const std::string& dir);

// --- the policy directory layer every kind shares --------------------------------------------------------

constexpr const char* kConfigFile = "config.yaml";
/** @brief The committed policy's config, kept while a save that changes config.yaml has not committed. */
constexpr const char* kPreviousConfigFile = "config.prev.yaml";
/** @brief The key under which summary.json names its commit file's hash. */
constexpr const char* kSummaryTableKey = "q_table";

/** @brief 64-bit FNV-1a of a string, as 16 hex digits (names content-addressed files). */
std::string contentHash(const std::string& bytes);

/** @brief The name of the file a map is saved under: som_<contentHash of its text>.map. */
std::string mapFileName(const std::string& map_text);

/** @brief Removes what killed saves left in @p dir ("<file>.tmp.XXXXXX" of the policy's own files). */
void removeStaleTemporaries(const std::string& dir);

/** @brief @p summary_json (a JSON object) with a last field "q_table": "<hash>"; throws PolicyError otherwise. */
std::string withTableHash(const std::string& summary_json, const std::string& table_hash);

/** @brief The commit-file hash a summary names, "" when it names none. */
std::string summaryTableHash(const std::string& summary_json);

/**
 * @brief Writes a policy directory: the content-addressed @p payloads (name -> bytes, e.g. the map) first,
 * the config (only when it changed, keeping the committed policy's own as config.prev.yaml until the new
 * commit), the summary (with the commit file's hash), and last the commit file @p commit_name with
 * @p commit_text, all atomically; then the content-addressed files that are not among @p payloads are removed.
 * A save killed at any moment leaves the previous policy loadable or the new one, never a mixture.
 * @p committed_config gives the config the policy committed in @p dir now names (for config.prev.yaml).
 */
void writePolicyDirectory(const std::string& dir, const std::string& commit_name, const std::string& commit_text,
                          const std::map<std::string, std::string>& payloads, const std::string& config_yaml,
                          const std::string& summary_json,
                          const std::function<bool(const std::string& dir, std::string& config)>& committed_config);

/** @brief Reads a whole file; false when it cannot be read. */
bool readWholeFile(const std::string& path, std::string& out);

/**
 * @brief The config a commit file of @p dir names by @p config_hash ("none": no config), found in config.yaml
 * or config.prev.yaml; with @p version < 2 (no hash, old tables) config.prev.yaml when there, else config.yaml.
 * False, with the reason in @p why, when it is in neither.
 */
bool findRecordedConfig(const std::string& dir, const std::string& commit_name, int version,
                        const std::string& config_hash, std::string& out, std::string& why);

/** @brief The map a commit file names: a file of @p dir, checked against the hash in its name. */
sonar::KohonenMap readPolicyMap(const std::string& dir, const std::string& map_name);
/** @brief summary.json into @p loaded (cleared, with summary_stale, when it names another commit text). */
void readPolicySummary(const std::string& dir, const std::string& commit_text, LoadedPolicy& loaded);

}  // namespace learning
}  // namespace yamabico_rl
