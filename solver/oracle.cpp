#include "solver/oracle.h"

#include <stdexcept>

namespace hrad {

OracleInput element_oracle_input(const Surface& receiver, const Surface& source, double total_area,
                                 const LinkSamples& samples) {
  return {.receiver_area = receiver.area,
          .source_area = source.area,
          .total_area = total_area,
          .cheap_form_factor = cheap_form_factor(receiver, source),
          .samples = samples};
}

std::vector<std::string> oracle_names() { return {"tp", "ks", "rs", "ti", "is", "mi"}; }

std::unique_ptr<Oracle> make_oracle(std::string_view name, int samples) {
  const int lines = samples > 0 ? samples : 10;
  if (name == "tp") return make_transported_power_oracle();
  if (name == "ks") return make_kernel_smoothness_oracle(lines);
  if (name == "rs") return make_received_smoothness_oracle(lines, lines);
  if (name == "ti") return make_transported_information_oracle();
  if (name == "is") return make_information_smoothness_oracle(lines);
  if (name == "mi") return make_mutual_information_oracle(lines);
  throw std::invalid_argument("unknown oracle '" + std::string(name) + "' (tp, ks, rs, ti, is, mi)");
}

}  // namespace hrad
