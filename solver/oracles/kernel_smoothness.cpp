// KS, kernel smoothness, eq. (4):
//     rho_i * max(Favg_ij - Fmin_ij, Fmax_ij - Favg_ij) * A_j * B_j
// Favg_ij = F_ij / A_j, estimated as the mean of F(x_k, y_k) V over the lines; Fmin_ij and
// Fmax_ij are the extremes over the same lines (an occluded line gives 0).
// Sampling: `lines` random lines (the paper: 10).

#include <algorithm>

#include "solver/oracle.h"

namespace hrad {

namespace {
class KernelSmoothness final : public Oracle {
 public:
  explicit KernelSmoothness(int lines) : lines_(lines) {}
  std::string_view name() const override { return "ks"; }
  OracleSampling sampling() const override { return {lines_, 1}; }
  double geometric_factor(const OracleInput& in) const override {
    const SampleRange f = sample_range(in.samples.kernel);
    return std::max(f.mean - f.min, f.max - f.mean) * in.source_area;
  }

 private:
  int lines_;
};
}  // namespace

std::unique_ptr<Oracle> make_kernel_smoothness_oracle(int lines) { return std::make_unique<KernelSmoothness>(lines); }

}  // namespace hrad
