#include "phantom/plan_safety.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control/plan.h"
#include "io/phantom_file.h"
#include "sim/needle_model.h"

namespace needlelab {
namespace {

TEST(TemplateHoles, RowsAreNamedByTheirOffsetFromTheReferenceRow) {
  TemplateParams t;  // 5 mm pitch, reference row at y = 0
  EXPECT_EQ(templateHole(t, 15.0), (TemplateHole{3, 0.0}));
  EXPECT_EQ(templateHoleName(templateHole(t, 15.0)), "row 3");
  EXPECT_EQ(templateHole(t, -10.0).row, -2);
  EXPECT_EQ(templateHoleName(templateHole(t, -10.0)), "row \u22122");
  const TemplateHole between = templateHole(t, 16.2);
  EXPECT_EQ(between.row, 3);
  EXPECT_NEAR(between.offset_mm, 1.2, 1e-12);
  EXPECT_EQ(templateHoleName(between), "row 3 +1.20 mm");
  EXPECT_EQ(templateHoleName(templateHole(t, -1.025)), "row 0 \u22121.02 mm");  // target 9's entry
  // Ties go to the lower row (on both sides of the reference); the offset stays within half
  // a pitch.
  EXPECT_EQ(templateHole(t, 2.5), (TemplateHole{0, 2.5}));
  EXPECT_EQ(templateHole(t, -2.5), (TemplateHole{-1, 2.5}));
  EXPECT_EQ(templateHole(t, 7.5), (TemplateHole{1, 2.5}));
  EXPECT_DOUBLE_EQ(templateHoleCentreMm(t, -3), -15.0);
  for (double y = -30.0; y <= 30.0; y += 0.37) {
    const TemplateHole h = templateHole(t, y);
    EXPECT_LE(std::abs(h.offset_mm), 2.5 + 1e-12) << y;
    EXPECT_NEAR(h.row * 5.0 + h.offset_mm, y, 1e-12);
  }
  // Pitch and reference row are the template's, not constants.
  t.hole_pitch_mm = 4.0;
  t.reference_row_y_mm = 1.0;
  EXPECT_EQ(templateHole(t, 9.0), (TemplateHole{2, 0.0}));
  EXPECT_EQ(templateHole(t, -3.0), (TemplateHole{-1, 0.0}));
  EXPECT_EQ(templateHole(t, 3.0), (TemplateHole{0, 2.0}));  // a tie off the reference: lower row
  EXPECT_EQ(templateHole(t, -1.0), (TemplateHole{-1, 2.0}));
}

Phantom squareOrganPhantom(bool at_risk) {
  Phantom p;
  // A square organ x 10–20, y 2–6, and a straight path along y = 0.
  p.organs.push_back({"duct", {{{10.0, 2.0}}, {{20.0, 2.0}}, {{20.0, 6.0}}, {{10.0, 6.0}}}, at_risk, false});
  return p;
}

Polyline straightPath(double y, double x_end, double step) {
  Polyline path;
  for (double x = 0.0; x <= x_end + 1e-9; x += step) path.push_back({x, y});
  return path;
}

TEST(OrganProximity, APathAlongAnOrganIsWarnedWithItsClosestApproachAndStretch) {
  const Phantom p = squareOrganPhantom(true);
  // y = 0.5: 1.5 mm below the organ; within a 2 mm margin where the corner distance
  // √((x − 10)² + 1.5²) ≤ 2, i.e. x ≥ 10 − 1.32 — segment granularity 1 mm: x 8–22.
  const std::vector<OrganProximity> near = organsNear(p, straightPath(0.5, 30.0, 1.0), 2.0);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0].organ, "duct");
  EXPECT_NEAR(near[0].distance_mm, 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(near[0].x_from_mm, 8.0);
  EXPECT_DOUBLE_EQ(near[0].x_to_mm, 22.0);
  EXPECT_EQ(proximityText(near[0]), "passes 1.5 mm from duct (x 8.0\u201322.0 mm)");
  // Outside the margin: nothing; an organ not at risk: nothing.
  EXPECT_TRUE(organsNear(p, straightPath(-0.5, 30.0, 1.0), 2.0).empty());
  EXPECT_TRUE(organsNear(squareOrganPhantom(false), straightPath(0.5, 30.0, 1.0), 2.0).empty());
  // Through the organ: distance 0, "enters".
  const std::vector<OrganProximity> through = organsNear(p, straightPath(4.0, 30.0, 1.0), 2.0);
  ASSERT_EQ(through.size(), 1u);
  EXPECT_EQ(through[0].distance_mm, 0.0);
  EXPECT_EQ(proximityText(through[0]).rfind("enters duct", 0), 0u);
  // A coarse path that jumps over the corner is still caught (segments, not points).
  const std::vector<OrganProximity> coarse = organsNear(p, {{0.0, 4.0}, {30.0, 4.0}}, 2.0);
  ASSERT_EQ(coarse.size(), 1u);
  EXPECT_EQ(coarse[0].distance_mm, 0.0);
}

TEST(OrganProximity, PointInPolygonAndDistance) {
  const Polyline square = {{{0.0, 0.0}}, {{4.0, 0.0}}, {{4.0, 4.0}}, {{0.0, 4.0}}};
  EXPECT_TRUE(insidePolygon(square, 2.0, 2.0));
  EXPECT_TRUE(insidePolygon(square, 4.0, 2.0));  // on the boundary
  EXPECT_FALSE(insidePolygon(square, 5.0, 2.0));
  EXPECT_NEAR(distanceToPolygon(square, 7.0, 8.0), 5.0, 1e-12);  // 3-4-5 from the corner
  EXPECT_NEAR(distanceToPolygon(square, 2.0, 1.0), 1.0, 1e-12);
}

TEST(OrganProximity, TheProstatePhantomsTargetsLieInTheProstateAndTheirPathsMissTheUrethra) {
  const Phantom p = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  ASSERT_NE(biopsyOrgan(p), nullptr);
  EXPECT_EQ(biopsyOrgan(p)->name, "prostate");
  const NeedleModel model(p.scene);
  for (const Target& t : p.targets) {
    const TargetPlan plan = planTarget(model, t);
    const Polyline path = plannedTipPath(plan);
    EXPECT_DOUBLE_EQ(path.front()[0], 0.0);
    EXPECT_DOUBLE_EQ(path.back()[0], t.depth_mm);
    EXPECT_NEAR(path.back()[1], t.y_mm, 1e-9);
    EXPECT_TRUE(targetWarnings(p, t, path, kDefaultOrganMarginMm).empty()) << t.id;
  }
  // A target at the urethra: its path is warned.
  Target high{40, "", 40.0, 9.0, 0.0, false};
  const TargetPlan plan = planTarget(model, high);
  const std::vector<TargetWarning> w = targetWarnings(p, high, plannedTipPath(plan), kDefaultOrganMarginMm);
  ASSERT_FALSE(w.empty());
  bool near_urethra = false;
  for (const TargetWarning& s : w) near_urethra |= warningText(s).find("urethra") != std::string::npos;
  EXPECT_TRUE(near_urethra) << warningText(w.front());
}

TEST(OrganProximity, CheckTargetsAgreesWithEachTargetsOwnPlan) {
  Phantom p = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  p.targets.push_back({40, "", 40.0, 9.0, 0.0, false});   // at the urethra
  p.targets.push_back({41, "", 500.0, 0.0, 0.0, false});  // outside the tissue: left out
  const NeedleModel model(p.scene);
  const std::map<int, TargetCheck> checks = checkTargets(p, model, kDefaultOrganMarginMm);
  EXPECT_EQ(checks.size(), 13u);
  EXPECT_FALSE(checks.contains(41));
  for (const Target& t : p.targets) {
    if (t.id == 41) continue;
    const TargetPlan plan = planTarget(model, t);
    const TargetCheck& c = checks.at(t.id);
    EXPECT_NEAR(c.y_entry_mm, plan.y_entry_mm, 1e-6) << t.id;
    EXPECT_EQ(c.hole, templateHole(p.scene.needle_template, c.y_entry_mm));
    EXPECT_EQ(c.warnings, targetWarnings(p, t, plannedTipPath(plan), kDefaultOrganMarginMm)) << t.id;
  }
  EXPECT_FALSE(checks.at(40).warnings.empty());
  EXPECT_EQ(checks.at(9).hole.row, 0);  // target 9 enters at −1.02 mm: row 0, between holes
}

}  // namespace
}  // namespace needlelab
