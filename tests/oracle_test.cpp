// Each oracle's value on hand-made lines between two squares, against the paper's formula
// evaluated by hand; and both methods refining exactly where rho_i B_j g >= epsilon.

#include "solver/oracle.h"

#include <gtest/gtest.h>

#include <cmath>

#include "solver/fields.h"
#include "solver/form_factor.h"
#include "solver/ray_caster.h"
#include "solver/solver.h"
#include "tests/support.h"

namespace hrad {
namespace {

using test::rectangle;

// Two unit squares facing each other one unit apart (A_i = A_j = 1), in a scene of A_T = 8.
struct HandMade {
  Surface receiver = make_surface(rectangle(2, 0, 0, 1, 0, 1), 0);
  Surface source = make_surface(rectangle(2, 1, 0, 1, 0, 1, true), 1);
  double total_area = 8;
  LinkSamples samples;
  HandMade() {
    // Four lines with F(x_k, y_k) V = 0.1, 0.2, 0 (occluded), 0.3 per unit area, from two
    // receiver points (RS: F_j(x_p) = A_j x mean over the point's lines = 0.15 and 0.15).
    samples.points = 4;
    samples.lines_per_point = 1;
    samples.kernel = {0.1, 0.2, 0.0, 0.3};
    samples.point_to_source = {0.1, 0.2, 0.0, 0.3};
  }
  double value(const std::string& name) const {
    return make_oracle(name)->geometric_factor(element_oracle_input(receiver, source, total_area, samples));
  }
};

TEST(OracleByHand, TransportedPowerIsAreaTimesTheCheapFormFactor) {
  HandMade m;
  // (3) A_i Ft_ij; Ft: the exact inner integral at the receiver's centroid, point to a centred
  // 1 x 1 square at distance 1: 4 x the corner formula with a = b = 0.5.
  const double a = 0.5,
               corner = (a / std::sqrt(1 + a * a) * std::atan(a / std::sqrt(1 + a * a))) * 2 / (2 * std::numbers::pi);
  EXPECT_NEAR(m.value("tp"), 1.0 * 4 * corner, 1e-9);
}

TEST(OracleByHand, KernelSmoothness) {
  HandMade m;
  // (4) max(Favg - Fmin, Fmax - Favg) A_j, Favg = 0.15, Fmin = 0, Fmax = 0.3.
  EXPECT_NEAR(m.value("ks"), std::max(0.15 - 0.0, 0.3 - 0.15) * 1.0, 1e-12);
}

TEST(OracleByHand, ReceivedSmoothness) {
  HandMade m;
  // (5) max(F_ij - min F_j(x), max F_j(x) - F_ij) with F_ij the mean of F_j(x_p) = 0.15.
  EXPECT_NEAR(m.value("rs"), std::max(0.15 - 0.0, 0.3 - 0.15), 1e-12);
}

TEST(OracleByHand, TransportedInformation) {
  HandMade m;
  // (9) H_ij = -(A_i/A_T) F log2 F, with TP's cheap F.
  const double f = m.value("tp");  // A_i = 1
  EXPECT_NEAR(m.value("ti"), -(1.0 / 8) * f * std::log2(f), 1e-12);
}

TEST(OracleByHand, InformationSmoothness) {
  HandMade m;
  // (10) max |H - Hmin|, |H - Hmax| with H = -(1/8) 0.15 log2 0.15, Hmin = 0 (F = 0),
  // Hmax = -(1/8) 0.3 log2 0.3.
  const double h = -0.15 * std::log2(0.15) / 8, h_max = -0.3 * std::log2(0.3) / 8;
  EXPECT_NEAR(m.value("is"), std::max(std::fabs(h - 0), std::fabs(h - h_max)), 1e-12);
}

TEST(OracleByHand, MutualInformation) {
  HandMade m;
  // (15) delta = (A_i A_j/A_T) [mean F_k log2 F_k - Fbar log2 Fbar], 0 log 0 = 0.
  const double mean_f_log_f = (0.1 * std::log2(0.1) + 0.2 * std::log2(0.2) + 0 + 0.3 * std::log2(0.3)) / 4;
  EXPECT_NEAR(m.value("mi"), (1.0 / 8) * (mean_f_log_f - 0.15 * std::log2(0.15)), 1e-12);
  EXPECT_GT(m.value("mi"), 0) << "the log-sum inequality (16)";
}

// Both methods refine a pair exactly when rho_i B_j g(i, j) >= epsilon: with TP on an emitter
// over a floor, epsilon just above the initial value refines nothing, just below it does.
TEST(OracleByHand, BothMethodsRefineWhereTheValueReachesEpsilon) {
  Scene scene = test::make_scene(
      {{rectangle(2, 0, 0, 1, 0, 1), {0.5, 0.5, 0.5}, {}}, {rectangle(2, 1, 0, 1, 0, 1, true), {}, {2, 2, 2}}}, true);
  RayCaster caster(scene);
  HandMade m;
  m.total_area = scene.total_area;
  const double value = 0.5 * 2 * m.value("tp");  // rho_floor * E_light * A_floor Ft
  for (const char* method : {"hr", "hmcr"}) {
    SolveOptions o;
    o.method = method;
    o.oracle = "tp";
    o.rays = 20000;
    o.information_samples = 100;
    o.eps = value * 1.0001;
    EXPECT_EQ(solve(scene, caster, o).stats.leaves, 2) << method;
    o.eps = value * 0.9999;
    EXPECT_GT(solve(scene, caster, o).stats.leaves, 2) << method;
  }
}

}  // namespace
}  // namespace hrad

namespace hrad {
namespace {

// Eq. (6) over the leaf mesh, by hand: a unit square receives F = 0.5 from a square split into
// four leaves. Spread by area, each leaf gets F/4: -4 (1/8) log2(1/8) = 1.5 bits, where the
// link's own level alone gives -0.5 log2 0.5 = 0.5 bits. Splitting one leaf again adds
// (1/4) (0.5) log2 4 = 0.25 bits.
TEST(Fields, DiscreteVisibilityEntropyIsOverTheLeafMesh) {
  const Scene scene = test::make_scene({{test::rectangle(2, 0, 0, 1, 0, 1), {0.5, 0.5, 0.5}, {}},
                                        {test::rectangle(2, 1, 0, 1, 0, 1, true), {0.5, 0.5, 0.5}, {1, 1, 1}}});
  Solution s;
  s.hierarchy = make_hierarchy(scene);
  const int first = split(s.hierarchy, 1);
  Link link;
  link.receiver = 0, link.source = 1, link.form_factor = 0.5;
  s.links = {link};
  compute_fields(scene, s, 0);
  EXPECT_NEAR(s.fields[0].entropy, 1.5, 1e-12);
  EXPECT_NEAR(s.stats.entropy, 1.5 * 1 / scene.total_area, 1e-12);  // A_i / A_T, A_T = 2
  split(s.hierarchy, first);
  compute_fields(scene, s, 0);
  EXPECT_NEAR(s.fields[0].entropy, 1.75, 1e-12);
}

}  // namespace
}  // namespace hrad
