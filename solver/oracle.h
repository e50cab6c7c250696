#pragma once
// Refinement oracles. Every oracle of the paper has the form rho_i * B_j * g(i, j), with g a
// geometric (or information) measure of the link: an oracle supplies g and its sampling; the
// refiner multiplies by rho_i B_j and compares with epsilon, and chooses what to split.
//
// RGB is reduced to a scalar as the largest channel of rho_i * B_j (componentwise), so that a
// strongly coloured interaction is refined as much as a white one of the same strength.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "solver/link.h"

namespace hrad {

struct OracleSampling {
  int points = 0;           // receiver points; 0: the oracle casts no rays
  int lines_per_point = 0;  // lines from each point to the source
};

struct OracleInput {
  double receiver_area = 0, source_area = 0;  // A_i, A_j (a cluster's: its patches')
  double total_area = 0;                      // A_T
  // The visibility-free F_ij that TP and TI take: between elements, cheap_form_factor (one
  // point, no rays); with a cluster end, A_j times the lines' mean kernel (samples.unoccluded).
  double cheap_form_factor = 0;
  const LinkSamples& samples;  // as the oracle's sampling() asked
};

// The input for a link between two elements.
OracleInput element_oracle_input(const Surface& receiver, const Surface& source, double total_area,
                                 const LinkSamples& samples);

class Oracle {
 public:
  virtual ~Oracle() = default;
  virtual std::string_view name() const = 0;
  virtual OracleSampling sampling() const = 0;
  // g(i, j): the oracle's value divided by rho_i B_j.
  virtual double geometric_factor(const OracleInput& in) const = 0;
};

// samples = 0 takes the paper's counts: TP and TI one line (no rays), KS, IS and MI 10 lines,
// RS 10 points x 10 lines. Otherwise KS, IS and MI take `samples` lines and RS samples x samples.
std::unique_ptr<Oracle> make_oracle(std::string_view name, int samples = 0);
std::vector<std::string> oracle_names();  // tp ks rs ti is mi

// Factories, one per file in oracles/.
std::unique_ptr<Oracle> make_transported_power_oracle();
std::unique_ptr<Oracle> make_kernel_smoothness_oracle(int lines);
std::unique_ptr<Oracle> make_received_smoothness_oracle(int points, int lines_per_point);
std::unique_ptr<Oracle> make_transported_information_oracle();
std::unique_ptr<Oracle> make_information_smoothness_oracle(int lines);
std::unique_ptr<Oracle> make_mutual_information_oracle(int lines);

}  // namespace hrad
