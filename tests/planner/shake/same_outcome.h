#pragma once
// Comparing shake outcomes field by field in tests.

#include <gtest/gtest.h>

#include "planner/results.h"

namespace graspsim::planner {

// Every field of two outcomes, bit for bit (the strip's fields aside).
inline void ExpectBitwiseSameOutcome(const ShakeOutcome& a, const ShakeOutcome& b) {
  EXPECT_EQ(a.passed, b.passed);
  EXPECT_EQ(a.slip_m, b.slip_m);
  EXPECT_EQ(a.slip_angle_rad, b.slip_angle_rad);
  EXPECT_EQ(a.time_to_fall_s, b.time_to_fall_s);
  EXPECT_EQ(a.verdict, b.verdict);
  EXPECT_EQ(a.failed_phase, b.failed_phase);
  EXPECT_EQ(a.while_squeezing, b.while_squeezing);
  EXPECT_EQ(a.slip_direction_H, b.slip_direction_H);
  EXPECT_EQ(a.contacts_planned, b.contacts_planned);
  EXPECT_EQ(a.contacts_touching_at_end, b.contacts_touching_at_end);
  EXPECT_EQ(a.max_contact_offset_m, b.max_contact_offset_m);
  EXPECT_EQ(a.collision_shape, b.collision_shape);
  EXPECT_EQ(a.squeeze_n, b.squeeze_n);
  EXPECT_EQ(a.reflex_trials, b.reflex_trials);
  EXPECT_EQ(a.grip_needed_n, b.grip_needed_n);
  EXPECT_EQ(a.strength_limited_trials, b.strength_limited_trials);
  EXPECT_EQ(a.worst_time_s, b.worst_time_s);
}

}  // namespace graspsim::planner
