#pragma once
/**
 * @file sonar_state.h
 * @brief The paper's two-phase sonar state (section 4.2.2): a far zone quantized by the Kohonen map
 * and a near zone described by one occupied/empty bit per front sonar.
 *
 * With a map of N nodes (N = 96 by default) there are N + 128 sonar states:
 *   - far zone, every reading D_i > D_T:  state = the winning node, 0 .. N-1;
 *   - near zone, some reading D_i <= D_T: state = N + code, code bit i = (D_i <= D_T), so
 *     N+1 .. N+127 (code 0, state N, never occurs: a near zone has at least one bit set).
 *
 * Rules for every reading, applied before the zone split (docs/SOM.md, "Readings"):
 *   - exactly at D_T: counts as occupied, so the state is near. The paper defines far as
 *     "all D_i > D_T" and near as "some D_i < D_T", leaving D_i = D_T to neither; we keep far
 *     exactly as the paper says and let near be "not far". The comparison is done in single
 *     precision (the precision of the sonar message): a reading that rounds to the same float as
 *     D_T is at D_T.
 *   - NaN or a negative finite number (no measurement, a broken driver): invalid. It is treated as
 *     occupied (range 0): a blind beam must not be taken for free space. The state is near, and the
 *     sonar's bit is set in invalid_mask so that callers can count and report it.
 *   - -inf (REP-117: an object closer than the minimum range): occupied, range 0; clamped_mask bit.
 *   - +inf (REP-117: no echo) or a reading beyond max_range: max_range; clamped_mask bit.
 * None of these ever throws.
 */
#include <array>
#include <cstdint>

#include "yamabico_rl/common/params.h"
#include "yamabico_rl/sonar/kohonen_map.h"

namespace yamabico_rl {
namespace sonar {

/** @brief Number of near-zone states (2^7). */
constexpr int kNearCodes = 1 << kFrontSonars;

/** @brief Parameters of the zone split. */
struct QuantizerConfig {
  double near_threshold = 0.20;  //!< [m] D_T between far and near zone (paper: 20 cm)
  int first_sonar = 0;           //!< index in the sonar ring of the first of the 7 front sonars (-90 deg)

  template <class V>
  void visit(V& v) {
    v("near_threshold", near_threshold, 0.0, 100.0, "[m] D_T, threshold between far and near zone");
    v("first_sonar", first_sonar, 0, 63, "ring index of the first of the 7 front sonars");
  }
};

/** @brief Far or near zone. */
enum class Zone : std::uint8_t { kFar = 0, kNear = 1 };
const char* zoneName(Zone z);  //!< "far" / "near"

/** @brief The 7 front readings after the reading rules, and what the rules found. */
struct Readings {
  std::array<double, kFrontSonars> used{};  //!< [m] ranges after the rules, in [0, max_range]
  std::uint8_t occupied = 0;  //!< bit i: used[i] <= D_T (the near-zone code)
  std::uint8_t invalid = 0;   //!< bit i: reading i was NaN or negative (treated as occupied)
  std::uint8_t clamped = 0;   //!< bit i: reading i was +-inf or beyond max_range (clamped)
};

/**
 * @brief Applies the reading rules (see the file comment) to 7 front readings.
 * @param ranges          [m] the 7 readings, sonar 0 (-90 deg) first
 * @param near_threshold  [m] D_T
 * @param max_range       [m] readings beyond are clamped to it
 */
Readings applyReadingRules(const double* ranges, double near_threshold, double max_range);

/** @brief One quantized sonar reading. */
struct SonarState {
  Zone zone = Zone::kNear;
  int winner = -1;            //!< far zone: winning SOM node; near zone: -1
  std::uint8_t code = 0;      //!< near zone: the 7-bit occupied code (bit i = sonar i); far zone: 0
  int state = 0;              //!< far: winner; near: node count + code
  double distance = 0.0;      //!< far: Euclidean distance to the winner (normalised units); near: NaN
  std::uint8_t invalid_mask = 0;  //!< readings that were invalid (NaN, negative)
  std::uint8_t clamped_mask = 0;  //!< readings that were clamped (+-inf, beyond range)
};

/** @brief Turns 7 front readings into one of nodeCount() + 128 states. Stateless; const methods are thread-safe. */
class SonarQuantizer {
 public:
  /** @throws ParamError when the config is out of range or the map does not have 7 inputs. */
  SonarQuantizer(KohonenMap map, const QuantizerConfig& config = {});

  /** @brief The state of 7 front readings [m], sonar 0 (-90 deg) first. Never throws. */
  SonarState quantize(const double* ranges) const;
  SonarState quantize(const std::array<double, kFrontSonars>& ranges) const { return quantize(ranges.data()); }

  /** @brief Number of sonar states: nodeCount() + 128 (224 for the default 96-node map). */
  int stateCount() const { return map_.nodeCount() + kNearCodes; }
  /** @brief Index of the first near-zone state (the node count). */
  int firstNearState() const { return map_.nodeCount(); }

  const KohonenMap& map() const { return map_; }
  const QuantizerConfig& config() const { return config_; }

 private:
  KohonenMap map_;
  QuantizerConfig config_;
};

}  // namespace sonar
}  // namespace yamabico_rl
