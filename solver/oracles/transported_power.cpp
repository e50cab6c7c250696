// TP, transported power (Hanrahan, Salzman, Aupperle 1991), eq. (3):
//     rho_i * A_i * Ft_ij * B_j
// Ft_ij is the cheap visibility-free estimate along the line between the centroids.
// Sampling: one line, no rays.

#include "solver/oracle.h"

namespace hrad {

namespace {
class TransportedPower final : public Oracle {
 public:
  std::string_view name() const override { return "tp"; }
  OracleSampling sampling() const override { return {}; }
  double geometric_factor(const OracleInput& in) const override {
    return in.receiver_area * in.cheap_form_factor;
  }
};
}  // namespace

std::unique_ptr<Oracle> make_transported_power_oracle() { return std::make_unique<TransportedPower>(); }

}  // namespace hrad
