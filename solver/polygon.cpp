#include "polygon.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hrad {

Polygon make_triangle(const Vec3& a, const Vec3& b, const Vec3& c) { return {{a, b, c, Vec3{}}, 3}; }
Polygon make_quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) { return {{a, b, c, d}, 4}; }

Vec3 newell_normal(std::span<const Vec3> polygon) {
  Vec3 n;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vec3& a = polygon[i];
    const Vec3& b = polygon[(i + 1) % polygon.size()];
    n += cross(a, b);
  }
  return n;
}

namespace {

void set_mean_rule(Surface& s) {
  const auto& v = s.shape.vertex;
  if (s.shape.count == 3) {
    const Vec3 sum = v[0] + v[1] + v[2];
    for (int k = 0; k < 3; ++k) s.mean_node[k] = (sum + v[k] * 3) / 6, s.mean_weight[k] = 1.0 / 3;  // 2/3 of v[k]
    return;
  }
  constexpr double low = 0.5 - 0.5 / std::numbers::sqrt3, high = 0.5 + 0.5 / std::numbers::sqrt3;
  const Vec3 along_u0 = v[1] - v[0], along_u1 = v[2] - v[3], along_v0 = v[3] - v[0], along_v1 = v[2] - v[1];
  double weight = 0;
  int k = 0;
  for (const double a : {low, high})
    for (const double b : {low, high}) {
      const Vec3 du = along_u0 * (1 - b) + along_u1 * b, dv = along_v0 * (1 - a) + along_v1 * a;
      s.mean_weight[k] = std::fabs(dot(cross(du, dv), s.normal)), weight += s.mean_weight[k];
      s.mean_node[k++] = v[0] + along_u0 * a + dv * b;
    }
  for (double& w : s.mean_weight) w /= weight;
}

}  // namespace

Surface make_surface(const Polygon& shape, int patch) {
  Surface s{shape, unit_normal(shape), centroid(shape), area(shape), patch};
  double r2 = 0;
  for (const Vec3& v : shape.vertices()) r2 = std::max(r2, dot(v - s.centroid, v - s.centroid));
  s.radius = std::sqrt(r2);
  set_mean_rule(s);
  return s;
}

double area(const Polygon& p) { return 0.5 * length(newell_normal(p.vertices())); }

Vec3 unit_normal(const Polygon& p) { return normalize(newell_normal(p.vertices())); }

Vec3 centroid(const Polygon& p) {
  const Vec3& a = p.vertex[0];
  if (p.count == 3) return (a + p.vertex[1] + p.vertex[2]) / 3.0;
  double area0 = 0.5 * length(cross(p.vertex[1] - a, p.vertex[2] - a));
  double area1 = 0.5 * length(cross(p.vertex[2] - a, p.vertex[3] - a));
  Vec3 c0 = (a + p.vertex[1] + p.vertex[2]) / 3.0;
  Vec3 c1 = (a + p.vertex[2] + p.vertex[3]) / 3.0;
  return (c0 * area0 + c1 * area1) / (area0 + area1);
}

double distance_to_outline(const Vec3& x, std::span<const Vec3> polygon) {
  double nearest2 = INFINITY;
  for (size_t k = 0; k < polygon.size(); ++k) {
    const Vec3 &a = polygon[k], edge = polygon[(k + 1) % polygon.size()] - a, to_x = x - a;
    const Vec3 off = to_x - edge * std::clamp(dot(to_x, edge) / dot(edge, edge), 0.0, 1.0);
    nearest2 = std::min(nearest2, dot(off, off));
  }
  return std::sqrt(nearest2);
}

double distance(const Vec3& x, const Surface& s) {
  const auto v = s.shape.vertices();
  bool inside = true;  // counter-clockwise: x's projection left of every edge
  for (size_t k = 0; k < v.size(); ++k) inside &= dot(cross(v[(k + 1) % v.size()] - v[k], x - v[k]), s.normal) >= 0;
  return inside ? std::fabs(dot(x - s.centroid, s.normal)) : distance_to_outline(x, v);
}

namespace {
// x in [0, 1] where the integral of the linear density (1 - s) f0 + s f1 reaches the fraction t.
double invert_linear_density(double f0, double f1, double t) {
  if (std::fabs(f1 - f0) <= 1e-12 * std::fabs(f0 + f1)) return t;  // uniform: parallelograms, most patches
  const double c = t * (f0 + f1);                                  // twice the mass to reach
  const double root = std::sqrt(std::max(0.0, f0 * f0 + (f1 - f0) * c));
  return f0 + root > 0 ? std::clamp(c / (f0 + root), 0.0, 1.0) : t;
}
}  // namespace

AreaMap make_area_map(const Polygon& p) {
  // The bilinear patch (1-v)[(1-u)a + ub] + v[(1-u)d + uc], a triangle being the quad with
  // d = c. Its area element J(u, v) is bilinear in (u, v) with corner values j_uv; inverting
  // the marginal in v, then the conditional in u, makes the density 1/area.
  AreaMap m{p.vertex[0], p.vertex[1], p.vertex[2], p.count == 3 ? p.vertex[2] : p.vertex[3]};
  const Vec3 n = newell_normal(p.vertices());
  m.j00 = dot(n, cross(m.b - m.a, m.d - m.a)), m.j10 = dot(n, cross(m.b - m.a, m.c - m.b));
  m.j01 = dot(n, cross(m.c - m.d, m.d - m.a)), m.j11 = dot(n, cross(m.c - m.d, m.c - m.b));
  return m;
}

