#include "planner/scale_check.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "sim/error.h"

namespace graspsim::planner {
namespace {

using ::testing::HasSubstr;

constexpr double kHand = 0.194;  // hand::HandSize's default length (m)

TEST(CheckPartScale, NamesTheUnitOfABottleReadInMillimetresThatWasInMetres) {
  // a 190 mm bottle written in metres (0.19) but read as mm: 0.19 mm
  const auto w = CheckPartScale({0.06e-3, 0.06e-3, 0.19e-3}, kHand, 0.001, "mesh_units");
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->message,
            "part is 0.19 mm long (largest extent), under 1/20 of the hand's length (194 mm): is "
            "mesh_units mm meant to be m? (the part would be 190 mm long)");
  EXPECT_EQ(w->likely_unit, "m");
  EXPECT_NEAR(w->part_size_m, 0.19e-3, 1e-15);
}

TEST(CheckPartScale, NamesTheUnitOfAKilometrePartThatWasInMillimetres) {
  // a 2.2 m car door in mm (2200) read as metres: 2.2 km
  const auto w = CheckPartScale({2200, 900, 150}, kHand, 1.0, "--units");
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->message,
            "part is 2.2 km long (largest extent), over 20 times the hand's length (194 mm): is "
            "--units m meant to be mm? (the part would be 2.2 m long)");
}

TEST(CheckPartScale, AcceptsPartsJustInsideTheLimitsAndWarnsJustOutside) {
  const double lo = kHand / kScaleRatioLimit, hi = kHand * kScaleRatioLimit;
  EXPECT_FALSE(CheckPartScale({lo * (1 + 1e-9), 0, 0}, kHand, 1.0, "units"));
  EXPECT_FALSE(CheckPartScale({hi * (1 - 1e-9), 0, 0}, kHand, 1.0, "units"));
  EXPECT_FALSE(CheckPartScale({0.2, 0.1, 0.05}, kHand, 1.0, "units"));
  EXPECT_TRUE(CheckPartScale({lo * (1 - 1e-9), 0, 0}, kHand, 1.0, "units"));
  EXPECT_TRUE(CheckPartScale({hi * (1 + 1e-9), 0, 0}, kHand, 1.0, "units"));
}

TEST(CheckPartScale, SuggestsOnlyUnitsThatMakeThePartPlausible) {
  const double scales[] = {1.0, 0.01, 0.001, 0.0254};
  int suggested = 0;
  for (double scale : scales) {
    for (double size_m = 1e-7; size_m < 1e5; size_m *= 3.7) {
      SCOPED_TRACE(std::to_string(size_m) + " m at " + std::to_string(scale) + " m/unit");
      const auto w = CheckPartScale({size_m, 0, 0}, kHand, scale, "units");
      const double ratio = size_m / kHand;
      EXPECT_EQ(w.has_value(), ratio < 1 / kScaleRatioLimit || ratio > kScaleRatioLimit);
      if (!w || w->likely_unit.empty()) continue;
      ++suggested;
      const double unit = w->likely_unit == "m"    ? 1.0
                          : w->likely_unit == "cm" ? 0.01
                          : w->likely_unit == "mm" ? 0.001
                                                   : 0.0254;
      const double fixed = size_m / scale * unit / kHand;
      EXPECT_GE(fixed, 1 / kScaleRatioLimit);
      EXPECT_LE(fixed, kScaleRatioLimit);
    }
  }
  EXPECT_GT(suggested, 10);
  const auto none = CheckPartScale({1e-9, 0, 0}, kHand, 1.0, "mesh_units");
  ASSERT_TRUE(none.has_value());
  EXPECT_THAT(none->message, HasSubstr(": check mesh_units (now m) and the mesh"));
}

TEST(RequirePlausibleScale, ThrowsTheWarningNamingTheFileOnlyWhenImplausible) {
  EXPECT_NO_THROW(RequirePlausibleScale("bottle.yaml", {0.06, 0.06, 0.19}, kHand, 1.0, "units"));
  try {
    RequirePlausibleScale("bottle.yaml", {0.06e-3, 0.06e-3, 0.19e-3}, kHand, 0.001, "mesh_units");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::StartsWith("bottle.yaml: part is 0.19 mm long"));
    EXPECT_THAT(e.what(), ::testing::EndsWith("(--strict)"));
  }
  EXPECT_THROW(CheckPartScale({1, 1, 1}, 0.0, 1.0, "units"), InputError);
  EXPECT_THROW(CheckPartScale({1, 1, 1}, kHand, -1.0, "units"), InputError);
}

TEST(ApproachPointWarning, WarnsOnlyBeyondHalfAHandLengthFromTheSurface) {
  const Eigen::Vector3d snapped(0, 0, 0.15);
  EXPECT_FALSE(ApproachPointWarning(snapped, snapped, kHand));
  EXPECT_FALSE(ApproachPointWarning(snapped + Eigen::Vector3d(0, 0, 0.0969), snapped, kHand));
  const auto far = ApproachPointWarning(snapped + Eigen::Vector3d(0, 0, 0.0971), snapped, kHand);
  ASSERT_TRUE(far.has_value());
  EXPECT_EQ(*far,
            "approach point is 97.1 mm from the part's surface (snapped to the closest point): is "
            "it in the part frame and in the scene's units?");
}

PlanSummary Failed(std::map<std::string, int> rejections, int usable = 0) {
  PlanSummary s;
  s.usable = usable;
  s.rejections = std::move(rejections);
  for (const auto& [reason, n] : s.rejections) s.samples += n;
  s.samples += usable;
  return s;
}

TEST(PlanHint, SaysWhatToCheckWhenEverySampleFailedTheSameWay) {
  const auto contact = PlanHint(Failed({{"no contact", 5829}}));
  ASSERT_TRUE(contact.has_value());
  EXPECT_THAT(*contact, HasSubstr("approach point lies on the part's surface"));
  const auto closure = PlanHint(Failed({{"not force closure", 40}}));
  ASSERT_TRUE(closure.has_value());
  EXPECT_THAT(*closure, HasSubstr("part's units"));
  EXPECT_TRUE(PlanHint(Failed({{"collides with obstacle", 7}})).has_value());
  // and says nothing when the failures are mixed, a sample is usable, or nothing ran
  EXPECT_FALSE(PlanHint(Failed({{"no contact", 3}, {"not force closure", 4}})));
  EXPECT_FALSE(PlanHint(Failed({{"no contact", 3}}, 1)));
  EXPECT_FALSE(PlanHint(PlanSummary{}));
  // FormatSummary prints it as its last line
  const std::string printed = FormatSummary(Failed({{"no contact", 12}}));
  EXPECT_THAT(printed, ::testing::EndsWith(*PlanHint(Failed({{"no contact", 12}})) + "\n"));
  EXPECT_THAT(FormatSummary(Failed({{"no contact", 3}}, 1)), ::testing::Not(HasSubstr("hint:")));
}

}  // namespace
}  // namespace graspsim::planner
