#pragma once
/**
 * @file exploration_data.h
 * @brief Exploration data sets for SOM training: reading the CSV that `./yamabico explore` writes
 * and selecting the far-zone samples.
 *
 * CSV format: a header row, then one row per step with the 7 front ranges [m]. The columns are
 * found by name (d0 .. d6, sonar 0 = -90 deg first) so extra columns are allowed; a header without
 * those names but with exactly 7 columns is read in order. "nan", "inf" and "-inf" are accepted
 * as values (the reading rules of sonar_state.h decide what they mean).
 */
#include <cstdint>
#include <stdexcept>
#include <string>

#include "yamabico_rl/sonar/kohonen_map.h"

namespace yamabico_rl {
namespace sonar {

/** @brief A data file that cannot be read or is malformed. */
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/**
 * @brief Reads the ranges [m] of a CSV file, one row per step, 7 columns. Throws DataError naming
 * the line.
 * @param cut_short  when given, a last line that ends the file without a newline (a recording cut
 *                   short mid-row, e.g. by a power loss; a cut inside a number may still parse) is
 *                   left out and *cut_short set true; when null, that line is read like any other
 *                   (an error if malformed)
 */
SampleMatrix readSonarCsv(const std::string& path, bool* cut_short = nullptr);
/** @brief Writes ranges [m] (7 columns) as CSV with the header d0,...,d6, atomically. Throws DataError. */
void writeSonarCsv(const std::string& path, const SampleMatrix& ranges);

/** @brief The far-zone part of a data set, and what was left out. */
struct FarZoneSamples {
  SampleMatrix normalised;     //!< far-zone samples, normalised by max_range (clamped)
  std::uint64_t rows = 0;      //!< rows examined
  std::uint64_t near = 0;      //!< rows in the near zone (left out)
  std::uint64_t invalid = 0;   //!< rows with an invalid (NaN, negative) reading (left out)
  std::uint64_t clamped = 0;   //!< far-zone rows with a clamped (+inf, beyond range) reading (kept)
};

/**
 * @brief Selects the rows whose readings are all valid and all above D_T (the same rules as the
 * quantizer) and normalises them.
 * @param ranges          [m] one row per step, 7 columns
 * @param near_threshold  [m] D_T
 * @param max_range       [m] normalisation range
 */
FarZoneSamples selectFarZone(const SampleMatrix& ranges, double near_threshold, double max_range);

}  // namespace sonar
}  // namespace yamabico_rl
