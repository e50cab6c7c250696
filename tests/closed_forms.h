#pragma once
// Closed-form form factors (Howell's catalogue), for tests.

#include <cmath>
#include <numbers>

namespace hrad::test {

// Two directly opposed parallel a x b rectangles at distance c.
inline double parallel_rectangles(double a, double b, double c) {
  double X = a / c, Y = b / c;
  return 2 / (std::numbers::pi * X * Y) *
         (std::log(std::sqrt((1 + X * X) * (1 + Y * Y) / (1 + X * X + Y * Y))) +
          X * std::sqrt(1 + Y * Y) * std::atan(X / std::sqrt(1 + Y * Y)) +
          Y * std::sqrt(1 + X * X) * std::atan(Y / std::sqrt(1 + X * X)) - X * std::atan(X) - Y * std::atan(Y));
}

// From a w x l rectangle to an h x l rectangle sharing its edge of length l, at right angles.
inline double perpendicular_rectangles(double w, double h, double l) {
  double W = w / l, H = h / l, W2 = W * W, H2 = H * H, S = W2 + H2;
  double log_term = std::log((1 + W2) * (1 + H2) / (1 + S)) + W2 * std::log(W2 * (1 + S) / ((1 + W2) * S)) +
                    H2 * std::log(H2 * (1 + S) / ((1 + H2) * S));
  return (W * std::atan(1 / W) + H * std::atan(1 / H) - std::sqrt(S) * std::atan(1 / std::sqrt(S)) + 0.25 * log_term) /
         (std::numbers::pi * W);
}

// From a differential area to a parallel a x b rectangle at distance c, one corner above it.
inline double point_to_corner_rectangle(double a, double b, double c) {
  double A = a / c, B = b / c;
  return (A / std::sqrt(1 + A * A) * std::atan(B / std::sqrt(1 + A * A)) +
          B / std::sqrt(1 + B * B) * std::atan(A / std::sqrt(1 + B * B))) /
         (2 * std::numbers::pi);
}

}  // namespace hrad::test
