#pragma once
// Information-theory quantities of a discretised scene (Feixas et al.; paper eqs. 6-16). All in
// bits: every logarithm is base 2.

#include <cstdint>
#include <span>

namespace hrad {

struct Scene;
class RayCaster;

inline constexpr int log_base = 2;

struct LinkInformation {
  double entropy = 0;             // H_ij = -(A_i/A_T) F_ij log F_ij                         (9)
  double mutual_information = 0;  // I_ij = (A_i/A_T) F_ij log(F_ij A_T / A_j)                (11)
  double delta = 0;               // delta_ij = (A_i A_j/A_T) [mean F_k log F_k - Fbar log Fbar] (15)
  // Iv_ij (13) is I_ij + delta_ij.
};

// form_factor: F_ij (clamped to [0, 1]); kernel: F_k = F(x_k, y_k) V on the link's lines.
// With point-pair form factors, F_ij = A_j Fbar and Iv_ij is exactly estimate (13); with exact
// inner integrals it is (13) made consistent with that F_ij, so that delta_ij = Iv_ij - I_ij.
LinkInformation link_information(double form_factor, std::span<const double> kernel, double receiver_area,
                                 double source_area, double total_area);

struct McEstimate {
  double value = 0, standard_error = 0;
  int samples = 0;
};

// I_v (8) of the scene itself, independent of any mesh: x uniform over the surfaces and a
// cosine-distributed direction from x give I_v = E[log2(A_T F(x, y))] over the first hits y
// seen from their front (F(x,y) V dA_y = cos(theta_x)/pi d omega), 0 where the ray escapes or
// meets a back. log F has finite variance, so the standard error is honest.
McEstimate estimate_continuous_mi(const Scene& scene, const RayCaster& caster, int samples, std::uint64_t seed);

// x log2 x with 0 log 0 = 0.
double x_log_x(double x);

}  // namespace hrad
