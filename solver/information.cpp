#include "solver/information.h"

#include <algorithm>
#include <cmath>

namespace hrad {

double x_log_x(double x) { return x > 0 ? x * std::log2(x) : 0; }

LinkInformation link_information(double form_factor, std::span<const double> kernel, double receiver_area,
                                 double source_area, double total_area) {
  LinkInformation info;
  const double f = std::clamp(form_factor, 0.0, 1.0);
  const double area_fraction = receiver_area / total_area;
  info.entropy = -area_fraction * x_log_x(f);
  info.mutual_information = f > 0 ? area_fraction * f * std::log2(f * total_area / source_area) : 0;
  if (!kernel.empty()) {
    double mean = 0, mean_x_log_x = 0;
    for (double fk : kernel) mean += fk, mean_x_log_x += x_log_x(fk);
    mean /= static_cast<double>(kernel.size());
    mean_x_log_x /= static_cast<double>(kernel.size());
    // >= 0 by the log-sum inequality (16); the max only absorbs rounding.
    info.delta = std::max(0.0, receiver_area * source_area / total_area * (mean_x_log_x - x_log_x(mean)));
  }
  info.continuous_mi = info.mutual_information + info.delta;
  return info;
}

}  // namespace hrad
