// RS, smoothness of received radiosity (Lischinski, Tampieri, Greenberg), eq. (5):
//     rho_i * max(F_ij - min_x F_j(x), max_x F_j(x) - F_ij) * B_j
// F_j(x) is the point-to-patch form factor at receiver point x, estimated from the lines from x;
// F_ij is their mean. Sampling: `points` receiver points x `lines_per_point` lines (the paper:
// 10 x 10).

#include <algorithm>

#include "solver/oracle.h"

namespace hrad {

namespace {
class ReceivedSmoothness final : public Oracle {
 public:
  ReceivedSmoothness(int points, int lines) : points_(points), lines_(lines) {}
  std::string_view name() const override { return "rs"; }
  OracleSampling sampling() const override { return {points_, lines_}; }
  double geometric_factor(const OracleInput& in) const override {
    const SampleRange f = sample_range(in.samples.point_to_source);
    return std::max(f.mean - f.min, f.max - f.mean);
  }

 private:
  int points_, lines_;
};
}  // namespace

std::unique_ptr<Oracle> make_received_smoothness_oracle(int points, int lines_per_point) {
  return std::make_unique<ReceivedSmoothness>(points, lines_per_point);
}

}  // namespace hrad
