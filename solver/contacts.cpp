#include "contacts.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "parallel.h"
#include "ray_caster.h"
#include "sampling.h"

namespace hrad {

namespace {

struct Point2 {
  double x = 0, y = 0;
};

double cross2(const Point2& a, const Point2& b, const Point2& c) {  // (b - a) x (c - a)
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// A patch's plane with axes in it; counter-clockwise about the normal is counter-clockwise in 2D.
struct Frame {
  Vec3 origin, u, v, normal;

  Point2 project(const Vec3& p) const { return {dot(p - origin, u), dot(p - origin, v)}; }
  double height(const Vec3& p) const { return dot(p - origin, normal); }
};

Frame frame_of(const Patch& p) {
  const Vec3 u = normalize(p.shape.vertex[1] - p.shape.vertex[0]);
  return {p.shape.vertex[0], u, cross(p.normal, u), p.normal};
}

// A piece's corner, in the plane and in space: corners made by cuts are interpolated along the
// piece's edges, so that those on the patch's outline stay exactly on it.
struct Corner {
  Point2 at;
  Vec3 point;
};
using Piece = std::vector<Corner>;  // convex, counter-clockwise

struct Cut {
  Point2 a, b;
};

// Whether patch q lies in the slab |height| <= tolerance about frame's plane.
bool lies_in_slab(const Patch& q, const Frame& f, double tolerance) {
  const auto corners = q.shape.vertices();
  return std::all_of(corners.begin(), corners.end(),
                     [&](const Vec3& p) { return std::fabs(f.height(p)) <= tolerance; });
}

// Where patch q crosses the slab |height| <= tolerance about frame's plane: the cuts it makes
// there (its outline if it lies in the slab, else the segment across it), in the plane.
std::vector<Cut> trace(const Patch& q, const Frame& f, double tolerance) {
  const auto corners = q.shape.vertices();
  std::vector<double> h;
  for (const Vec3& p : corners) {
    const double d = f.height(p);
    h.push_back(std::fabs(d) <= tolerance ? 0.0 : d);
  }
  std::vector<Cut> cuts;
  const size_t n = corners.size();
  if (lies_in_slab(q, f, tolerance)) {
    for (size_t i = 0; i < n; ++i) cuts.push_back({f.project(corners[i]), f.project(corners[(i + 1) % n])});
    return cuts;
  }
  std::vector<Vec3> crossing;
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    if (h[i] == 0) crossing.push_back(corners[i]);
    if (h[i] * h[j] < 0) crossing.push_back(corners[i] + (corners[j] - corners[i]) * (h[i] / (h[i] - h[j])));
  }
  // Of a convex polygon's points in a plane, the two farthest apart bound the rest.
  double longest = 0;
  Cut cut;
  for (size_t i = 0; i < crossing.size(); ++i)
    for (size_t j = i + 1; j < crossing.size(); ++j)
      if (double d = length(crossing[j] - crossing[i]); d > longest) {
        longest = d;
        cut = {f.project(crossing[i]), f.project(crossing[j])};
      }
  if (longest > 0) cuts.push_back(cut);
  return cuts;
}

// Whether point a lies inside convex polygon p (counter-clockwise), its outline included.
bool contains(const std::vector<Point2>& p, const Point2& a) {
  for (size_t i = 0; i < p.size(); ++i)
    if (cross2(p[i], p[(i + 1) % p.size()], a) < 0) return false;
  return p.size() >= 3;
}

// Length of the part of segment ab inside a convex piece.
double length_inside(const Piece& piece, const Point2& a, const Point2& b) {
  double t0 = 0, t1 = 1;
  for (size_t i = 0; i < piece.size() && t0 < t1; ++i) {
    const Point2& p = piece[i].at;
    const Point2& q = piece[(i + 1) % piece.size()].at;
    const double sa = cross2(p, q, a), sb = cross2(p, q, b);
    if (sa < 0 && sb < 0) return 0;
    if (sa < 0) t0 = std::max(t0, sa / (sa - sb));
    if (sb < 0) t1 = std::min(t1, sa / (sa - sb));
  }
  return t0 < t1 ? (t1 - t0) * std::hypot(b.x - a.x, b.y - a.y) : 0;
}

// Splits piece along the line through cut into the parts on each side, if each reaches beyond
// the tolerance; otherwise returns false and leaves it whole.
bool split(const Piece& piece, const Cut& cut, double tolerance, Piece& left, Piece& right) {
  const double span = std::hypot(cut.b.x - cut.a.x, cut.b.y - cut.a.y);
  std::vector<double> side;
  double lowest = 0, highest = 0;
  for (const Corner& c : piece) {
    side.push_back(cross2(cut.a, cut.b, c.at) / span);
    lowest = std::min(lowest, side.back());
    highest = std::max(highest, side.back());
  }
  if (highest <= tolerance || lowest >= -tolerance) return false;
  const double on_line = 1e-9 * std::max(highest, -lowest);
  left.clear();
  right.clear();
  for (size_t i = 0; i < piece.size(); ++i) {
    const size_t j = (i + 1) % piece.size();
    const double si = std::fabs(side[i]) <= on_line ? 0 : side[i];
    const double sj = std::fabs(side[j]) <= on_line ? 0 : side[j];
    if (si >= 0) left.push_back(piece[i]);
    if (si <= 0) right.push_back(piece[i]);
    if (si * sj < 0) {
      const double t = si / (si - sj);
      const Corner& p = piece[i];
      const Corner& q = piece[j];
      const Corner c{{p.at.x + (q.at.x - p.at.x) * t, p.at.y + (q.at.y - p.at.y) * t},
                     p.point + (q.point - p.point) * t};
      left.push_back(c);
      right.push_back(c);
    }
  }
  return left.size() >= 3 && right.size() >= 3;
}

// A patch's pieces along every other patch's trace, and per piece the face of a patch lying in
// the slab over it (Patch::covered_by), -1 for none.
struct Pieces {
  std::vector<Piece> pieces;
  std::vector<int> covered_by;
};

Pieces cut_patch(const Scene& scene, const RayCaster& caster, int p, double tolerance) {
  const Patch& patch = scene.patches[static_cast<size_t>(p)];
  const Frame f = frame_of(patch);
  Piece whole;
  for (const Vec3& v : patch.shape.vertices()) whole.push_back({f.project(v), v});
  std::vector<Piece> pieces{whole};

  Box box;
  for (const Vec3& v : patch.shape.vertices()) box.extend(v);
  const Vec3 center = midpoint(box.lower, box.upper);
  std::vector<Cut> cuts;
  std::vector<std::pair<int, std::vector<Point2>>> lying_on;  // a face, and its patch's outline in the plane
  for (int q : caster.patches_near(center, box.diagonal() / 2 + tolerance)) {
    if (q == p || q == patch.twin) continue;
    const Patch& other = scene.patches[static_cast<size_t>(q)];
    for (const Cut& c : trace(other, f, tolerance))
      if (length_inside(whole, c.a, c.b) > tolerance) cuts.push_back(c);
    if (lies_in_slab(other, f, tolerance)) {
      std::vector<Point2> outline;
      for (const Vec3& v : other.shape.vertices()) outline.push_back(f.project(v));
      if (cross2(outline[0], outline[1], outline[2]) < 0) std::reverse(outline.begin(), outline.end());
      lying_on.push_back({other.face, std::move(outline)});
    }
  }
  std::stable_sort(cuts.begin(), cuts.end(), [](const Cut& x, const Cut& y) {
    return std::hypot(x.b.x - x.a.x, x.b.y - x.a.y) > std::hypot(y.b.x - y.a.x, y.b.y - y.a.y);
  });
  for (const Cut& c : cuts) {
    std::vector<Piece> next;
    Piece left, right;
    for (const Piece& piece : pieces) {
      if (length_inside(piece, c.a, c.b) > tolerance && split(piece, c, tolerance, left, right)) {
        next.push_back(left);
        next.push_back(right);
      } else {
        next.push_back(piece);
      }
    }
    pieces = std::move(next);
  }
  Pieces result{pieces, std::vector<int>(pieces.size(), -1)};
  for (size_t k = 0; k < pieces.size(); ++k) {
    Point2 mean;  // inside the convex piece, and so inside or outside each outline as a whole
    for (const Corner& c : pieces[k]) mean.x += c.at.x / pieces[k].size(), mean.y += c.at.y / pieces[k].size();
    for (const auto& [face, outline] : lying_on)
      if (contains(outline, mean)) {
        result.covered_by[k] = face;
        break;
      }
  }
  return result;
}

// A convex piece as patch shapes: its corners where it turns, then a fan of quads (any four
// corners of a convex polygon bound a convex quad) ending in a triangle if one is left.
std::vector<Polygon> shapes_of(const Piece& piece) {
  std::vector<Vec3> corner;
  double extent = 0;
  for (const Corner& c : piece) extent = std::max(extent, length(c.point - piece.front().point));
  for (size_t i = 0; i < piece.size(); ++i) {
    const Vec3& before = piece[(i + piece.size() - 1) % piece.size()].point;
    const Vec3& at = piece[i].point;
    const Vec3& after = piece[(i + 1) % piece.size()].point;
    if (length(cross(at - before, after - at)) > 1e-9 * extent * extent) corner.push_back(at);
  }
  std::vector<Polygon> shapes;
  size_t i = 1;
  for (; i + 2 < corner.size(); i += 2) shapes.push_back(make_quad(corner[0], corner[i], corner[i + 1], corner[i + 2]));
  if (i + 1 < corner.size()) shapes.push_back(make_triangle(corner[0], corner[i], corner[i + 1]));
  return shapes;
}

constexpr int kProbeDirections = 64;
constexpr int kOpenAllowed = 2;  // of the directions, those that may leave: light through them is neglected

bool hidden_from(const Scene& scene, const RayCaster& caster, const Vec3& x, const Vec3& normal, double tolerance) {
  const Vec3 origin = x + normal * (4 * caster.offset());
  int open = 0;
  for (int k = 0; k < kProbeDirections && open <= kOpenAllowed; ++k) {
    const double u = (k + 0.5) / kProbeDirections;
    const double v = std::fmod(k * std::numbers::phi, 1.0);
    const Vec3 d = cosine_direction(normal, u, v);
    const auto hit = caster.closest_hit(origin, d);
    if (!hit) {
      ++open;
      continue;
    }
    const Patch& h = scene.patches[static_cast<size_t>(hit->patch)];
    const bool back = dot(d, h.normal) > 0;
    if (!back && !is_black(scene.material(h).emission)) return false;  // lit from within the gap
    if (!back && dot(hit->point - x, normal) > tolerance) ++open;
  }
  return open <= kOpenAllowed;
}

bool hidden(const Scene& scene, const RayCaster& caster, const Polygon& shape, const Vec3& normal, double tolerance) {
  const Vec3 c = centroid(shape);
  if (!hidden_from(scene, caster, c, normal, tolerance)) return false;
  for (const Vec3& v : shape.vertices())
    if (!hidden_from(scene, caster, c + (v - c) * 0.75, normal, tolerance)) return false;
  return true;
}

Polygon reversed(Polygon shape) {
  std::reverse(shape.vertex.begin() + 1, shape.vertex.begin() + shape.count);
  return shape;
}

}  // namespace

void cut_at_contacts(Scene& scene, const ContactOptions& options) {
  const double tolerance = options.tolerance >= 0 ? options.tolerance : 1e-3 * scene.bounds.diagonal();
  scene.contacts = {};
  scene.contacts.tolerance = tolerance;
  if (!options.cut) return;
  scene.contacts.looked_for = true;
  const RayCaster caster(scene);
  const size_t n = scene.patches.size();

  // Per patch, the shapes of its pieces (one patch's twin takes its pieces, mirrored) and which
  // of them are hidden, seen from its own side.
  std::vector<std::vector<Polygon>> shapes(n);
  std::vector<std::vector<int>> covered_by(n);  // per shape
  std::vector<std::vector<char>> hides(n);
  std::vector<char> cut(n, 0);
  parallel_for_index(n, [&](size_t i) {
    const Patch& patch = scene.patches[i];
    if (patch.twin >= 0 && static_cast<size_t>(patch.twin) < i) return;  // its twin's task
    const Pieces pieces = cut_patch(scene, caster, static_cast<int>(i), tolerance);
    cut[i] = pieces.pieces.size() > 1;
    if (cut[i]) {
      for (size_t k = 0; k < pieces.pieces.size(); ++k)
        for (const Polygon& s : shapes_of(pieces.pieces[k]))
          shapes[i].push_back(s), covered_by[i].push_back(pieces.covered_by[k]);
    } else {
      shapes[i] = {patch.shape}, covered_by[i] = {pieces.covered_by[0]};
    }
    auto hidden_pieces = [&](size_t side) {
      const Patch& own = scene.patches[side];
      // Every piece, cut or not: a patch inside another solid touches nothing. A visible one
      // is known after a few open directions.
      const bool testable = is_black(scene.material(own).emission);
      for (const Polygon& s : shapes[side])
        hides[side].push_back(testable && hidden(scene, caster, s, own.normal, tolerance));
    };
    hidden_pieces(i);
    if (patch.twin >= 0) {
      const auto t = static_cast<size_t>(patch.twin);
      cut[t] = cut[i];
      covered_by[t] = covered_by[i];
      for (const Polygon& s : shapes[i]) shapes[t].push_back(reversed(s));
      hidden_pieces(t);
    }
  });

  std::vector<Patch> patches, left_out;
  std::vector<std::vector<int>> made(n);  // the new index of each piece, -1 if hidden
  ContactReport& report = scene.contacts;
  for (size_t i = 0; i < n; ++i) {
    const Patch& old = scene.patches[i];
    if (cut[i]) {
      ++report.cut_patches;
      report.pieces += static_cast<int>(shapes[i].size());
    }
    for (size_t k = 0; k < shapes[i].size(); ++k) {
      if (hides[i][k]) {
        ++report.hidden;
        report.hidden_area += area(shapes[i][k]);
        made[i].push_back(-1);
        Patch gone = old;
        static_cast<Surface&>(gone) = make_surface(shapes[i][k], static_cast<int>(left_out.size()));
        gone.twin = -1;
        left_out.push_back(gone);
        continue;
      }
      Patch piece = old;
      if (cut[i]) static_cast<Surface&>(piece) = make_surface(shapes[i][k]);
      piece.covered_by = covered_by[i][k];
      piece.patch = static_cast<int>(patches.size());
      piece.twin = -1;
      made[i].push_back(piece.patch);
      patches.push_back(piece);
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const int t = scene.patches[i].twin;
    if (t < 0) continue;
    for (size_t k = 0; k < made[i].size(); ++k)
      if (made[i][k] >= 0 && made[static_cast<size_t>(t)][k] >= 0)
        patches[static_cast<size_t>(made[i][k])].twin = made[static_cast<size_t>(t)][k];
  }
  scene.patches = std::move(patches);
  scene.left_out = std::move(left_out);
}

}  // namespace hrad