Vec3 sample_point(const AreaMap& m, double u, double v) {
  const double y = invert_linear_density(m.j00 + m.j10, m.j01 + m.j11, v);
  const double x = invert_linear_density((1 - y) * m.j00 + y * m.j01, (1 - y) * m.j10 + y * m.j11, u);
  return ((m.a * (1 - x) + m.b * x) * (1 - y)) + ((m.d * (1 - x) + m.c * x) * y);
}

Vec3 sample_point(const Polygon& p, double u, double v) { return sample_point(make_area_map(p), u, v); }

std::array<Polygon, 4> subdivide(const Polygon& p) {
  const auto& v = p.vertex;
  if (p.count == 3) {
    Vec3 m01 = midpoint(v[0], v[1]), m12 = midpoint(v[1], v[2]), m20 = midpoint(v[2], v[0]);
    return {make_triangle(v[0], m01, m20), make_triangle(m01, v[1], m12), make_triangle(m20, m12, v[2]),
            make_triangle(m01, m12, m20)};
  }
  Vec3 m01 = midpoint(v[0], v[1]), m12 = midpoint(v[1], v[2]);
  Vec3 m23 = midpoint(v[2], v[3]), m30 = midpoint(v[3], v[0]);
  Vec3 centre = (v[0] + v[1] + v[2] + v[3]) * 0.25;
  return {make_quad(v[0], m01, centre, m30), make_quad(m01, v[1], m12, centre), make_quad(centre, m12, v[2], m23),
          make_quad(m30, centre, m23, v[3])};
}

double planarity_deviation(std::span<const Vec3> polygon) {
  Vec3 n = newell_normal(polygon);
  double n_length = length(n);
  if (n_length == 0) return 0;
  n = n / n_length;
  Vec3 mean;
  for (const Vec3& p : polygon) mean += p;
  mean = mean / static_cast<double>(polygon.size());
  double deviation = 0, extent = 0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    deviation = std::max(deviation, std::fabs(dot(polygon[i] - mean, n)));
    for (size_t j = i + 1; j < polygon.size(); ++j) extent = std::max(extent, length(polygon[i] - polygon[j]));
  }
  return extent > 0 ? deviation / extent : 0;
}

bool is_convex(std::span<const Vec3> polygon, const Vec3& normal) {
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    Vec3 e0 = polygon[(i + 1) % n] - polygon[i];
    Vec3 e1 = polygon[(i + 2) % n] - polygon[(i + 1) % n];
    if (dot(cross(e0, e1), normal) <= 0) return false;
  }
  return true;
}

std::array<int, 2> crossing_edges(std::span<const Vec3> polygon, const Vec3& normal) {
  const int n = static_cast<int>(polygon.size());
  // Orientation of c about the line ab, seen along the normal, with a tolerance relative to the
  // edges' lengths: nearly collinear is collinear, so that rounding never makes a crossing.
  auto side = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const double turn = dot(cross(b - a, c - a), normal);
    const double scale = length(b - a) * length(c - a);
    return turn > 1e-12 * scale ? 1 : turn < -1e-12 * scale ? -1 : 0;
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent across the closing vertex
      const Vec3 &a = polygon[i], &b = polygon[(i + 1) % n], &c = polygon[j], &d = polygon[(j + 1) % n];
      const int ab_c = side(a, b, c), ab_d = side(a, b, d), cd_a = side(c, d, a), cd_b = side(c, d, b);
      if (ab_c * ab_d < 0 && cd_a * cd_b < 0) return {i, j};
    }
  return {-1, -1};
}

std::vector<std::array<int, 3>> triangulate(std::span<const Vec3> polygon, const Vec3& normal) {
  std::vector<int> remaining(polygon.size());
  for (size_t i = 0; i < remaining.size(); ++i) remaining[i] = static_cast<int>(i);
  auto turns_left = [&](int a, int b, int c) {
    return dot(cross(polygon[b] - polygon[a], polygon[c] - polygon[b]), normal) > 0;
  };
  auto inside = [&](int p, int a, int b, int c) {
    return dot(cross(polygon[b] - polygon[a], polygon[p] - polygon[a]), normal) >= 0 &&
           dot(cross(polygon[c] - polygon[b], polygon[p] - polygon[b]), normal) >= 0 &&
           dot(cross(polygon[a] - polygon[c], polygon[p] - polygon[c]), normal) >= 0;
  };
  std::vector<std::array<int, 3>> triangles;
  while (remaining.size() > 3) {
    const size_t n = remaining.size();
    bool clipped = false;
    for (size_t i = 0; i < n && !clipped; ++i) {
      int a = remaining[(i + n - 1) % n], b = remaining[i], c = remaining[(i + 1) % n];
      if (!turns_left(a, b, c)) continue;
      // A seam (MGF's holes) visits a point twice: its copies do not block the ears they touch.
      auto at_corner = [&](int p) {
        return length(polygon[p] - polygon[a]) == 0 || length(polygon[p] - polygon[b]) == 0 ||
               length(polygon[p] - polygon[c]) == 0;
      };
      bool is_ear = std::none_of(remaining.begin(), remaining.end(), [&](int p) {
        return p != a && p != b && p != c && !at_corner(p) && inside(p, a, b, c);
      });
      if (!is_ear) continue;
      triangles.push_back({a, b, c});
      remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) return triangles;  // not simple, or degenerate
  }
  if (remaining.size() == 3) triangles.push_back({remaining[0], remaining[1], remaining[2]});
  return triangles;
}

}  // namespace hrad
