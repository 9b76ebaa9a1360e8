#pragma once
/**
 * @file som_file.h
 * @brief Saving and loading a trained Kohonen map (format: docs/SOM.md, "Map file").
 *
 * A map file is UTF-8 text: a magic line with the format version, "key value" header lines (grid,
 * topology, inputs, normalisation range, training figures), one line of weights per node written
 * with 17 significant digits (so doubles round-trip exactly), an "end" line and a checksum line
 * (FNV-1a 64 over every byte before it). Files are written atomically. A file with a wrong magic,
 * an unknown version, a missing or malformed field, a wrong number of weights, a non-finite weight,
 * a bad checksum (corruption, truncation, hand edits) or a shape the caller did not expect is refused
 * with a SomFileError naming the file and the problem.
 */
#include <cstdint>
#include <stdexcept>
#include <string>

#include "yamabico_rl/sonar/kohonen_map.h"

namespace yamabico_rl {
namespace sonar {

/** @brief The current map file format version. */
constexpr int kSomFileVersion = 1;
/** @brief First word of every map file. */
constexpr const char* kSomFileMagic = "yamabico_som";

/** @brief A map file that cannot be read, is corrupt or does not match what the caller needs. */
class SomFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/** @brief Training provenance stored with a map (informative; not needed to use it). */
struct SomFileInfo {
  std::uint64_t samples = 0;            //!< far-zone training samples
  std::uint64_t updates = 0;            //!< single-sample weight updates
  std::int64_t seed = 0;                //!< training seed
  int epochs = 0;
  double near_threshold = 0.0;          //!< [m] D_T used to select far-zone training samples
  double quantization_error = 0.0;      //!< on the training samples
  double topographic_error = 0.0;       //!< on the training samples
  std::string data;                     //!< training data file name
};

/** @brief What a loader requires of a map; a 0 (or negative) field accepts anything. */
struct SomExpectation {
  int inputs = kFrontSonars;  //!< number of inputs (7 front sonars)
  int nodes = 0;              //!< number of output nodes (for example 96 for a 2464-state Q table)
  double max_range = 0.0;     //!< [m] normalisation range (compared to within 1e-6 m)
};

/** @brief The text of a map file (what saveSomMap writes). */
std::string somMapToString(const KohonenMap& map, const SomFileInfo& info = {});
/** @brief Parses the text of a map file; @p source names it in errors. Throws SomFileError. */
KohonenMap somMapFromString(const std::string& text, const std::string& source, const SomExpectation& expect = {},
                            SomFileInfo* info = nullptr);

/** @brief Writes a map file atomically; throws SomFileError naming the path on failure. */
void saveSomMap(const std::string& path, const KohonenMap& map, const SomFileInfo& info = {});
/** @brief Reads a map file; throws SomFileError naming the path and the problem. */
KohonenMap loadSomMap(const std::string& path, const SomExpectation& expect = {}, SomFileInfo* info = nullptr);

}  // namespace sonar
}  // namespace yamabico_rl
