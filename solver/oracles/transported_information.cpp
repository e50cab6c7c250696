// TI, transported information, eq. (9):
//     rho_i * H_ij * B_j,   H_ij = -(A_i/A_T) F_ij log F_ij
// with the cheap visibility-free F_ij that TP uses. Sampling: one line, no rays.

#include <algorithm>

#include "solver/information.h"
#include "solver/oracle.h"

namespace hrad {

namespace {
class TransportedInformation final : public Oracle {
 public:
  std::string_view name() const override { return "ti"; }
  OracleSampling sampling() const override { return {}; }
  double geometric_factor(const OracleInput& in) const override {
    const double f = std::min(1.0, in.cheap_form_factor);
    return -in.receiver_area / in.total_area * x_log_x(f);
  }
};
}  // namespace

std::unique_ptr<Oracle> make_transported_information_oracle() { return std::make_unique<TransportedInformation>(); }

}  // namespace hrad
