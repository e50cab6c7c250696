#include "io/cie_color.h"

#include <array>
#include <cmath>

namespace hrad {

namespace {

// The CIE 1931 2-degree colour matching functions by the multi-lobe piecewise Gaussian fit of
// Wyman, Sloan and Shirley (JCGT 2013), within about 1% of the tabulated functions: no
// 471-row table to transcribe.
double lobe(double lambda, double mean, double sigma_below, double sigma_above) {
  const double t = (lambda - mean) / (lambda < mean ? sigma_below : sigma_above);
  return std::exp(-0.5 * t * t);
}

Vec3 matching(double lambda) {
  return {1.056 * lobe(lambda, 599.8, 37.9, 31.0) + 0.362 * lobe(lambda, 442.0, 16.0, 26.7) -
              0.065 * lobe(lambda, 501.1, 20.4, 26.2),
          0.821 * lobe(lambda, 568.8, 46.9, 40.5) + 0.286 * lobe(lambda, 530.9, 16.3, 31.1),
          1.217 * lobe(lambda, 437.0, 11.8, 36.0) + 0.681 * lobe(lambda, 459.0, 26.0, 13.8)};
}

CieColor normalized(const Vec3& xyz) {
  if (!(xyz.y > 0)) return {};  // no luminance: MGF's colours are relative, fall back to grey
  return {xyz.x / xyz.y, 1, xyz.z / xyz.y};
}

// Integrates spectrum(lambda) times the matching functions over the visible range, 1 nm steps.
template <typename Spectrum>
CieColor integrate(Spectrum spectrum) {
  Vec3 sum;
  for (double lambda = 360; lambda <= 830; lambda += 1) sum += matching(lambda) * spectrum(lambda);
  return normalized(sum);
}

struct Primaries {
  std::array<Vec3, 3> rgb_to_xyz;  // columns: the XYZ of unit R, G and B
  std::array<Vec3, 3> xyz_to_rgb;  // rows
};

Primaries make_primaries() {
  const double x[3] = {0.640, 0.290, 0.150}, y[3] = {0.330, 0.600, 0.060};
  std::array<Vec3, 3> column;
  for (int k = 0; k < 3; ++k) column[k] = {x[k] / y[k], 1, (1 - x[k] - y[k]) / y[k]};
  // Scale each primary so that R + G + B is the white point E, XYZ = (1, 1, 1).
  auto solve = [](const std::array<Vec3, 3>& c, const Vec3& rhs) {  // Cramer's rule
    const double det = dot(c[0], cross(c[1], c[2]));
    return Vec3{dot(rhs, cross(c[1], c[2])) / det, dot(c[0], cross(rhs, c[2])) / det,
                dot(c[0], cross(c[1], rhs)) / det};
  };
  const Vec3 s = solve(column, {1, 1, 1});
  Primaries p;
  p.rgb_to_xyz = {column[0] * s.x, column[1] * s.y, column[2] * s.z};
  const auto& m = p.rgb_to_xyz;
  const double det = dot(m[0], cross(m[1], m[2]));
  p.xyz_to_rgb = {cross(m[1], m[2]) / det, cross(m[2], m[0]) / det, cross(m[0], m[1]) / det};
  return p;
}

const Primaries& primaries() {
  static const Primaries p = make_primaries();  // a constant, computed once
  return p;
}

}  // namespace

CieColor from_chromaticity(double x, double y) { return {x, y, 1 - x - y}; }

CieColor from_spectrum(double l_min, double l_max, std::span<const double> samples) {
  const double step = samples.size() > 1 ? (l_max - l_min) / static_cast<double>(samples.size() - 1) : 0;
  return integrate([&](double lambda) {
    if (samples.size() < 2 || lambda < l_min || lambda > l_max) return 0.0;
    const double t = (lambda - l_min) / step;
    const auto i = std::min(static_cast<size_t>(t), samples.size() - 2);
    const double f = t - static_cast<double>(i);
    return samples[i] * (1 - f) + samples[i + 1] * f;
  });
}

CieColor from_black_body(double kelvin) {
  constexpr double c2 = 1.4387769e7;  // second radiation constant, nm K
  return integrate([&](double lambda) { return std::pow(lambda, -5) / std::expm1(c2 / (lambda * kelvin)); });
}

CieColor mix(std::span<const double> weights, std::span<const CieColor> colors) {
  Vec3 sum;
  for (size_t k = 0; k < weights.size() && k < colors.size(); ++k)
    sum += Vec3{colors[k].X, colors[k].Y, colors[k].Z} * (weights[k] / colors[k].Y);
  return normalized(sum);
}

double chromaticity_x(const CieColor& c) { return c.X / (c.X + c.Y + c.Z); }
double chromaticity_y(const CieColor& c) { return c.Y / (c.X + c.Y + c.Z); }

Rgb to_rgb(const CieColor& c, double photometric) {
  if (photometric == 0) return {};
  const Vec3 xyz = Vec3{c.X, c.Y, c.Z} * (photometric / c.Y);
  const auto& m = primaries().xyz_to_rgb;
  return {dot(m[0], xyz), dot(m[1], xyz), dot(m[2], xyz)};
}

double photometric(const Rgb& c) {
  const auto& m = primaries().rgb_to_xyz;
  return m[0].y * c.r + m[1].y * c.g + m[2].y * c.b;
}

}  // namespace hrad
