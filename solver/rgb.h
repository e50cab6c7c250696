#pragma once
// Linear RGB triples: reflectances (unitless, in [0,1)), radiosities (W per unit area) and powers.

namespace hrad {

struct Rgb {
  double r = 0, g = 0, b = 0;

  constexpr Rgb& operator+=(const Rgb& o) {
    r += o.r;
    g += o.g;
    b += o.b;
    return *this;
  }
  constexpr Rgb& operator*=(double s) {
    r *= s;
    g *= s;
    b *= s;
    return *this;
  }
  constexpr double operator[](int channel) const { return channel == 0 ? r : channel == 1 ? g : b; }
};

constexpr Rgb operator+(Rgb a, const Rgb& b) { return a += b; }
constexpr Rgb operator-(const Rgb& a, const Rgb& b) { return {a.r - b.r, a.g - b.g, a.b - b.b}; }
constexpr Rgb operator*(Rgb a, double s) { return a *= s; }
constexpr Rgb operator*(double s, Rgb a) { return a *= s; }
constexpr Rgb operator*(const Rgb& a, const Rgb& b) { return {a.r * b.r, a.g * b.g, a.b * b.b}; }

constexpr double max_channel(const Rgb& c) { return c.r > c.g ? (c.r > c.b ? c.r : c.b) : (c.g > c.b ? c.g : c.b); }
constexpr double min_channel(const Rgb& c) { return c.r < c.g ? (c.r < c.b ? c.r : c.b) : (c.g < c.b ? c.g : c.b); }
// Rec. 709 / sRGB luminance weights.
constexpr double luminance(const Rgb& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }
constexpr bool is_black(const Rgb& c) { return c.r == 0 && c.g == 0 && c.b == 0; }

}  // namespace hrad
