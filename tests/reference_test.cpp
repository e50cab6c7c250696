// The path-traced reference against closed forms, with honest standard errors; the error
// metric against solutions whose error is known.

#include "solver/reference.h"

#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>

#include <cmath>

#include "io/reference_io.h"
#include "io/scene_reader.h"
#include "io/solution_error.h"
#include "io/solution_writer.h"
#include "solver/form_factor.h"
#include "solver/ray_caster.h"
#include "solver/solver.h"
#include "tests/support.h"

namespace hrad {
namespace {

// Every point within 4 standard errors of the exact value, and between 90% and 99% of them
// within 2 (a Gaussian puts 95.4% there): the errors are neither too small nor too large.
template <typename Exact>
void expect_honest(const std::vector<ReferencePoint>& points, Exact exact) {
  int within_two = 0, counted = 0;
  for (const ReferencePoint& p : points) {
    const double value = exact(p), se = p.standard_error.g;
    ASSERT_GT(se, 0);
    ASSERT_LT(std::fabs(p.radiosity.g - value), 4 * se) << "at patch " << p.patch;
    within_two += std::fabs(p.radiosity.g - value) < 2 * se;
    ++counted;
  }
  const double fraction = static_cast<double>(within_two) / counted;
  EXPECT_GT(fraction, 0.90);
  EXPECT_LT(fraction, 0.99);
}

TEST(Reference, FurnaceGivesEOverOneMinusRho) {
  std::vector<test::TestFace> faces;
  for (const Polygon& p : test::cube_faces(1)) faces.push_back({p, {0.6, 0.6, 0.6}, {1, 1, 1}});
  Scene scene = test::make_scene(faces, true);
  RayCaster caster(scene);
  const auto points = reference_radiosity(scene, caster, {.points = 400, .paths = 512, .seed = 3});
  ASSERT_EQ(points.size(), 400u);
  expect_honest(points, [](const ReferencePoint&) { return 1 / (1 - 0.6); });
}

TEST(Reference, SquareEmitterOverAFloor) {
  // Floor rho 0.5 under a unit emitter at height 1, nothing else reflecting: B = 0.5 E F(x, light).
  Scene scene = test::make_scene({{test::rectangle(2, 0, -2, 2, -2, 2), {0.5, 0.5, 0.5}, {}},
                                  {test::rectangle(2, 1, -0.5, 0.5, -0.5, 0.5, true), {}, {1, 1, 1}}},
                                 true);
  RayCaster caster(scene);
  auto points = reference_radiosity(scene, caster, {.points = 600, .paths = 1024, .seed = 5});
  std::erase_if(points, [](const ReferencePoint& p) { return p.patch != 0; });
  ASSERT_GT(points.size(), 400u);
  const Surface& light = scene.patches[1];
  expect_honest(points, [&](const ReferencePoint& p) { return 0.5 * point_to_polygon(p.position, p.normal, light); });
}

TEST(Reference, ReproducibleForASeed) {
  Scene scene = test::cornell_box();
  RayCaster caster(scene);
  const auto a = reference_radiosity(scene, caster, {.points = 50, .paths = 8, .seed = 9});
  const auto b = reference_radiosity(scene, caster, {.points = 50, .paths = 8, .seed = 9});
  for (size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].radiosity.g, b[k].radiosity.g);
}

}  // namespace
}  // namespace hrad

