// MI, mutual information, eq. (17):
//     rho_i * delta_ij * B_j
//     delta_ij ~ (A_i A_j / A_T) [ mean F_k log F_k - Fbar log Fbar ]      (15)
// the loss of information transfer that discretising the pair causes; >= 0 by (16).
// Sampling: `lines` random lines (the paper: 10).

#include "solver/information.h"
#include "solver/oracle.h"

namespace hrad {

namespace {
class MutualInformation final : public Oracle {
 public:
  explicit MutualInformation(int lines) : lines_(lines) {}
  std::string_view name() const override { return "mi"; }
  OracleSampling sampling() const override { return {lines_, 1}; }
  double geometric_factor(const OracleInput& in) const override {
    return link_information(0, in.samples.kernel, in.receiver_area, in.source_area, in.total_area).delta;
  }

 private:
  int lines_;
};
}  // namespace

std::unique_ptr<Oracle> make_mutual_information_oracle(int lines) { return std::make_unique<MutualInformation>(lines); }

}  // namespace hrad
