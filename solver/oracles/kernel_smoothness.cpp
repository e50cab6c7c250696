// KS, kernel smoothness, eq. (4):
//     rho_i * max(Favg_ij - Fmin_ij, Fmax_ij - Favg_ij) * A_j * B_j
// Favg_ij = F_ij / A_j, estimated as the mean of F(x_k, y_k) V over the lines; Fmin_ij and
// Fmax_ij are the extremes over the same lines (an occluded line gives 0).
// Sampling: `lines` random lines (the paper: 10).

#include <algorithm>
#include <numeric>

#include "solver/oracle.h"

namespace hrad {

namespace {
class KernelSmoothness final : public Oracle {
 public:
  explicit KernelSmoothness(int lines) : lines_(lines) {}
  std::string_view name() const override { return "ks"; }
  OracleSampling sampling() const override { return {lines_, 1}; }
  double geometric_factor(const OracleInput& in) const override {
    const auto& f = in.samples.kernel;
    const auto [min, max] = std::minmax_element(f.begin(), f.end());
    const double mean = std::accumulate(f.begin(), f.end(), 0.0) / static_cast<double>(f.size());
    return std::max(mean - *min, *max - mean) * in.source.area;
  }

 private:
  int lines_;
};
}  // namespace

std::unique_ptr<Oracle> make_kernel_smoothness_oracle(int lines) { return std::make_unique<KernelSmoothness>(lines); }

}  // namespace hrad
