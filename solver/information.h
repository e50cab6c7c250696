#pragma once
// Information-theory quantities of a discretised scene (Feixas et al.; paper eqs. 6-16). All in
// bits: every logarithm is base 2.

#include <span>

namespace hrad {

inline constexpr int log_base = 2;

struct LinkInformation {
  double entropy = 0;             // H_ij = -(A_i/A_T) F_ij log F_ij                         (9)
  double mutual_information = 0;  // I_ij = (A_i/A_T) F_ij log(F_ij A_T / A_j)                (11)
  double delta = 0;               // delta_ij = (A_i A_j/A_T) [mean F_k log F_k - Fbar log Fbar] (15)
  double continuous_mi = 0;       // Iv_ij = I_ij + delta_ij                                   (13, 15)
};

// form_factor: F_ij (clamped to [0, 1]); kernel: F_k = F(x_k, y_k) V on the link's lines.
// With point-pair form factors, F_ij = A_j Fbar and Iv_ij is exactly estimate (13); with exact
// inner integrals it is (13) made consistent with that F_ij, so that delta_ij = Iv_ij - I_ij.
LinkInformation link_information(double form_factor, std::span<const double> kernel, double receiver_area,
                                 double source_area, double total_area);

// x log2 x with 0 log 0 = 0.
double x_log_x(double x);

}  // namespace hrad
