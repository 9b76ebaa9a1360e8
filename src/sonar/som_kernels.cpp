#include "som_kernels.h"

#include <Eigen/Core>

#include <limits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define YAMABICO_SOM_AVX2 1
#endif

namespace yamabico_rl {
namespace sonar {
namespace kernels {

namespace {

using Block = Eigen::Array<double, kBlock, 1>;

int winnerGeneric(const double* w, std::ptrdiff_t stride, int inputs, int padded, const double* x, double* best_out) {
  double best = std::numeric_limits<double>::infinity();
  int best_node = -1;
  for (int b = 0; b < padded; b += kBlock) {
    Block acc = (Eigen::Map<const Block>(w + b) - x[0]).square();
    for (int d = 1; d < inputs; ++d) acc += (Eigen::Map<const Block>(w + d * stride + b) - x[d]).square();
    const double m = acc.minCoeff();
    if (m < best) {  // strict: an earlier block keeps a tie, and within a block the first lane does
      best = m;
      for (int k = 0; k < kBlock; ++k)
        if (acc[k] == m) {
          best_node = b + k;
          break;
        }
    }
  }
  *best_out = best_node < 0 ? std::numeric_limits<double>::quiet_NaN() : best;
  return best_node;
}

void updateGeneric(double* w, std::ptrdiff_t stride, int inputs, int padded, const double* g, const double* x) {
  Eigen::Map<const Eigen::ArrayXd> ga(g, padded);
  for (int d = 0; d < inputs; ++d) {
    Eigen::Map<Eigen::ArrayXd> col(w + d * stride, padded);
    col += ga * (x[d] - col);
  }
}

#ifdef YAMABICO_SOM_AVX2
__attribute__((target("avx2"))) int winnerAvx2(const double* w, std::ptrdiff_t stride, int inputs, int padded,
                                               const double* x, double* best_out) {
  double best = std::numeric_limits<double>::infinity();
  int best_node = -1;
  alignas(32) double lanes[kBlock];
  for (int b = 0; b < padded; b += kBlock) {
    __m256d x0 = _mm256_set1_pd(x[0]);
    __m256d d0 = _mm256_sub_pd(_mm256_loadu_pd(w + b), x0);
    __m256d d1 = _mm256_sub_pd(_mm256_loadu_pd(w + b + 4), x0);
    __m256d a0 = _mm256_mul_pd(d0, d0);
    __m256d a1 = _mm256_mul_pd(d1, d1);
    for (int d = 1; d < inputs; ++d) {
      const __m256d xd = _mm256_set1_pd(x[d]);
      const double* c = w + d * stride + b;
      d0 = _mm256_sub_pd(_mm256_loadu_pd(c), xd);
      d1 = _mm256_sub_pd(_mm256_loadu_pd(c + 4), xd);
      a0 = _mm256_add_pd(a0, _mm256_mul_pd(d0, d0));
      a1 = _mm256_add_pd(a1, _mm256_mul_pd(d1, d1));
    }
    __m256d m = _mm256_min_pd(a0, a1);
    m = _mm256_min_pd(m, _mm256_permute2f128_pd(m, m, 1));
    m = _mm256_min_pd(m, _mm256_shuffle_pd(m, m, 5));
    const double mv = _mm256_cvtsd_f64(m);
    if (mv < best) {
      best = mv;
      _mm256_store_pd(lanes, a0);
      _mm256_store_pd(lanes + 4, a1);
      for (int k = 0; k < kBlock; ++k)
        if (lanes[k] == mv) {
          best_node = b + k;
          break;
        }
    }
  }
  *best_out = best_node < 0 ? std::numeric_limits<double>::quiet_NaN() : best;
  return best_node;
}

__attribute__((target("avx2"))) void updateAvx2(double* w, std::ptrdiff_t stride, int inputs, int padded,
                                                const double* g, const double* x) {
  for (int d = 0; d < inputs; ++d) {
    const __m256d xd = _mm256_set1_pd(x[d]);
    double* c = w + d * stride;
    for (int n = 0; n < padded; n += 4) {
      const __m256d wv = _mm256_loadu_pd(c + n);
      const __m256d step = _mm256_mul_pd(_mm256_loadu_pd(g + n), _mm256_sub_pd(xd, wv));
      _mm256_storeu_pd(c + n, _mm256_add_pd(wv, step));
    }
  }
}

bool haveAvx2() {
  static const bool have = __builtin_cpu_supports("avx2");
  return have;
}
#endif

}  // namespace

int winner(const double* w, std::ptrdiff_t stride, int inputs, int padded, const double* x, double* best) {
#ifdef YAMABICO_SOM_AVX2
  if (haveAvx2()) return winnerAvx2(w, stride, inputs, padded, x, best);
#endif
  return winnerGeneric(w, stride, inputs, padded, x, best);
}

void update(double* w, std::ptrdiff_t stride, int inputs, int padded, const double* g, const double* x) {
#ifdef YAMABICO_SOM_AVX2
  if (haveAvx2()) return updateAvx2(w, stride, inputs, padded, g, x);
#endif
  updateGeneric(w, stride, inputs, padded, g, x);
}

const char* isa() {
#ifdef YAMABICO_SOM_AVX2
  if (haveAvx2()) return "avx2";
#endif
  return "sse2";
}

}  // namespace kernels
}  // namespace sonar
}  // namespace yamabico_rl
