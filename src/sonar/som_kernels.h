#pragma once
// Inner loops of the Kohonen map (internal to yamabico_sonar). Weights are column-major: the
// values of input d of all (padded) nodes are contiguous at w + d * stride. Every kernel does the
// same IEEE operations in the same order whatever the instruction set (separate multiply and add,
// no fused multiply-add), so results are bit-identical on every x86-64 machine.
#include <cstddef>

namespace yamabico_rl {
namespace sonar {
namespace kernels {

/** Node count granularity: every map is padded to a multiple of this. */
constexpr int kBlock = 8;

/**
 * Best node of x among `padded` nodes: writes the squared distance, returns the lowest index with
 * the minimum (-1 when x holds a NaN).
 */
int winner(const double* w, std::ptrdiff_t stride, int inputs, int padded, const double* x, double* best);

/** w[n] += g[n] * (x[d] - w[n]) for every input d and node n < padded. */
void update(double* w, std::ptrdiff_t stride, int inputs, int padded, const double* g, const double* x);

/** Name of the code path in use ("avx2" or "sse2"), for benchmarks. */
const char* isa();

}  // namespace kernels
}  // namespace sonar
}  // namespace yamabico_rl
