#include "planner/sampling.h"

#include <algorithm>
#include <cmath>

namespace graspsim::planner {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t SampleSeed(std::uint64_t plan_seed, std::uint64_t index) {
  // mixing the index first keeps (seed, i) and (seed + 1, i - 1) apart
  return SplitMix64(SplitMix64(plan_seed) ^ SplitMix64(index + 0x632be59bd9b4e019ULL));
}

double UniformUnit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

Sample DrawSample(std::uint64_t plan_seed, int index) {
  Sample s;
  s.index = index;
  s.seed = SampleSeed(plan_seed, static_cast<std::uint64_t>(index));
  std::mt19937_64 rng(s.seed);
  s.roll = 2 * M_PI * UniformUnit(rng);
  if (s.roll >= 2 * M_PI) s.roll = 0;
  return s;
}

Sample DrawSampleNear(std::uint64_t plan_seed, int index, const std::vector<double>& good_rolls,
                      double share, double spread_rad) {
  Sample s = DrawSample(plan_seed, index);
  if (good_rolls.empty()) return s;
  // a second, independent stream of the same sample: the uniform roll above is unchanged
  std::mt19937_64 rng(SplitMix64(s.seed ^ 0x5eed5eed5eed5eedULL));
  if (UniformUnit(rng) >= share) return s;
  const std::size_t k = std::min(good_rolls.size() - 1,
                                 static_cast<std::size_t>(UniformUnit(rng) * good_rolls.size()));
  // Box-Muller from two uniforms in (0, 1]
  const double u1 = 1.0 - UniformUnit(rng), u2 = UniformUnit(rng);
  const double jitter = spread_rad * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
  double roll = std::fmod(good_rolls[k] + jitter, 2 * M_PI);
  if (roll < 0) roll += 2 * M_PI;
  if (roll >= 2 * M_PI) roll = 0;
  s.roll = roll;
  return s;
}

}  // namespace graspsim::planner
