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
#include <fstream>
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

/** @brief The header row of a recording of @p columns sonars: "d0,d1,...", without the newline. */
std::string sonarCsvHeader(int columns);

/**
 * @brief Writes an exploration recording (readSonarCsv's format) row by row, so that the file holds whole
 * rows whenever the writer dies: each row is one write, flushed; a failed write (a full disk) cuts the file
 * back to its last complete row and throws DataError naming the rows kept.
 *
 * Opened with kContinue, an existing recording of the same columns is continued after its last complete row
 * (a trailing incomplete row, from a killed writer, is removed) and any other existing file is refused,
 * unchanged; a missing file is started with the header. kNew starts the file afresh. The explore tool and the
 * yamabico_explorer node both record through it.
 */
class ExplorationRecorder {
 public:
  enum class Open { kNew, kContinue };
  /**
   * @param digits significant digits of each value; 0: the shortest text that reads back exactly
   * @throws DataError when the file cannot be opened, read or written, or is not a recording of @p columns
   */
  ExplorationRecorder(const std::string& path, int columns, Open mode, int digits = 0);
  ExplorationRecorder(const ExplorationRecorder&) = delete;
  ExplorationRecorder& operator=(const ExplorationRecorder&) = delete;

  /** @brief One row of columns() values [m]. Throws DataError (see the class comment). */
  void append(const double* values);
  void append(const float* values);

  const std::string& path() const { return path_; }
  int columns() const { return columns_; }
  /** @brief Rows the file held when it was opened (a continued recording). */
  std::uint64_t rowsBefore() const { return rows_before_; }
  /** @brief Rows appended since. */
  std::uint64_t rows() const { return rows_; }
  /** @brief Bytes of an incomplete last row removed when a recording was continued. */
  std::uint64_t trimmedBytes() const { return trimmed_; }

 private:
  template <class T>
  void appendRow(const T* values);
  void writeRow(const std::string& row);

  std::string path_;
  int columns_;
  int digits_;
  std::ofstream out_;
  std::uint64_t committed_ = 0;  //!< the file's length up to its last complete row
  std::uint64_t rows_before_ = 0, rows_ = 0, trimmed_ = 0;
};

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
