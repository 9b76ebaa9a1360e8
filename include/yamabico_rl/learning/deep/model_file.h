#pragma once
/**
 * @file model_file.h
 * @brief The deep policy's model file: the observation layout with its normalisation, the network's
 * shape and weights, and the whole configuration it was trained under, in one file that is written
 * atomically (the commit point of a deep policy directory) and read all or nothing.
 *
 * Format, version 1 (text lines, then the weights as raw little-endian float32, then a checksum):
 * @code
 *   yamabico_deep_model 1
 *   actions 9
 *   layout <n>
 *   <name> <offset> <scale>          (n lines, %.9g)
 *   network <dueling 0|1> <hidden layers H>
 *   layer <in> <out>                 (H hidden layers, then the head, then with dueling the value head)
 *   config <bytes>
 *   <the configuration text, YAML>
 *   weights <count>
 *   <count float32: each layer's weights (out x in, row-major), then its biases, in the order above>
 *   checksum <16 hex digits>         (contentHash, FNV-1a 64, of every byte before this line)
 * @endcode
 * Loading reads the whole file, checks the checksum before anything else (a truncated or corrupted
 * file is refused whole, never half loaded), then the header, the dimensions, and that every weight
 * is finite; anything wrong is a ModelError naming the file and the fault.
 */
#include <stdexcept>
#include <string>

#include "yamabico_rl/learning/deep/observation_encoder.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/learning/deep/q_function.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

constexpr int kModelVersion = 1;
/** @brief The model file's name in a deep policy directory. */
constexpr const char* kModelFile = "model.ydqn";

/** @brief A model file that cannot be used (missing, truncated, corrupt, of another layout): a policy error. */
class ModelError : public PolicyError {
 public:
  using PolicyError::PolicyError;
};

struct DeepModel {
  ObservationLayout layout;
  MlpParams net;
  std::string config_yaml;  //!< the configuration it was trained under (sections sim, tracker, deep)
};

/** @brief The file's bytes. */
std::string encodeModel(const DeepModel& m);
/** @brief Parses and checks the bytes; `source` names the file in errors. Throws ModelError. */
DeepModel decodeModel(const std::string& bytes, const std::string& source);
/** @brief Writes the file atomically (common/atomic_file.h). */
void saveModel(const std::string& path, const DeepModel& m);
/** @brief Reads and checks the file; throws ModelError. */
DeepModel loadModel(const std::string& path);

/** @brief ModelError unless `model` was made for `perception`'s layout (the message names the difference). */
void checkLayout(const ObservationLayout& model, const ObservationLayout& perception, const std::string& source);

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
