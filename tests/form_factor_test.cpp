// Form factors against closed forms (Howell's catalogue) and the identities every form factor
// obeys: reciprocity and row sums of one in a closed enclosure.

#include "solver/form_factor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>

#include "solver/link.h"
#include "solver/random.h"
#include "solver/ray_caster.h"
#include "solver/sampling.h"
#include "solver/solver.h"
#include "tests/closed_forms.h"
#include "tests/support.h"

namespace hrad {
namespace {

using std::atan;
using std::log;
using std::sqrt;
using std::numbers::pi;
using test::parallel_rectangles;
using test::perpendicular_rectangles;
using test::point_to_corner_rectangle;
using test::rectangle;

// Numbers uniform in [-1, 1) and directions uniform in a cube's, from one stream.
struct RandomVectors {
  RandomStream rng;
  double uniform() { return 2 * rng.next() - 1; }
  Vec3 unit() {
    const Vec3 v{uniform(), uniform(), uniform()};
    return v / length(v);
  }
};

TEST(PointKernel, FacingPointsAndBackFaces) {
  Vec3 up{0, 0, 1}, down{0, 0, -1};
  EXPECT_DOUBLE_EQ(point_kernel({0, 0, 0}, up, {0, 0, 2}, down), 1 / (pi * 4));
  EXPECT_EQ(point_kernel({0, 0, 0}, up, {0, 0, 2}, up), 0);      // receiver sees the source's back
  EXPECT_EQ(point_kernel({0, 0, 0}, down, {0, 0, 2}, down), 0);  // source behind the receiver
  // cos 45 * cos 45 / (pi r^2), r^2 = 2
  EXPECT_NEAR(point_kernel({0, 0, 0}, up, {1, 0, 1}, down), 0.5 / (pi * 2), 1e-15);
}

TEST(PointToPolygon, MatchesParallelRectangleClosedForm) {
  for (auto [a, b, c] : {std::tuple{1.0, 1.0, 1.0}, {2.0, 0.5, 1.0}, {0.1, 3.0, 0.7}, {5.0, 5.0, 0.01}}) {
    Surface r = make_surface(rectangle(2, c, 0, a, 0, b, true));  // faces down towards the origin
    EXPECT_NEAR(point_to_polygon({0, 0, 0}, {0, 0, 1}, r), point_to_corner_rectangle(a, b, c), 1e-9)
        << a << " " << b << " " << c;
  }
  // A point under the middle sees four corner rectangles.
  Surface centred = make_surface(rectangle(2, 1, -1, 1, -2, 2, true));
  EXPECT_NEAR(point_to_polygon({0, 0, 0}, {0, 0, 1}, centred), 4 * point_to_corner_rectangle(1, 2, 1), 1e-9);
}

TEST(PointToPolygon, ZeroFromBehindAndBelow) {
  Surface facing_up = make_surface(rectangle(2, 1, 0, 1, 0, 1));
  EXPECT_EQ(point_to_polygon({0, 0, 0}, {0, 0, 1}, facing_up), 0);  // the back of the polygon
  Surface below = make_surface(rectangle(2, -1, 0, 1, 0, 1));
  EXPECT_EQ(point_to_polygon({0, 0, 0}, {0, 0, 1}, below), 0);  // under the tangent plane
}

// Inside a closed box, whatever the normal, the hemisphere is covered exactly once: this
// exercises the clipping of faces that straddle the tangent plane.
TEST(PointToPolygon, SumsToOneInsideAClosedBoxForAnyNormal) {
  std::vector<Surface> faces;
  for (const Polygon& p : test::cube_faces(1)) faces.push_back(make_surface(p));
  RandomStream rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    Vec3 x{0.05 + 0.9 * rng.next(), 0.05 + 0.9 * rng.next(), 0.05 + 0.9 * rng.next()};
    double z = 2 * rng.next() - 1, phi = 2 * pi * rng.next(), s = sqrt(1 - z * z);
    Vec3 n{s * std::cos(phi), s * std::sin(phi), z};
    double sum = 0;
    for (const Surface& f : faces) sum += point_to_polygon(x, n, f);
    EXPECT_NEAR(sum, 1, 1e-9);
  }
}

struct McCase {
  FormFactorMethod method;
  const char* name;
  friend void PrintTo(const McCase& c, std::ostream* os) { *os << c.name; }
};

class FormFactorMonteCarlo : public testing::TestWithParam<McCase> {};

// Each Monte Carlo check: within 4 of the estimator's own standard errors, and that standard
// error small enough for the check to mean something.
void expect_within_4_sigma(const FormFactorEstimate& e, double exact, double max_relative_error) {
  EXPECT_NEAR(e.value, exact, 4 * e.standard_error) << "standard error " << e.standard_error;
  EXPECT_LT(e.standard_error, max_relative_error * exact);
}

TEST_P(FormFactorMonteCarlo, ParallelSquares) {
  Surface lower = make_surface(rectangle(2, 0, 0, 1, 0, 1));
  Surface upper = make_surface(rectangle(2, 1, 0, 1, 0, 1, true));
  auto e = estimate_form_factor(lower, upper, 20000, 7, nullptr, GetParam().method);
  expect_within_4_sigma(e, parallel_rectangles(1, 1, 1), 0.01);
  EXPECT_EQ(e.visible, e.samples);
}

TEST_P(FormFactorMonteCarlo, PerpendicularRectanglesSharingAnEdge) {
  // Floor w x l (x in [0,w], y in [0,l]) and wall h x l at x = 0 above it.
  const double w = 1, h = 2, l = 1.5;
  Surface floor = make_surface(rectangle(2, 0, 0, w, 0, l));
  Surface wall = make_surface(rectangle(0, 0, 0, l, 0, h));
  auto e = estimate_form_factor(floor, wall, 40000, 11, nullptr, GetParam().method);
  // Point pairs next to the shared edge have infinite variance: their sample error is erratic.
  const bool pairs = GetParam().method == FormFactorMethod::point_pairs;
  expect_within_4_sigma(e, perpendicular_rectangles(w, h, l), pairs ? 0.04 : 0.02);
}

TEST(UnoccludedFormFactor, PerpendicularRectanglesSharingAnEdge) {
  const double w = 1, h = 2, l = 1.5;
  const Surface floor = make_surface(rectangle(2, 0, 0, w, 0, l));
  const Surface wall = make_surface(rectangle(0, 0, 0, l, 0, h));
  const double exact = perpendicular_rectangles(w, h, l);
  EXPECT_NEAR(unoccluded_form_factor(floor, wall, 1e-3).value, exact, 1e-3 * exact);
  EXPECT_NEAR(unoccluded_form_factor(floor, wall, 1e-2).value, exact, 1e-2 * exact);
}

// Far from both ends' sizes, one kernel evaluation at the centroids: parallel squares 25 to 100
// sides apart within 0.15% of the closed form (0.11% at 25); tilted, against the exact inner
// integral.
TEST(UnoccludedFormFactor, FarApartOneKernelEvaluation) {
  for (double c : {25.0, 50.0, 100.0}) {
    const Surface a = make_surface(rectangle(2, 0, 0, 1, 0, 1));
    const Surface b = make_surface(rectangle(2, c, 0, 1, 0, 1, true));
    const auto f = unoccluded_form_factor(a, b, 1e-2);
    EXPECT_EQ(f.evaluations, 1);
    EXPECT_NEAR(f.value, parallel_rectangles(1, 1, c), 1.5e-3 * parallel_rectangles(1, 1, c)) << c;
  }
  const Surface a = make_surface(rectangle(2, 0, 0, 1, 0, 1));
  const Surface tilted = make_surface(make_quad({30, 0, 40}, {30, 1, 40}, {30.6, 1, 39.2}, {30.6, 0, 39.2}));
  const double exact = point_to_polygon(a.centroid, a.normal, tilted);
  EXPECT_NEAR(unoccluded_form_factor(a, tilted, 1e-2).value, exact, 5e-3 * exact);
}

// A few of a receiver's sizes from a source, F(x, S_j) is smooth across the receiver, and a rule
// exact for cubics (2 x 2 Gauss points on a quad) or quadratics (three points in a triangle)
// is within a twentieth of a per cent where the centroid alone is not within the tolerance's
// quarter: a skewed quad and a triangle at right angles to the source, their centroids about
// one radius above its plane and seven from its edge. The centroid reads 0.6-0.8% high, the
// quad's four quarters' centroids 0.6%, the rules 0.005%.
TEST(UnoccludedFormFactor, ReceiversAFewSizesAwayTakeAFewPoints) {
  const Surface source = make_surface(rectangle(2, 0, -1, 1, -1, 1));
  const Surface quad =
      make_surface(make_quad({2.3, -0.1, 0.3}, {2.3, 0.08, 0.32}, {2.3, 0.12, 0.09}, {2.3, -0.1, 0.1}));
  const Surface triangle = make_surface(make_triangle({2.3, 0.0, 0.32}, {2.3, 0.12, 0.09}, {2.3, -0.1, 0.1}));
  for (const Surface* receiver : {&quad, &triangle}) {
    ASSERT_GT(dot(receiver->normal, source.centroid - receiver->centroid), 0);  // they face each other
    const double exact = unoccluded_form_factor(*receiver, source, 1e-7, 10).value;
    const double one_sample = point_to_polygon(receiver->centroid, receiver->normal, source);
    const auto f = unoccluded_form_factor(*receiver, source, 3e-2);
    EXPECT_EQ(f.evaluations, receiver->shape.count);
    EXPECT_GT(one_sample / exact - 1, 4e-3);
    EXPECT_NEAR(f.value, exact, 5e-4 * exact);
  }
}

// Over a quad source a few of its sizes away, the 2 x 2 Gauss rule on the kernel: a skewed
// source 4.7 to 10 of its radii from a small tilted receiver, within 0.02% of the exact inner
// integral, where the kernel at the source's centroid is 0.13-0.66% off.
TEST(UnoccludedFormFactor, ASourceAFewSizesAwayTakesGaussPoints) {
  const Surface source = make_surface(make_quad({-1, -1, 0}, {1.3, -0.8, 0}, {0.9, 1.2, 0}, {-1.1, 0.8, 0}));
  for (double d : {7.0, 10.0, 15.0}) {
    const Vec3 centre{d * 0.6, 0.3, d * 0.8}, a{0.8, 0, -0.6}, b{0, 1, 0};
    const double e = 1e-3;  // the receiver's half size: far by its own radius
    const Surface receiver = make_surface(
        make_quad(centre - a * e - b * e, centre - a * e + b * e, centre + a * e + b * e, centre + a * e - b * e));
    const double exact = point_to_polygon(receiver.centroid, receiver.normal, source);
    const double centroid_kernel =
        point_kernel(receiver.centroid, receiver.normal, source.centroid, source.normal) * source.area;
    const auto f = unoccluded_form_factor(receiver, source, 3e-2);
    ASSERT_GT(std::fabs(centroid_kernel / exact - 1), 1e-3) << d;
    EXPECT_EQ(f.evaluations, 1);
    EXPECT_NEAR(f.value, exact, 2e-4 * exact) << d;
  }
}

// A source seen at a grazing angle, or from near its plane, but wholly in front of the point and
// above its horizon, takes a rule where its bounds, tightened by the grazing factor, allow.
// Over random quads (skewed too), at distances of 1.5 to 41.5 radii, with normals whose cosine
// to the source is up to 1.5 times the grazing test's bound: within 0.73 of the tolerance, the
// worst where the point is near the source's plane as well, and a Gauss rule's (the centroid's
// reached 0.95 just beyond the grazing test before); without the grazing factor, 1.79. Asserted
// within the tolerance, and some of them by a rule. Then a wall's element at a floor's level seen from the floor far
// away, as a Cornell box's floor leaves see the walls.
TEST(InnerIntegral, AGrazingSourceWhollyAboveTheHorizonTakesARule) {
  RandomVectors random{RandomStream(5)};
  RandomStream& rng = random.rng;
  auto uniform = [&] { return random.uniform(); };
  auto unit = [&] { return random.unit(); };
  const double tolerance = 3e-2;
  double worst = 0;
  int admitted = 0, by_rule = 0;
  for (int i = 0; i < 300000; ++i) {
    const Vec3 a = unit();
    Vec3 b = unit();
    b = normalize(b - a * dot(a, b));
    const double skew = 0.3 * uniform();
    const Surface s = make_surface(
        make_quad(a * -0.5 + b * -0.5, a * (0.5 + skew) + b * -0.5, a * 0.5 + b * (0.5 - skew), a * -0.5 + b * 0.5));
    Vec3 towards = unit();
    if (dot(towards, s.normal) <= 0) towards = towards * -1.0;
    if (i % 3 == 0) towards = normalize(towards - s.normal * (dot(towards, s.normal) * (1 - 0.2 * rng.next())));
    const double r = rng.next();
    const Vec3 x = towards * (s.radius * (1.5 + 40 * r * r));
    const Vec3 between = s.centroid - x;
    const double distance = length(between), reach = s.radius / distance;
    const Vec3 any = unit();
    const Vec3 across = normalize(any - towards * dot(towards, any));  // at right angles to towards
    const double lift = 1.5 * rng.next() * reach;  // cos_x, up to 1.5 times the grazing test's bound
    const Vec3 nx = i % 3 == 1 ? unit() : normalize(across * std::sqrt(1 - lift * lift) - towards * lift);
    const double cos_x = dot(nx, between) / distance, cos_s = -dot(s.normal, between) / distance;
    if (!(cos_x <= reach || cos_s <= reach) || !(cos_x > 0 && cos_s > 0)) continue;
    if (!std::all_of(s.shape.vertex.begin(), s.shape.vertex.end(), [&](const Vec3& v) { return dot(nx, v - x) >= 0; }))
      continue;
    const double exact = point_to_polygon(x, nx, s);
    if (!(exact > 0)) continue;
    const double value = inner_integral(x, nx, 0, s, between, distance, tolerance);
    ++admitted, by_rule += value != exact;
    worst = std::max(worst, std::fabs(value / exact - 1) / tolerance);
  }
  std::printf("measured: %d grazing points, %d by a rule, within %.2f of the tolerance\n", admitted, by_rule, worst);
  EXPECT_GT(by_rule, admitted / 5);
  EXPECT_LT(worst, 1.0);

  const Surface wall = make_surface(rectangle(0, 0, 0, 10, 0, 10));  // x = 0, its lowest edge at the floor's level
  const Vec3 floor_point{400, 0, 5}, up{0, 1, 0};
  ASSERT_GT(dot(wall.normal, floor_point - wall.centroid), 0);  // it faces the point
  const double exact = point_to_polygon(floor_point, up, wall);
  const double value = inner_integral(floor_point, up, wall, tolerance);
  EXPECT_NE(value, exact);
  EXPECT_NEAR(value, exact, 5e-3 * exact);
}

// F(x, S_j) across an element E from its quadratic, where smooth_across holds, against the
// exact inner integral at points of E, over random pairs of quads (skewed too) and triangles,
// turned every way and at any distance: within the tolerance of the mean over E's points.
// Without its second-order terms the quadratic errs beyond it.
TEST(QuadraticFormFactor, WithinTheToleranceWhereSmooth) {
  RandomVectors random{RandomStream(11)};
  RandomStream& rng = random.rng;
  auto uniform = [&] { return random.uniform(); };
  auto unit = [&] { return random.unit(); };
  auto polygon = [&](const Vec3& centre, double size) {
    const Vec3 a = unit(), b = normalize(cross(a, unit()));
    const double skew = 0.3 * uniform();
    if (rng.next() < 0.3) return make_triangle(centre - a * size, centre + a * size, centre + b * size);
    return make_quad(centre + (a * -1.0 + b * -1.0) * size, centre + (a * (1 + skew) + b * -1.0) * size,
                     centre + (a + b * (1 - skew)) * size, centre + (a * -1.0 + b) * size);
  };
  for (const double tolerance : {1e-2, 3e-2}) {
    double worst = 0, worst_linear = 0;
    int smooth = 0;
    for (int i = 0; i < 200000 && smooth < 4000; ++i) {
      const Surface e = make_surface(polygon({0, 0, 0}, 1));
      const double r = rng.next();
      const Surface source = make_surface(polygon(unit() * (4 + 60 * r * r), 0.2 + 4 * rng.next()));
      if (!smooth_across(e, source, tolerance)) continue;
      ++smooth;
      const PlaneAxes axes = plane_axes(e);
      const Monomials q = quadratic_form_factor(e, source, axes);
      const AreaMap map = make_area_map(e.shape);
      std::vector<std::pair<double, double>> values;  // exact, quadratic
      double mean = 0, error = 0, linear = 0;
      for (int k = 0; k < 16; ++k) {
        const Vec3 x = sample_point(map, rng.next(), rng.next());
        const Monomials m = monomials(x - e.centroid, axes);
        double value = 0, first_order = 0;
        for (int j = 0; j < 6; ++j) value += q[j] * m[j], first_order += j < 3 ? q[j] * m[j] : 0;
        const double exact = point_to_polygon(x, e.normal, source);
        mean += exact / 16;
        error = std::max(error, std::fabs(value - exact));
        linear = std::max(linear, std::fabs(first_order - exact));
      }
      worst = std::max(worst, error / mean / tolerance);
      worst_linear = std::max(worst_linear, linear / mean / tolerance);
    }
    std::printf("measured: at a tolerance of %g, %d smooth pairs, within %.2f of it; to first order, %.2f\n", tolerance,
                smooth, worst, worst_linear);
    EXPECT_GT(smooth, 1000);
    EXPECT_LT(worst, 1.0);
    EXPECT_GT(worst_linear, 1.0);
  }
}

// A quadratic moved to another origin is the same function there, and moments moved to
// another origin are the moments about it: what the gathering pushes down and pulls up through
// the quadtree for the links smooth at an end (rows.h), checked against direct sums.
TEST(QuadraticFormFactor, MovedToAnotherOriginQuadraticsAndMomentsAgree) {
  RandomVectors random{RandomStream(13)};
  const PlaneAxes axes{{1, 0, 0}, {0, 1, 0}};
  for (int trial = 0; trial < 100; ++trial) {
    std::array<double, 6> c;
    for (double& coefficient : c) coefficient = random.uniform();
    const Vec3 origin{random.uniform(), random.uniform(), 0};
    const std::array<double, 6> moved = quadratic_about(c, origin.x, origin.y);
    std::array<double, 6> moments{}, moments_at_origin{};
    for (int k = 0; k < 20; ++k) {
      const Vec3 x{random.uniform(), random.uniform(), 0};
      EXPECT_NEAR(quadratic_at(moved, monomials(x - origin, axes)), quadratic_at(c, monomials(x, axes)), 1e-12);
      const double weight = random.uniform();
      const Monomials about_origin = monomials(x - origin, axes), about_zero = monomials(x, axes);
      for (int j = 0; j < 6; ++j)
        moments_at_origin[j] += weight * about_origin[j], moments[j] += weight * about_zero[j];
    }
    const std::array<double, 6> pulled = moments_about(moments_at_origin, origin.x, origin.y);
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(pulled[j], moments[j], 1e-12) << j;
  }
}

// A small receiver tilted to a large source's plane and just above it (9 mm, where its own
// radius is 24 mm and the source's nearest point 320 mm away): F(x, S_j) is proportional to the
// height, which varies across the receiver by a half of itself, so one sample is not enough
// however far the source. Read 3.1% low with the far rule on distance alone; the ceiling's
// leaves above the Cornell box's tilted tall block, 3.5%.
TEST(UnoccludedFormFactor, AReceiverJustAboveATiltedSourcesPlaneIsNotFar) {
  const Surface source = make_surface(rectangle(2, 0, -130, 130, -130, 130));
  const double tilt = 17.5 * std::numbers::pi / 180, half = 17;
  const Vec3 centre{460, 0, 9}, across{std::cos(tilt), 0, -std::sin(tilt)}, along{0, 1, 0};
  const Surface receiver =
      make_surface(make_quad(centre - across * half - along * half, centre - across * half + along * half,
                             centre + across * half + along * half, centre + across * half - along * half));
  ASSERT_GT(dot(receiver.normal, source.centroid - receiver.centroid), 0);  // they face each other
  const double exact = unoccluded_form_factor(receiver, source, 1e-6, 9).value;
  const auto f = unoccluded_form_factor(receiver, source, 3e-2);
  EXPECT_GT(f.evaluations, 1);
  EXPECT_NEAR(f.value, exact, 5e-3 * exact) << f.evaluations << " evaluations";
}

// Two small facing pieces of a chair in RenderPark's office (10 mm across, their planes 46 degrees
// apart, meeting along a seam), the receiver cut by the source's plane. With the error bounded
// per unit of area the cubature split every cell along the seam, and the cut's slivers, whose
// cells differ by rounding alone, down to the deepest level: 3,615 evaluations. Bounded over
// the whole receiver, the cells that differ most split first: a few hundred, within the
// tolerance.
TEST(UnoccludedFormFactor, AContactTakesAFewHundredEvaluations) {
  const Surface receiver = make_surface(make_quad({-1.5358441932202662, 1.6544644610179244, -0.58644299151020129},
                                                  {-1.5400278635854745, 1.6544644610179244, -0.60205666187541906},
                                                  {-1.54719147644009, 1.6594198861132081, -0.60013717759615282},
                                                  {-1.5440650858955267, 1.6594198861132081, -0.58846932923943462}));
  const Surface source = make_surface(make_quad({-1.5417094995080514, 1.6594198861132081, -0.59254932454414277},
                                                {-1.5358441932202676, 1.6544644610179244, -0.58644299151018608},
                                                {-1.551457863585485, 1.6544644610179244, -0.58225932114494161},
                                                {-1.5533773478647668, 1.6594198861132081, -0.58942293399955303}));
  const double exact = unoccluded_form_factor(receiver, source, 1e-5, 9).value;
  ASSERT_NEAR(exact, 0.09404, 1e-4);
  const auto f = unoccluded_form_factor(receiver, source, 3e-2);
  EXPECT_LT(f.evaluations, 600);
  EXPECT_NEAR(f.value, exact, 1e-2 * exact);
}

// Two facets of a chair in RenderPark's office folded against each other, half a millimetre
// apart, the receiver cut by the source's plane: the cubature converges after 650 evaluations
// (0.4% off). Within the solvers' budget it stops where the cells that differ most have been
// split: 266 evaluations, measured 0.8% off.
TEST(UnoccludedFormFactor, AFoldWithinTheSolversBudget) {
  const Surface receiver = make_surface(make_quad({-1.5616, 1.6154, -0.6200}, {-1.5559, 1.6154, -0.6215},
                                                  {-1.5526, 1.6242, -0.6206}, {-1.5611, 1.6242, -0.6183}));
  const Surface source =
      make_surface(make_triangle({-1.5556, 1.6154, -0.6207}, {-1.5644, 1.6154, -0.6190}, {-1.5637, 1.6188, -0.6190}));
  const double exact = unoccluded_form_factor(receiver, source, 1e-5, 9).value;
  const auto f = unoccluded_form_factor(receiver, source, 3e-2);
  const auto budgeted = unoccluded_form_factor(receiver, source, 3e-2, 6, solver_evaluations);
  std::printf("measured: F %.4f; %d evaluations, %.2f%% off; within the budget %d, %.2f%% off\n", exact, f.evaluations,
              100 * (f.value / exact - 1), budgeted.evaluations, 100 * (budgeted.value / exact - 1));
  EXPECT_GT(f.evaluations, 2 * solver_evaluations);
  EXPECT_LE(budgeted.evaluations, solver_evaluations + 64);
  EXPECT_NEAR(budgeted.value, exact, 3e-2 * exact);
}

// A floor reaching under the wall: only x in [0, w] sees it, and the first three levels of
// cells all have their centres behind the wall's plane (x < 0), which must not read as 0.
TEST(UnoccludedFormFactor, ReceiverCutByTheSourcesPlane) {
  const double w = 0.1, h = 2, l = 1.5;
  const Surface floor = make_surface(rectangle(2, 0, -1, w, 0, l));
  const Surface wall = make_surface(rectangle(0, 0, 0, l, 0, h));
  const double exact = perpendicular_rectangles(w, h, l) * w / (1 + w);  // F_ij is per unit area of the receiver
  const auto f = unoccluded_form_factor(floor, wall, 1e-2);
  EXPECT_NEAR(f.value, exact, 1e-2 * exact) << f.evaluations << " evaluations";  // measured 0.13%
}

TEST_P(FormFactorMonteCarlo, Reciprocity) {
  Surface a = make_surface(rectangle(2, 0, 0, 2, 0, 1));
  Surface b = make_surface(make_triangle({0.5, 0.2, 1.5}, {2.5, 1.0, 0.8}, {0.0, 1.5, 0.9}));
  if (dot(b.normal, a.centroid - b.centroid) < 0)
    b = make_surface(make_triangle({0.5, 0.2, 1.5}, {0.0, 1.5, 0.9}, {2.5, 1.0, 0.8}));
  auto ab = estimate_form_factor(a, b, 40000, 3, nullptr, GetParam().method);
  auto ba = estimate_form_factor(b, a, 40000, 4, nullptr, GetParam().method);
  double sigma = std::hypot(a.area * ab.standard_error, b.area * ba.standard_error);
  EXPECT_NEAR(a.area * ab.value, b.area * ba.value, 4 * sigma);
  EXPECT_LT(sigma, 0.02 * a.area * ab.value);
}

// Row sums over the faces of an empty cube, with visibility: no line may be blocked (no
// self-hits), and the sum is one. Within 4 sigma only for point_to_polygon: next to the shared
// edges F(x,y) ~ 1/r^2 has infinite variance, so the point-pair estimate converges more slowly
// than its sample variance claims (error ~ N^-1/3); it is held to 3% instead.
double row_sum_error_bound(FormFactorMethod method, double sigma) {
  return method == FormFactorMethod::point_to_polygon ? 4 * sigma : 0.03;
}

TEST_P(FormFactorMonteCarlo, RowsSumToOneInAClosedBoxWithVisibility) {
  std::vector<test::TestFace> faces;
  for (const Polygon& p : test::cube_faces(2)) faces.push_back({p, {0.5, 0.5, 0.5}, {}});
  Scene scene = test::make_scene(faces);
  RayCaster caster(scene);
  const int samples = GetParam().method == FormFactorMethod::point_pairs ? 100000 : 20000;
  for (size_t i = 0; i < scene.patches.size(); ++i) {
    double sum = 0, variance = 0;
    for (size_t j = 0; j < scene.patches.size(); ++j) {
      if (i == j) continue;
      auto e = estimate_form_factor(scene.patches[i], scene.patches[j], samples, stream_key(1, i, j), &caster,
                                    GetParam().method);
      EXPECT_EQ(e.visible, e.samples) << "a face of an empty box hid another (self-hit)";
      sum += e.value;
      variance += e.standard_error * e.standard_error;
    }
    EXPECT_NEAR(sum, 1, row_sum_error_bound(GetParam().method, sqrt(variance))) << "face " << i;
    EXPECT_LT(sqrt(variance), 0.02);
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, FormFactorMonteCarlo,
                         testing::Values(McCase{FormFactorMethod::point_pairs, "point_pairs"},
                                         McCase{FormFactorMethod::point_to_polygon, "point_to_polygon"}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(FormFactorVisibility, ABlockerBetweenTwoSquaresHidesThem) {
  Scene scene = test::make_scene({{rectangle(2, 0, 0, 1, 0, 1), {0.5, 0.5, 0.5}, {}},
                                  {rectangle(2, 2, 0, 1, 0, 1, true), {0.5, 0.5, 0.5}, {}},
                                  {rectangle(2, 1, -5, 6, -5, 6), {0.5, 0.5, 0.5}, {}}},
                                 false, {.cut = false});  // the lower square sees only a back: left out
  RayCaster caster(scene);
  auto blocked = estimate_form_factor(scene.patches[0], scene.patches[1], 1000, 5, &caster);
  EXPECT_EQ(blocked.value, 0);
  EXPECT_EQ(blocked.visible, 0);
  auto free = estimate_form_factor(scene.patches[0], scene.patches[1], 1000, 5, nullptr);
  EXPECT_GT(free.value, 0);
}

// The row corrections' lines estimate the blocked part of F_ij without bias, in directions
// uniform in the source's solid angle where it is near (a unit square one side away) and to
// points uniform on its area where it is far (a 0.2 square two sides away): against the
// unoccluded form factor minus a tight point-pair estimate of the visible one, a blocker over
// half of the receiver between them.
TEST(BlockedLines, MatchPointPairsNearAndFar) {
  struct Case {
    double height, side;
  };
  for (const Case c : {Case{1, 1}, Case{2, 0.2}}) {
    const double low = 0.5 - c.side / 2, high = 0.5 + c.side / 2;
    Scene scene = test::make_scene({{rectangle(2, 0, 0, 1, 0, 1), {0.5, 0.5, 0.5}, {}},
                                    {rectangle(2, c.height, low, high, low, high, true), {0.5, 0.5, 0.5}, {}},
                                    {rectangle(2, c.height / 2, 0.5, 3, -2, 3), {0.5, 0.5, 0.5}, {}}},
                                   false, {.cut = false});
    RayCaster caster(scene);
    const Surface &receiver = scene.patches[0], &source = scene.patches[1];
    const double unoccluded = unoccluded_form_factor(receiver, source, 1e-6, 9).value;
    const auto visible = estimate_form_factor(receiver, source, 400000, 3, &caster);
    const int points = 20000;
    BlockedLines lines;
    lines.add(receiver, 0, blocked_points(receiver, 0, points, 7), source, 1, 7, 0);
    std::vector<double> blocked(1, 0);
    EXPECT_GT(lines.cast(caster, blocked), 0.9 * points);
    const double lines_error = unoccluded / (2 * std::sqrt(points));  // at most, per line a share of unoccluded
    const double expected = unoccluded - visible.value;
    ASSERT_GT(expected, 0.2 * unoccluded);  // the blocker hides a good part
    EXPECT_NEAR(blocked[0], expected, 4 * std::hypot(visible.standard_error, lines_error)) << c.height;
  }
}

TEST(FormFactorVisibility, SameKeySameEstimate) {
  Surface a = make_surface(rectangle(2, 0, 0, 1, 0, 1));
  Surface b = make_surface(rectangle(2, 1, 0, 1, 0, 1, true));
  auto e1 = estimate_form_factor(a, b, 10, 99, nullptr);
  auto e2 = estimate_form_factor(a, b, 10, 99, nullptr);
  auto e3 = estimate_form_factor(a, b, 10, 100, nullptr);
  EXPECT_EQ(e1.value, e2.value);
  EXPECT_NE(e1.value, e3.value);
}

}  // namespace
}  // namespace hrad

namespace hrad {
namespace {

// The measurement behind the solver's default (README, "Form factors"): the RMS error of a
// link's F_ij with the solver's 10 lines, over 200 seeds, for each method. Next to a shared
// edge the point pairs' variance is infinite; the exact inner integral is integrated without
// rays and only visibility is sampled. Where a blocker hides part of the source, the visible
// fraction is not weighted by the kernel, which biases it; the test bounds what that costs.
double rms_link_error(const Scene& scene, FormFactorMethod method, double exact) {
  RayCaster caster(scene);
  const Surface& r = scene.patches[0];
  const Surface& s = scene.patches[1];
  double sum2 = 0;
  const int seeds = 200;
  for (int seed = 1; seed <= seeds; ++seed) {
    Link link;
    set_transport(link, sample_link(r, 0, s, 1, 10, 1, seed, caster), r, s, scene.total_area, method, 1e-2);
    sum2 += (link.form_factor - exact) * (link.form_factor - exact);
  }
  return std::sqrt(sum2 / seeds) / exact;
}

TEST(FormFactorMethods, ErrorAtTheSolversLineCount) {
  Scene edge = test::make_scene({{rectangle(2, 0, 0, 1, 0, 1), {}, {}}, {rectangle(0, 0, 0, 1, 0, 1), {}, {}}});
  const double edge_exact = perpendicular_rectangles(1, 1, 1);
  const double edge_pairs = rms_link_error(edge, FormFactorMethod::point_pairs, edge_exact);
  const double edge_polygon = rms_link_error(edge, FormFactorMethod::point_to_polygon, edge_exact);

  // Unit squares 1 apart, a 0.5 x 1 blocker half-way over half of them.
  Scene blocked = test::make_scene({{rectangle(2, 0, 0, 1, 0, 1), {}, {}},
                                    {rectangle(2, 1, 0, 1, 0, 1, true), {}, {}},
                                    {rectangle(2, 0.5, 0.5, 1.5, -0.5, 1.5), {}, {}}});
  RayCaster caster(blocked);
  const double blocked_exact =
      estimate_form_factor(blocked.patches[0], blocked.patches[1], 2'000'000, 17, &caster).value;
  const double blocked_pairs = rms_link_error(blocked, FormFactorMethod::point_pairs, blocked_exact);
  const double blocked_polygon = rms_link_error(blocked, FormFactorMethod::point_to_polygon, blocked_exact);

  std::cout << "relative RMS error of F_ij with 10 lines: shared edge point_pairs " << edge_pairs
            << " point_to_polygon " << edge_polygon << "; half blocked point_pairs " << blocked_pairs
            << " point_to_polygon " << blocked_polygon << "\n";
  EXPECT_LT(edge_polygon, 0.01 * edge_pairs);
  EXPECT_LT(blocked_polygon, 1.25 * blocked_pairs);  // measured: about equal
}

TEST(LinkVisibility, NextToASharedEdgeItWeighsWhereTheFormFactorIs) {
  // A wall's bottom strip gathering from the floor it stands on, a block hiding part of the
  // floor. The kernel peaks at the shared edge, where the floor is in view; lines to area-uniform
  // floor points weighed by their kernel mostly see the far floor, and read the visible fraction
  // too low (0.758 against 0.830, without the solid-angle lines). Truth: cosine rays.
  std::vector<test::TestFace> faces = {{test::rectangle(1, 0, 0, 1, 0, 1), {0.5, 0.5, 0.5}, {}},
                                       {test::rectangle(2, 1, 0, 1, 0, 1, true), {0.5, 0.5, 0.5}, {}}};
  const double lo = 0.3, hi = 0.6;  // a closed box standing on the floor in front of the wall
  faces.push_back({test::rectangle(1, 0.4, lo, hi, lo, hi), {0.5, 0.5, 0.5}, {}});
  faces.push_back({test::rectangle(0, hi, 0, 0.4, lo, hi), {0.5, 0.5, 0.5}, {}});
  faces.push_back({test::rectangle(0, lo, 0, 0.4, lo, hi, true), {0.5, 0.5, 0.5}, {}});
  faces.push_back({test::rectangle(2, hi, lo, hi, 0, 0.4), {0.5, 0.5, 0.5}, {}});
  faces.push_back({test::rectangle(2, lo, lo, hi, 0, 0.4, true), {0.5, 0.5, 0.5}, {}});
  const Scene scene = test::make_scene(faces, false, {.cut = false});
  const RayCaster caster(scene);
  const Surface& floor = scene.patches[0];
  const Surface strip = make_surface(test::rectangle(2, 1, 0, 0.25, 0, 1, true), 1);  // the wall's bottom quarter
  RandomStream rng(5);
  double hits = 0;
  const int rays = 400000;
  for (int k = 0; k < rays; ++k) {
    const Vec3 x = sample_point(strip.shape, rng.next(), rng.next());
    const auto h = caster.closest_hit(x + strip.normal * 1e-6, cosine_direction(strip.normal, rng.next(), rng.next()));
    hits += h && h->patch == 0;
  }
  const double unoccluded = unoccluded_form_factor(strip, floor, 1e-5).value;
  const double exact = hits / rays / unoccluded;
  double mean = 0;
  const int seeds = 200;
  for (int seed = 0; seed < seeds; ++seed)
    mean += sample_link(strip, 1, floor, 0, 10, 1, seed, caster).visibility / seeds;
  EXPECT_LT(exact, 0.95);  // the block hides a good part
  EXPECT_NEAR(mean, exact, 0.01);
}

TEST(LinkVisibility, LinesThatAllMissAGapLookAgain) {
  // A floor under a light, seen only through a hole in a plate between them: about a sixth of
  // the pairs of points see each other. Ten lines then all miss the hole for 15% of the seeds,
  // and the link had F = 0 and no oracle value. The light's link into a floor element beside a
  // block, in the Cornell box, was such a link.
  std::vector<test::TestFace> faces = {{test::rectangle(1, 0, 0, 1, 0, 1), {0.5, 0.5, 0.5}, {}},
                                       {test::rectangle(1, 1, 0.4, 0.6, 0.4, 0.6, true), {0, 0, 0}, {1, 1, 1}}};
  const double lo = 0.4, hi = 0.6;  // the hole
  for (auto [u0, u1, v0, v1] :
       {std::array{-1.0, 2.0, -1.0, lo}, {-1.0, 2.0, hi, 2.0}, {-1.0, lo, lo, hi}, {hi, 2.0, lo, hi}})
    faces.push_back({test::rectangle(1, 0.5, u0, u1, v0, v1, true), {0.5, 0.5, 0.5}, {}});
  const Scene scene = test::make_scene(faces, false, {.cut = false});
  const RayCaster caster(scene);
  const Surface& floor = scene.patches[0];
  const Surface& light = scene.patches[1];
  ASSERT_NEAR(light.area, 0.04, 1e-12);
  const int seeds = 400;
  int hidden = 0, hidden_once = 0;
  double mean = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    const LinkSamples s = sample_link_looking_again(floor, 0, light, 1, 10, 1, seed, caster);
    hidden += s.visibility == 0;
    hidden_once += sample_link(floor, 0, light, 1, 10, 1, seed, caster).visibility == 0;
    mean += s.visibility / seeds;
  }
  EXPECT_GT(hidden_once, 40);  // measured 60: the scene is one that ten lines often miss
  EXPECT_LE(hidden, 1);
  EXPECT_GT(mean, 0.1);
  EXPECT_LT(mean, 0.3);
}

}  // namespace
// The cubature at the solver's tolerance on the pairs the row corrections integrate (each leaf
// and the source of each of its ancestors' links; TP on the Cornell box at 2,000 leaves),
// against the same cubature to 1e-6, whose far rule starts 2,000 radii away: the README's
// figures. Measured 0.041% by power and 0.70% at most, 3.8 evaluations a pair; without the far
// rule's tilt condition, 0.050% and 3.5% (a ceiling leaf above the tall block's tilted top);
// with the far rule at 5.8 radii (twice the tolerance), 0.21% and 4.8%, 2.8 evaluations.
TEST(UnoccludedFormFactor, TheRowCorrectionsPairsMatchATightCubature) {
  const Scene scene = test::cornell_box();
  RayCaster caster(scene);
  SolveOptions o;
  o.oracle = "tp";
  o.target_elements = 2000;
  o.correct_rows = false;
  const Solution s = solve(scene, caster, o);
  const Hierarchy& h = s.hierarchy;
  std::vector<std::vector<int>> sources(h.elements.size());
  for (const Link& l : s.links) sources[l.receiver].push_back(l.source);
  std::vector<std::pair<int, int>> pairs;
  for (int e = 0; e < static_cast<int>(h.elements.size()); ++e)
    if (h.elements[e].is_leaf())
      for (int a = h.elements[e].parent; a >= 0; a = h.elements[a].parent)
        for (int source : sources[a]) pairs.push_back({e, source});
  const size_t stride = std::max<size_t>(1, pairs.size() / 1000);
  double power = 0, error = 0, largest = 0;
  long evaluations = 0, count = 0;
  for (size_t k = 0; k < pairs.size(); k += stride, ++count) {
    const Surface &x = h.elements[pairs[k].first].surface, &source = h.elements[pairs[k].second].surface;
    const UnoccludedFormFactor f = unoccluded_form_factor(x, source, o.quadrature_tolerance);
    const double exact = unoccluded_form_factor(x, source, 1e-6, 9).value;
    evaluations += f.evaluations;
    power += x.area * exact, error += x.area * std::fabs(f.value - exact);
    if (exact > 1e-4) largest = std::max(largest, std::fabs(f.value / exact - 1));
  }
  std::printf("measured: %ld pairs, %.2f evaluations a pair, error %.4f%% by power, %.2f%% at most\n", count,
              static_cast<double>(evaluations) / count, 100 * error / power, 100 * largest);
  EXPECT_LT(error / power, 1e-3);
  EXPECT_LT(largest, 0.02);
}

}  // namespace hrad