namespace hrad {
namespace {

// A solution whose error is known: its leaves' radiosity is 1.1 everywhere, the reference's 1.
class KnownError : public testing::Test {
 protected:
  void SetUp() override {
    scene_ = test::make_scene({{test::rectangle(2, 0, 0, 1, 0, 1), {0.5, 0.5, 0.5}, {}},
                               {test::rectangle(2, 0, 1, 2, 0, 1), {0.3, 0.3, 0.3}, {}},
                               {test::rectangle(2, 1, 0, 2, 0, 1, true), {}, {1, 1, 1}}},
                              true);
    RayCaster caster(scene_);
    SolveOptions o;
    o.oracle = "uniform";
    o.target_elements = 64;
    solution_ = solve(scene_, caster, o);
    leaves_ = leaves_grid(scene_, solution_);
    for (vtkDataArray* b :
         {leaves_->GetCellData()->GetArray("radiosity"), leaves_->GetPointData()->GetArray("radiosity")})
      for (vtkIdType k = 0; k < b->GetNumberOfTuples(); ++k) b->SetTuple3(k, 1.1, 1.1, 1.1);
  }
  // Reference points at the centroids of patch 0 and 1 leaves, radiosity 1 plus alternately
  // +noise and -noise, with that standard error.
  std::vector<ReferencePoint> reference(double noise) const {
    std::vector<ReferencePoint> points;
    vtkDataArray* patch = leaves_->GetCellData()->GetArray("patch_id");
    for (vtkIdType c = 0; c < leaves_->GetNumberOfCells(); ++c) {
      const int p = static_cast<int>(patch->GetComponent(c, 0));
      if (p > 1) continue;
      for (int sign : {1, -1}) {
        ReferencePoint r;
        r.patch = p;
        const Element& el =
            solution_.hierarchy
                .elements[static_cast<int>(leaves_->GetCellData()->GetArray("element_id")->GetComponent(c, 0))];
        r.position = el.surface.centroid;
        r.normal = el.surface.normal;
        const double n = sign * noise;
        r.radiosity = Rgb{1 + n, 1 + n, 1 + n};
        r.standard_error = Rgb{noise, noise, noise};
        points.push_back(r);
      }
    }
    return points;
  }
  Scene scene_;
  Solution solution_;
  vtkSmartPointer<vtkUnstructuredGrid> leaves_;
};

TEST_F(KnownError, TenPercentTooBrightIsTenPercentBiasAndRms) {
  const SolutionError e = solution_error(leaves_, reference(0));
  EXPECT_EQ(e.located, e.points);
  EXPECT_NEAR(e.flat.bias, 0.1, 1e-9);
  EXPECT_NEAR(e.flat.rms, 0.1, 1e-9);
  EXPECT_NEAR(e.gouraud.rms, 0.1, 1e-9);
  EXPECT_NEAR(e.linear.rms, 0.1, 1e-9);  // a constant field has no gradient
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(e.flat_channels[c].rms, 0.1, 1e-9);
  ASSERT_EQ(e.flat_by_face.size(), 2u);
  EXPECT_NEAR(e.flat_by_face.at(1).bias, 0.1, 1e-9);
}

TEST_F(KnownError, TheReferencesNoiseIsSubtracted) {
  const double noise = 0.002;
  const SolutionError e = solution_error(leaves_, reference(noise));
  EXPECT_NEAR(e.flat.rms, 0.1, 1e-9);  // noise^2 removed: the error is the solution's, not the reference's
  EXPECT_NEAR(e.flat.bias, 0.1, 1e-9);
}

// A hot spot holds most of the error in one point: it is named, with its share of the squared
// error and the rms of the other points (those are 10% too bright; it, 11 times).
TEST_F(KnownError, ThePointWithTheLargestErrorIsNamedWithItsShare) {
  std::vector<ReferencePoint> points = reference(0);
  const int hot = 3;
  points[hot].radiosity = Rgb{0.1, 0.1, 0.1};
  const SolutionError e = solution_error(leaves_, points);
  const double n = static_cast<double>(points.size());
  for (const ErrorMeasures* m : {&e.flat, &e.gouraud, &e.linear}) {
    EXPECT_EQ(m->largest_point, hot);
    EXPECT_NEAR(m->largest_share, 1.0 / (1 + 0.01 * (n - 1)), 1e-9);
    EXPECT_NEAR(m->rms_without_largest, 0.1, 1e-9);
  }
  EXPECT_GT(e.flat.rms, 1.5 * e.flat.rms_without_largest);
}

TEST_F(KnownError, AnExactlySolvedEmitterLeavesTheErrorUnchanged) {
  // Points on the emitter (patch 2) where the solution is exact: under the old metric they
  // raised the mean that normalises the error, and so lowered it.
  std::vector<ReferencePoint> points = reference(0);
  const SolutionError before = solution_error(leaves_, points);
  vtkDataArray* patch = leaves_->GetCellData()->GetArray("patch_id");
  vtkDataArray* element = leaves_->GetCellData()->GetArray("element_id");
  for (vtkIdType c = 0; c < leaves_->GetNumberOfCells(); ++c) {
    if (patch->GetComponent(c, 0) != 2) continue;
    const Element& el = solution_.hierarchy.elements[static_cast<int>(element->GetComponent(c, 0))];
    ReferencePoint r;
    r.patch = 2;
    r.position = el.surface.centroid;
    r.normal = el.surface.normal;
    r.radiosity = Rgb{1.1, 1.1, 1.1};  // what the solution has there
    points.push_back(r);
  }
  const SolutionError after = solution_error(leaves_, points);
  EXPECT_GT(after.emitter_points, 0);
  EXPECT_EQ(after.reflecting_points, before.reflecting_points);
  EXPECT_DOUBLE_EQ(after.flat.rms, before.flat.rms);
  EXPECT_DOUBLE_EQ(after.gouraud.rms, before.gouraud.rms);
  EXPECT_DOUBLE_EQ(after.linear.rms, before.linear.rms);
  EXPECT_DOUBLE_EQ(after.flat.bias, before.flat.bias);
  EXPECT_NEAR(after.emitters.rms, 0, 1e-12);
  EXPECT_FALSE(after.flat_by_face.count(2));
}

TEST_F(KnownError, PointsNoLightReachesAreReportedApart) {
  std::vector<ReferencePoint> points = reference(0);
  const SolutionError before = solution_error(leaves_, points);
  ReferencePoint dark = points.front();
  dark.radiosity = dark.standard_error = Rgb{};
  points.push_back(dark);
  const SolutionError after = solution_error(leaves_, points);
  EXPECT_EQ(after.unreached_points, 1);
  EXPECT_DOUBLE_EQ(after.flat.rms, before.flat.rms);
  EXPECT_NEAR(after.unreached_leak, 1.1, 1e-9);  // the solution's 1.1 where the reference's mean is 1
}

TEST(ReferenceFile, RoundTrip) {
  Scene scene = test::cornell_box();
  RayCaster caster(scene);
  const auto points = reference_radiosity(scene, caster, {.points = 30, .paths = 4, .seed = 2});
  test::TempDir dir;
  write_reference_vtp(points, dir.path() / "ref.vtp");
  const auto back = read_reference_vtp(dir.path() / "ref.vtp");
  ASSERT_EQ(back.size(), points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    EXPECT_EQ(back[k].patch, points[k].patch);
    EXPECT_EQ(back[k].radiosity.b, points[k].radiosity.b);
    EXPECT_EQ(back[k].standard_error.g, points[k].standard_error.g);
    EXPECT_EQ(back[k].position.x, points[k].position.x);
  }
}

TEST(ErrorMetric, MatchesByFaceAndCountsPointsWhereContactsCutTheFaceAwayApart) {
  // The reference of the whole box, the solution of the box cut at its contacts: the patches
  // differ, the faces do not. Points under the blocks and above the light are in no leaf.
  SceneBuildOptions whole_options;
  whole_options.contacts.cut = false;
  const Scene whole = read_scene("cornell_box", whole_options);
  const Scene cut = test::cornell_box();
  RayCaster whole_caster(whole), cut_caster(cut);
  const auto reference = reference_radiosity(whole, whole_caster, {.points = 2000, .paths = 16, .seed = 3});
  SolveOptions o;
  o.oracle = "none";
  const auto leaves = leaves_grid(cut, solve(cut, cut_caster, o));
  const SolutionError e = solution_error(leaves, reference);
  EXPECT_EQ(e.located + e.outside_points, e.points);
  // Stratified area-uniform points: their share of the area left out, 3.6%.
  const double expected = e.points * cut.contacts.hidden_area / whole.total_area;
  EXPECT_NEAR(e.outside_points, expected, 0.2 * expected);
  // What no light reaches is what was left out: only a few dark points that 16 paths missed.
  EXPECT_LT(e.unreached_points, 0.1 * expected);
  EXPECT_EQ(e.flat_by_face.size(), 15u);  // every face but the light
}

}  // namespace
}  // namespace hrad
