#pragma once
// Per-sample randomness: sample i of a plan draws from its own generator seeded from the plan
// seed and i, so a sample's result does not depend on which thread runs it or in which order.

#include <cstdint>
#include <random>
#include <vector>

namespace graspsim::planner {

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix.
std::uint64_t SplitMix64(std::uint64_t x);

/// Seed of sample `index` of a plan with seed `plan_seed`: distinct for distinct indices.
std::uint64_t SampleSeed(std::uint64_t plan_seed, std::uint64_t index);

/// A uniform double in [0, 1) from the top 53 bits of one draw (portable across standard
/// libraries, unlike std::uniform_real_distribution).
double UniformUnit(std::mt19937_64& rng);

/// The random choices of one sample.
struct Sample {
  int index = 0;
  std::uint64_t seed = 0;  ///< SampleSeed(plan_seed, index)
  double roll = 0;         ///< hand rotation about the approach direction (rad), in [0, 2 pi)
};

/// Draws sample `index`: roll uniform in [0, 2 pi).
Sample DrawSample(std::uint64_t plan_seed, int index);

/// Draws sample `index` spending a share of the samples near rolls that worked: with
/// probability `share` (from a second generator of the sample's own seed) a roll of
/// `good_rolls` picked uniformly plus a normal jitter of standard deviation `spread_rad`, else
/// (and always when `good_rolls` is empty) the uniform roll of DrawSample. The result depends only on (plan_seed, index, good_rolls), so
/// sampling in rounds (good_rolls from the finished rounds, in sample order) stays independent
/// of the thread count. Roll in [0, 2 pi).
Sample DrawSampleNear(std::uint64_t plan_seed, int index, const std::vector<double>& good_rolls,
                      double share, double spread_rad);

}  // namespace graspsim::planner
