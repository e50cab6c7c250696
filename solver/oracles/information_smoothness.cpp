// IS, information smoothness, eq. (10):
//     rho_i * max(|H_ij - Hmin_ij|, |H_ij - Hmax_ij|) * B_j
//     H_ij    = -(A_i/A_T) F_ij log F_ij,           F_ij ~ A_j * mean of F(x_k, y_k) V
//     Hmin_ij = -(A_i/A_T) A_j Fmin_ij log(A_j Fmin_ij), Hmax_ij likewise with Fmax_ij
// Sampling: `lines` random lines (the paper: 10).

#include <algorithm>
#include <cmath>

#include "solver/information.h"
#include "solver/oracle.h"

namespace hrad {

namespace {
class InformationSmoothness final : public Oracle {
 public:
  explicit InformationSmoothness(int lines) : lines_(lines) {}
  std::string_view name() const override { return "is"; }
  OracleSampling sampling() const override { return {lines_, 1}; }
  double geometric_factor(const OracleInput& in) const override {
    const SampleRange f = sample_range(in.samples.kernel);
    const double aj = in.source_area, weight = -in.receiver_area / in.total_area;
    const double h = weight * x_log_x(aj * f.mean);
    const double h_min = weight * x_log_x(aj * f.min), h_max = weight * x_log_x(aj * f.max);
    return std::max(std::fabs(h - h_min), std::fabs(h - h_max));
  }

 private:
  int lines_;
};
}  // namespace

std::unique_ptr<Oracle> make_information_smoothness_oracle(int lines) {
  return std::make_unique<InformationSmoothness>(lines);
}

}  // namespace hrad
