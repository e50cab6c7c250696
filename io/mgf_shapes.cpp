#include "io/mgf_shapes.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "solver/polygon.h"

namespace hrad {

namespace {

Similarity rotation(int axis, double degrees) {
  const double a = degrees * std::numbers::pi / 180, c = std::cos(a), s = std::sin(a);
  Similarity r;
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;  // counter-clockwise about the axis: i -> j
  auto set = [&](int row, int col, double v) {
    double* e[3] = {&r.row[row].x, &r.row[row].y, &r.row[row].z};
    *e[col] = v;
  };
  set(i, i, c);
  set(i, j, -s);
  set(j, i, s);
  set(j, j, c);
  return r;
}

double number_at(const std::vector<std::string>& args, size_t k, const std::string& option) {
  if (k >= args.size()) throw std::invalid_argument(option + " needs a number");
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(args[k], &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != args[k].size() || !std::isfinite(v))
    throw std::invalid_argument(option + ": '" + args[k] + "' is not a finite number");
  return v;
}

int count_at(const std::vector<std::string>& args, size_t k, const std::string& option) {
  const double n = number_at(args, k, option);
  if (n < 1 || n != std::floor(n) || n > 1e6)
    throw std::invalid_argument(option + " needs a whole number from 1 up, got " + args[k]);
  return static_cast<int>(n);
}

Similarity power(const Similarity& step, int times) {
  Similarity t;
  for (int k = 0; k < times; ++k) t = compose(step, t);
  return t;
}

// A frame (u, w) about a unit axis, with (u, w, axis) right-handed.
std::pair<Vec3, Vec3> frame(const Vec3& axis) {
  const Vec3 helper = std::fabs(axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 u = normalize(cross(helper, axis));
  return {u, cross(axis, u)};
}

Vec3 on_circle(const Vec3& centre, const std::pair<Vec3, Vec3>& uw, double radius, int k, int segments) {
  const double a = 2 * std::numbers::pi * k / segments;
  return centre + (uw.first * std::cos(a) + uw.second * std::sin(a)) * radius;
}

void reverse_all(std::vector<Polygon3>& polygons) {
  for (Polygon3& p : polygons) std::reverse(p.begin(), p.end());
}

// The band between two coaxial circles; normals away from the axis.
void add_band(const Vec3& c0, double r0, const Vec3& c1, double r1, const std::pair<Vec3, Vec3>& uw, int segments,
              std::vector<Polygon3>& out) {
  for (int k = 0; k < segments; ++k) {
    const Vec3 a = on_circle(c0, uw, r0, k, segments), b = on_circle(c0, uw, r0, k + 1, segments);
    const Vec3 c = on_circle(c1, uw, r1, k + 1, segments), d = on_circle(c1, uw, r1, k, segments);
    if (r0 == 0)
      out.push_back({a, c, d});
    else if (r1 == 0)
      out.push_back({a, b, c});
    else
      out.push_back({a, b, c, d});
  }
}

}  // namespace

Similarity compose(const Similarity& outer, const Similarity& inner) {
  Similarity t;
  for (int i = 0; i < 3; ++i) {
    const Vec3& o = outer.row[i];
    t.row[i] = inner.row[0] * o.x + inner.row[1] * o.y + inner.row[2] * o.z;
  }
  t.translation = outer.apply(inner.translation);
  return t;
}

std::vector<Similarity> transform_instances(const std::vector<std::string>& args, size_t first) {
  // Segments: the arguments up to each -a or -i act as one step, repeated (-i) or arrayed (-a).
  struct Segment {
    int count = 1;
    bool array = false;
    Similarity step;
  };
  std::vector<Segment> segments(1);
  for (size_t k = first; k < args.size(); ++k) {
    const std::string& option = args[k];
    Similarity op;
    if (option == "-t") {
      op.translation = {number_at(args, k + 1, option), number_at(args, k + 2, option), number_at(args, k + 3, option)};
      k += 3;
    } else if (option == "-rx" || option == "-ry" || option == "-rz") {
      op = rotation(option[2] - 'x', number_at(args, ++k, option));
    } else if (option == "-s") {
      const double s = number_at(args, ++k, option);
      if (!(s > 0)) throw std::invalid_argument("-s needs a positive scale factor, got " + args[k]);
      for (int i = 0; i < 3; ++i) op.row[i] = op.row[i] * s;
    } else if (option == "-mx" || option == "-my" || option == "-mz") {
      Vec3& r = op.row[option[2] - 'x'];
      r = r * -1.0;
    } else if (option == "-i" || option == "-a") {
      segments.push_back({count_at(args, ++k, option), option == "-a", {}});
      continue;
    } else {
      throw std::invalid_argument("unknown transform option '" + option + "' (-t -rx -ry -rz -s -mx -my -mz -i -a)");
    }
    segments.back().step = compose(op, segments.back().step);
  }
  std::vector<Similarity> instances{Similarity{}};
  for (const Segment& s : segments) {
    std::vector<Similarity> next;
    for (const Similarity& before : instances) {
      if (!s.array) {
        next.push_back(compose(power(s.step, s.count), before));
        continue;
      }
      Similarity t = before;
      for (int k = 0; k < s.count; ++k, t = compose(s.step, t)) next.push_back(t);
    }
    instances = std::move(next);
    if (instances.size() > 1000000) throw std::invalid_argument("the arrays make more than a million instances");
  }
  return instances;
}

std::vector<Polygon3> tessellate_cone(const Vec3& base, double base_radius, const Vec3& apex, double apex_radius,
                                      int divisions) {
  std::vector<Polygon3> out;
  add_band(base, std::fabs(base_radius), apex, std::fabs(apex_radius), frame(normalize(apex - base)), 4 * divisions,
           out);
  if (base_radius < 0 || apex_radius < 0) reverse_all(out);
  return out;
}

std::vector<Polygon3> tessellate_sphere(const Vec3& centre, double radius, int divisions) {
  const Vec3 axis{0, 0, 1};
  const auto uw = frame(axis);
  const double r = std::fabs(radius);
  std::vector<Polygon3> out;
  const int bands = 2 * divisions;  // pole to pole is two quarter circles
  for (int j = 0; j < bands; ++j) {
    const double below = std::numbers::pi * (j + 1) / bands, above = std::numbers::pi * j / bands;
    // Exact zeros at the poles, so that the polar bands are triangles.
    const double r_below = j + 1 == bands ? 0 : r * std::sin(below), r_above = j == 0 ? 0 : r * std::sin(above);
    add_band(centre + axis * (r * std::cos(below)), r_below, centre + axis * (r * std::cos(above)), r_above, uw,
             4 * divisions, out);
  }
  if (radius < 0) reverse_all(out);
  return out;
}

std::vector<Polygon3> tessellate_ring(const Vec3& centre, const Vec3& normal, double inner, double outer,
                                      int divisions) {
  const auto uw = frame(normalize(normal));
  const int segments = 4 * divisions;
  std::vector<Polygon3> out;
  for (int k = 0; k < segments; ++k) {
    const Vec3 a = on_circle(centre, uw, outer, k, segments), b = on_circle(centre, uw, outer, k + 1, segments);
    if (inner == 0)
      out.push_back({centre, a, b});
    else
      out.push_back({on_circle(centre, uw, inner, k, segments), a, b, on_circle(centre, uw, inner, k + 1, segments)});
  }
  return out;
}

std::vector<Polygon3> tessellate_torus(const Vec3& centre, const Vec3& normal, double inner, double outer,
                                       int divisions) {
  const Vec3 axis = normalize(normal);
  const auto uw = frame(axis);
  const double tube = (std::fabs(outer) - std::fabs(inner)) / 2, middle = (std::fabs(outer) + std::fabs(inner)) / 2;
  const int segments = 4 * divisions;
  auto point = [&](int around, int across) {
    const double a = 2 * std::numbers::pi * across / segments;
    const Vec3 radial = on_circle({}, uw, 1, around, segments);
    return centre + radial * (middle + tube * std::cos(a)) + axis * (tube * std::sin(a));
  };
  std::vector<Polygon3> out;
  for (int k = 0; k < segments; ++k)
    for (int l = 0; l < segments; ++l)
      out.push_back({point(k, l), point(k + 1, l), point(k + 1, l + 1), point(k, l + 1)});
  if (outer < 0) reverse_all(out);
  return out;
}

std::vector<Polygon3> extrude_prism(const Polygon3& end_face, double length) {
  const Vec3 offset = normalize(newell_normal(end_face)) * -length;
  const size_t n = end_face.size();
  std::vector<Polygon3> out{end_face};
  Polygon3 far;
  for (size_t k = n; k-- > 0;) far.push_back(end_face[k] + offset);
  out.push_back(far);
  for (size_t k = 0; k < n; ++k) {
    const Vec3& a = end_face[k];
    const Vec3& b = end_face[(k + 1) % n];
    out.push_back({a, a + offset, b + offset, b});
  }
  return out;
}

}  // namespace hrad
