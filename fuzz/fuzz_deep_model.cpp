// libFuzzer target of the deep policy's model file reader (learning/deep/model_file.h decodeModel; the format
// is in that header). The input is the file's bytes.
//
// Besides memory safety (ASan, UBSan), each input checks the reader's promises:
//  1. it returns, or throws deep::ModelError (nothing else): a truncated or corrupt file is refused whole;
//  2. a model it returns has a network whose layers chain from the layout's inputs to the 9 action values,
//     with finite weights, and a layout of names, offsets and finite, non-zero scales of the same length;
//  3. the model written again (encodeModel) reads back to the same bytes.
#include <cmath>
#include <string>

#include "fuzz_common.h"
#include "yamabico_rl/learning/deep/model_file.h"

using namespace yamabico_rl::learning::deep;

namespace {
bool finite(const DenseLayer& l) {
  for (float v : l.w) {
    if (!std::isfinite(v)) return false;
  }
  for (float v : l.b) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  DeepModel m;
  try {
    m = decodeModel(bytes, "fuzz.ydqn");
  } catch (const ModelError&) {
    return 0;
  }
  const ObservationLayout& l = m.layout;
  yamabico_fuzz::check(l.size() > 0 && l.offset.size() == l.names.size() && l.scale.size() == l.names.size(),
                       "a layout of names, offsets and scales");
  for (size_t i = 0; i < l.scale.size(); ++i) {
    yamabico_fuzz::check(std::isfinite(l.offset[i]) && std::isfinite(l.scale[i]) && l.scale[i] != 0.0f,
                         "finite offsets and non-zero finite scales");
  }
  yamabico_fuzz::check(m.net.shapeError(l.size(), 9).empty(), "the layers chain from the inputs to 9 values");
  bool ok = finite(m.net.head) && (!m.net.dueling || finite(m.net.value));
  for (const DenseLayer& h : m.net.hidden) ok = ok && finite(h);
  yamabico_fuzz::check(ok, "finite weights");
  const std::string again = encodeModel(m);
  yamabico_fuzz::check(encodeModel(decodeModel(again, "round trip")) == again, "the model reads back to its bytes");
  return 0;
}
