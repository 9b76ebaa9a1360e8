// libFuzzer target of the exploration data reader (sonar/exploration_data.h readSonarCsv: the CSV
// that `./yamabico explore` writes), in both modes: a cut-short last line tolerated, and not.
//
// Besides memory safety (ASan, UBSan), each input checks the reader's promises:
//  1. it returns, or throws sonar::DataError (nothing else);
//  2. every row has 7 columns;
//  3. the tolerant read gives the strict read's rows, less at most the cut-short last one, and says
//     so (cut_short) exactly when it left one out.
#include <string>

#include "fuzz_common.h"
#include "yamabico_rl/sonar/exploration_data.h"

using namespace yamabico_rl::sonar;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = yamabico_fuzz::scratchDir() + "/explore.csv";
  yamabico_fuzz::writeFile(path, data, size);
  bool strict_ok = true, tolerant_ok = true, cut = false;
  SampleMatrix strict, tolerant;
  try {
    strict = readSonarCsv(path);
  } catch (const DataError&) {
    strict_ok = false;
  }
  try {
    tolerant = readSonarCsv(path, &cut);
  } catch (const DataError&) {
    tolerant_ok = false;
  }
  if (strict_ok) yamabico_fuzz::check(strict.cols() == 7 || strict.rows() == 0, "7 columns (strict)");
  if (tolerant_ok) yamabico_fuzz::check(tolerant.cols() == 7 || tolerant.rows() == 0, "7 columns (tolerant)");
  if (strict_ok) yamabico_fuzz::check(tolerant_ok, "what reads strictly reads tolerantly");
  if (strict_ok && tolerant_ok) {
    yamabico_fuzz::check(tolerant.rows() == strict.rows() - (cut ? 1 : 0), "the tolerant read leaves out only the cut line");
    for (Eigen::Index r = 0; r < tolerant.rows(); ++r) {
      for (Eigen::Index c = 0; c < tolerant.cols(); ++c) {
        const double a = tolerant(r, c), b = strict(r, c);
        yamabico_fuzz::check(a == b || (a != a && b != b), "the same rows in both modes");
      }
    }
  }
  return 0;
}
