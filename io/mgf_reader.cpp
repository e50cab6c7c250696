#include "io/mgf_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "io/cie_color.h"
#include "io/input_error.h"
#include "io/mgf_shapes.h"
#include "io/statements.h"
#include "solver/polygon.h"

namespace hrad {

namespace {

namespace fs = std::filesystem;

struct MgfVertex {
  Vec3 position;
  Vec3 normal;  // zero: none
};

struct MgfMaterial {
  int sides = 2;
  double rd = 0, ed = 0;
  CieColor rd_color, ed_color;
  std::string origin;  // the statement that last changed it
  std::string rd_origin;
  int built = -1;  // its index in SceneInput::materials, while it stays unchanged
};

// MGF's named contexts (c, m, v): "k" alone gives the unnamed default, "k id" recalls id,
// "k id =" defines id afresh, "k id = template" defines it as a copy.
template <typename Value>
struct Contexts {
  std::map<std::string, Value> named;
  Value unnamed;
  Value* current = &unnamed;
  std::string current_name;

  // Returns an error message, or empty.
  std::string select(const std::vector<std::string>& args, const char* kind) {
    if (args.empty()) {
      unnamed = Value{};
      current = &unnamed;
      current_name.clear();
      return {};
    }
    if (args.size() == 1) {
      auto it = named.find(args[0]);
      if (it == named.end()) return std::string(kind) + " '" + args[0] + "' is not defined";
      current = &it->second;
      current_name = args[0];
      return {};
    }
    if (args[1] != "=" || args.size() > 3)
      return std::string("expected '") + kind + " id', '" + kind + " id =' or '" + kind + " id = template'";
    Value value{};
    if (args.size() == 3) {
      auto it = named.find(args[2]);
      if (it == named.end()) return std::string(kind) + " '" + args[2] + "' is not defined";
      value = it->second;
    }
    current = &(named[args[0]] = value);
    current_name = args[0];
    return {};
  }
};

struct File {
  std::string path, shown;
  std::vector<Statement> statements;
  std::vector<size_t> block_end;  // for an xf with arguments: the index of its ending xf
};

const std::map<std::string, std::string>& unmodelled_entities() {
  static const std::map<std::string, std::string> names = {
      {"rs", "rs (specular reflection)"}, {"ts", "ts (specular transmission)"},   {"td", "td (diffuse transmission)"},
      {"ir", "ir (index of refraction)"}, {"ies", "ies (IES luminaire include)"},
  };
  return names;
}

class Reader {
 public:
  Reader(const MgfOpener& open, const MgfOptions& options) : open_(open), options_(options) {}

  SceneInput read(const std::string& path) {
    top_group_ = fs::path(path).stem().string();
    const File& file = load(path);
    run(file, 0, file.statements.size());
    if (input_.faces.empty()) throw InputError(file.shown, 0, "no surfaces (f, sph, cyl, cone, ring, torus, prism)");
    return std::move(input_);
  }

 private:
  [[noreturn]] void fail(const File& file, int line, const std::string& message) const {
    std::string text = message;
    for (auto it = includes_.rbegin(); it != includes_.rend(); ++it) text += "\n  included from " + *it;
    throw InputError(file.shown, line, text);
  }

  std::string where(const File& file, int line) const { return file.shown + ":" + std::to_string(line); }

  const File& load(const std::string& path) {
    if (auto it = files_.find(path); it != files_.end()) return it->second;
    MgfSource source = open_(path);
    if (!source.stream) {
      File missing{path, source.shown.empty() ? path : source.shown, {}, {}};
      fail(missing, 0, "cannot open for reading");
    }
    File file{path, source.shown, {}, {}};
    for_each_statement(*source.stream, '#', false, [&](Statement s) { file.statements.push_back(std::move(s)); });
    // Transforms must balance within a file (MGF 2.2.2): match them once, here.
    file.block_end.assign(file.statements.size(), 0);
    std::vector<size_t> open_blocks;
    for (size_t k = 0; k < file.statements.size(); ++k) {
      const Statement& s = file.statements[k];
      if (s.keyword != "xf") continue;
      if (!s.args.empty()) {
        open_blocks.push_back(k);
      } else if (open_blocks.empty()) {
        fail(file, s.line, "xf ends a transform that was not begun in this file");
      } else {
        file.block_end[open_blocks.back()] = k;
        open_blocks.pop_back();
      }
    }
    if (!open_blocks.empty())
      fail(file, file.statements[open_blocks.back()].line, "this xf is never ended (a lone 'xf') in this file");
    return files_.emplace(path, std::move(file)).first->second;
  }

  void run(const File& file, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
      const Statement& s = file.statements[k];
      if (++statements_run_ > options_.max_statements)
        fail(file, s.line,
             "the arrays and includes run more than " + std::to_string(options_.max_statements) + " statements");
      try {
        if (s.keyword == "xf") {
          const size_t block_end = file.block_end[k];
          for (const Similarity& t : transform_instances(s.args)) {
            transforms_.push_back(compose(transforms_.back(), t));
            run(file, k + 1, block_end);
            transforms_.pop_back();
          }
          k = block_end;
        } else if (s.keyword == "i") {
          include(file, s);
        } else {
          entity(file, s);
        }
      } catch (const std::invalid_argument& e) {
        fail(file, s.line, s.keyword + ": " + e.what());
      }
    }
  }

  void include(const File& file, const Statement& s) {
    if (s.args.empty()) fail(file, s.line, "i needs a file name");
    const std::string path = (fs::path(file.path).parent_path() / s.args[0]).lexically_normal().string();
    if (std::find(active_.begin(), active_.end(), path) != active_.end() || path == file.path)
      fail(file, s.line, "'" + s.args[0] + "' includes itself");
    if (includes_.size() >= 64) fail(file, s.line, "includes nest more than 64 deep");
    const std::vector<Similarity> placed = transform_instances(s.args, 1);
    includes_.push_back(where(file, s.line));
    active_.push_back(file.path);
    const File& included = load(path);
    const size_t objects = objects_.size();
    for (const Similarity& t : placed) {
      transforms_.push_back(compose(transforms_.back(), t));
      run(included, 0, included.statements.size());
      transforms_.pop_back();
      objects_.resize(objects);  // an object left open by the included file ends with it
    }
    active_.pop_back();
    includes_.pop_back();
  }

  double number(const File& file, const Statement& s, size_t k) const {
    if (k >= s.args.size()) fail(file, s.line, s.keyword + " needs more arguments");
    double v = 0;
    if (!to_number(s.args[k], v) || !std::isfinite(v))
      fail(file, s.line, s.keyword + ": '" + s.args[k] + "' is not a finite number");
    return v;
  }

  void expect_args(const File& file, const Statement& s, size_t n, const char* usage) const {
    if (s.args.size() != n) fail(file, s.line, "expected '" + std::string(usage) + "'");
  }

  const MgfVertex& vertex(const File& file, const Statement& s, size_t k) const {
    auto it = vertices_.named.find(s.args[k]);
    if (it == vertices_.named.end()) fail(file, s.line, "vertex '" + s.args[k] + "' is not defined");
    return it->second;
  }

  void count_unmodelled(const std::string& what, const File& file, int line) {
    count_unmodelled_at(what, where(file, line));
  }

  void count_unmodelled_at(const std::string& what, const std::string& first) {
    auto it = std::find_if(input_.unmodelled.begin(), input_.unmodelled.end(),
                           [&](const Unmodelled& u) { return u.what == what; });
    if (it == input_.unmodelled.end()) {
      input_.unmodelled.push_back({what, 0, first});
      it = input_.unmodelled.end() - 1;
    }
    ++it->count;
  }

  MgfMaterial& changed_material(const File& file, const Statement& s) {
    MgfMaterial& m = *materials_.current;
    m.built = -1;
    m.origin = where(file, s.line);
    return m;
  }

  void entity(const File& file, const Statement& s) {
    const std::string& k = s.keyword;
    if (k == "o") {
      if (!s.args.empty())
        objects_.push_back(s.args[0]);
      else if (objects_.empty())
        fail(file, s.line, "o ends an object that was not begun");
      else
        objects_.pop_back();
    } else if (!color_entity(file, s) && !material_entity(file, s) && !vertex_entity(file, s) &&
               !surface_entity(file, s)) {
      count_unmodelled("unknown entity '" + InputError::printable(k.substr(0, 40)) + "' (ignored, as MGF parsers do)",
                       file, s.line);
    }
  }

  // c, cxy, cspec, cct, cmix: the current colour.
  bool color_entity(const File& file, const Statement& s) {
    const std::string& k = s.keyword;
    if (k == "c") {
      if (auto error = colors_.select(s.args, "colour"); !error.empty()) fail(file, s.line, error);
    } else if (k == "cxy") {
      expect_args(file, s, 2, "cxy x y");
      const double x = number(file, s, 0), y = number(file, s, 1);
      if (!(x >= 0 && y >= 0 && x + y <= 1)) fail(file, s.line, "cxy: (x, y) must have x, y >= 0 and x + y <= 1");
      *colors_.current = from_chromaticity(x, y);
    } else if (k == "cspec") {
      if (s.args.size() < 4) fail(file, s.line, "expected 'cspec l_min l_max v1 v2 ...'");
      const double l_min = number(file, s, 0), l_max = number(file, s, 1);
      if (!(l_min < l_max)) fail(file, s.line, "cspec: l_min must be below l_max");
      std::vector<double> samples;
      for (size_t i = 2; i < s.args.size(); ++i) samples.push_back(number(file, s, i));
      *colors_.current = from_spectrum(l_min, l_max, samples);
    } else if (k == "cct") {
      expect_args(file, s, 1, "cct temperature");
      const double t = number(file, s, 0);
      if (!(t >= 100 && t <= 1e6)) fail(file, s.line, "cct: temperature must be between 100 and 1e6 K");
      *colors_.current = from_black_body(t);
    } else if (k == "cmix") {
      if (s.args.size() < 2 || s.args.size() % 2 != 0) fail(file, s.line, "expected 'cmix w1 c1 w2 c2 ...'");
      std::vector<double> weights;
      std::vector<CieColor> colors;
      for (size_t i = 0; i < s.args.size(); i += 2) {
        weights.push_back(number(file, s, i));
        auto it = colors_.named.find(s.args[i + 1]);
        if (it == colors_.named.end()) fail(file, s.line, "colour '" + s.args[i + 1] + "' is not defined");
        if (!(it->second.Y > 0)) fail(file, s.line, "colour '" + s.args[i + 1] + "' has no luminance (y = 0)");
        colors.push_back(it->second);
      }
      *colors_.current = mix(weights, colors);
    } else {
      return false;
    }
    return true;
  }

  // m and its fields; what hrad does not model is counted.
  bool material_entity(const File& file, const Statement& s) {
    const std::string& k = s.keyword;
    if (k == "m") {
      if (auto error = materials_.select(s.args, "material"); !error.empty()) fail(file, s.line, error);
      if (s.args.size() != 1) materials_.current->origin = where(file, s.line);
    } else if (k == "sides") {
      expect_args(file, s, 1, "sides {1|2}");
      if (s.args[0] != "1" && s.args[0] != "2") fail(file, s.line, "sides must be 1 or 2");
      changed_material(file, s).sides = s.args[0][0] - '0';
    } else if (k == "rd" || k == "ed") {
      expect_args(file, s, 1, k == "rd" ? "rd rho_d" : "ed epsilon_d");
      const double v = number(file, s, 0);
      CieColor color = *colors_.current;
      if (v != 0 && !(color.Y > 0)) {  // MGF files have them; a photometric quantity cannot
        color = CieColor{};
        count_unmodelled("colours without luminance (cxy with y = 0), taken as neutral grey", file, s.line);
      }
      MgfMaterial& m = changed_material(file, s);
      if (k == "rd") {
        if (!(v >= 0 && v < 1)) fail(file, s.line, "rd must be in [0, 1) (a reflectance >= 1 creates energy)");
        m.rd = v, m.rd_color = color, m.rd_origin = m.origin;
      } else {
        if (!(v >= 0)) fail(file, s.line, "ed must be >= 0");
        m.ed = v, m.ed_color = color;
      }
    } else if (unmodelled_entities().count(k)) {
      for (size_t i = 0; k != "ies" && i < s.args.size(); ++i) number(file, s, i);
      const bool vacuum = k == "ir" && s.args.size() == 2 && number(file, s, 0) == 1 && number(file, s, 1) == 0;
      const bool nothing = k != "ies" && k != "ir" && !s.args.empty() && number(file, s, 0) == 0;
      if (!vacuum && !nothing) count_unmodelled(unmodelled_entities().at(k), file, s.line);
    } else {
      return false;
    }
    return true;
  }

  // v, p, n: the current vertex.
  bool vertex_entity(const File& file, const Statement& s) {
    const std::string& k = s.keyword;
    if (k == "v") {
      if (auto error = vertices_.select(s.args, "vertex"); !error.empty()) fail(file, s.line, error);
    } else if (k == "p" || k == "n") {
      expect_args(file, s, 3, k == "p" ? "p x y z" : "n dx dy dz");
      const Vec3 v{number(file, s, 0), number(file, s, 1), number(file, s, 2)};
      if (k == "p")
        vertices_.current->position = v;
      else
        vertices_.current->normal = length(v) > 0 ? normalize(v) : Vec3{};
    } else {
      return false;
    }
    return true;
  }

  // f and the primitives, in the current material and transform.
  bool surface_entity(const File& file, const Statement& s) {
    const std::string& k = s.keyword;
    if (k == "f") {
      if (s.args.size() < 3) fail(file, s.line, "a face needs at least 3 vertices");
      Polygon3 polygon;
      bool normals = false;
      for (size_t i = 0; i < s.args.size(); ++i) {
        const MgfVertex& v = vertex(file, s, i);
        polygon.push_back(v.position);
        normals = normals || length(v.normal) > 0;
      }
      if (normals) count_unmodelled("vertex normals on faces (patches are flat)", file, s.line);
      add_surfaces(file, s, {polygon});
    } else if (k == "sph") {
      expect_args(file, s, 2, "sph vc radius");
      const double r = number(file, s, 1);
      if (r == 0) fail(file, s.line, "a sphere's radius must not be zero");
      add_surfaces(file, s, tessellate_sphere(vertex(file, s, 0).position, r, options_.curve_divisions), true);
    } else if (k == "cyl" || k == "cone") {
      const bool cyl = k == "cyl";
      expect_args(file, s, cyl ? 3 : 4, cyl ? "cyl v1 radius v2" : "cone v1 rad1 v2 rad2");
      const double r1 = number(file, s, 1), r2 = cyl ? r1 : number(file, s, 3);
      const Vec3 a = vertex(file, s, 0).position, b = vertex(file, s, 2).position;
      if (length(a - b) == 0) fail(file, s.line, k + ": the two end vertices are at the same point");
      if (r1 * r2 < 0) fail(file, s.line, "cone: the radii must not have opposite signs");
      if (r1 == 0 && r2 == 0) fail(file, s.line, k + ": a radius must not be zero");
      add_surfaces(file, s, tessellate_cone(a, r1, b, r2, options_.curve_divisions));
    } else if (k == "ring" || k == "torus") {
      expect_args(file, s, 3, k == "ring" ? "ring vc rmin rmax" : "torus vc rmin rmax");
      const MgfVertex& c = vertex(file, s, 0);
      if (length(c.normal) == 0) fail(file, s.line, k + ": vertex '" + s.args[0] + "' has no normal (n)");
      const double r0 = number(file, s, 1), r1 = number(file, s, 2);
      if (k == "ring") {
        if (!(r0 >= 0 && r1 > r0)) fail(file, s.line, "ring: needs 0 <= rmin < rmax");
        add_surfaces(file, s, tessellate_ring(c.position, c.normal, r0, r1, options_.curve_divisions));
      } else {
        if (r0 * r1 < 0 || !(std::fabs(r1) > std::fabs(r0)))
          fail(file, s.line, "torus: needs |rmin| < |rmax|, both of one sign");
        add_surfaces(file, s, tessellate_torus(c.position, c.normal, r0, r1, options_.curve_divisions), true);
      }
    } else if (k == "prism") {
      if (s.args.size() < 4) fail(file, s.line, "expected 'prism v1 v2 v3 ... length'");
      Polygon3 end_face;
      for (size_t i = 0; i + 1 < s.args.size(); ++i) end_face.push_back(vertex(file, s, i).position);
      const double length = number(file, s, s.args.size() - 1);
      if (length == 0 || hrad::length(newell_normal(end_face)) == 0)
        fail(file, s.line, "prism: needs a non-zero length and an end face of non-zero area");
      add_surfaces(file, s, extrude_prism(end_face, length), true);
    } else {
      return false;
    }
    return true;
  }

  int current_material(const File& file, const Statement& s) {
    MgfMaterial& m = *materials_.current;
    if (m.built >= 0) return m.built;
    Rgb rho = to_rgb(m.rd_color, m.rd);
    const Rgb emission = to_rgb(m.ed_color, m.ed / white_efficacy_lm_per_w);
    // A saturated colour can leave the RGB gamut: negative channels become 0, and a channel
    // of 1 or more is scaled down with the others, keeping the hue, to the reflectance rd.
    if (min_channel(rho) < 0 || max_channel(rho) >= 1) {
      rho = {std::max(rho.r, 0.0), std::max(rho.g, 0.0), std::max(rho.b, 0.0)};
      if (max_channel(rho) >= 1) rho = rho * (m.rd / max_channel(rho));
      count_unmodelled_at("reflectances outside the RGB gamut, brought in", m.rd_origin);
    }
    Material built;
    built.name = materials_.current_name.empty() ? "(unnamed)" : materials_.current_name;
    built.reflectance = rho;
    built.emission = {std::max(emission.r, 0.0), std::max(emission.g, 0.0), std::max(emission.b, 0.0)};
    built.origin = m.origin.empty() ? where(file, s.line) : m.origin;
    // A library included by several files defines its materials again each time: one copy.
    auto same = std::find_if(input_.materials.begin(), input_.materials.end(), [&](const Material& other) {
      return other.name == built.name && is_black(other.reflectance - built.reflectance) &&
             is_black(other.emission - built.emission);
    });
    m.built = static_cast<int>(same - input_.materials.begin());
    if (same == input_.materials.end()) input_.materials.push_back(built);
    return m.built;
  }

  int current_group() {
    std::string name = top_group_;
    for (const std::string& o : objects_) name += "/" + o;
    auto [it, inserted] = group_index_.emplace(name, static_cast<int>(input_.groups.size()));
    if (inserted) input_.groups.push_back(name);
    return it->second;
  }

  // closed: a solid (sph, torus, prism) whose other side no light can reach, so that it is one-sided
  // whatever its material says.
  void add_surfaces(const File& file, const Statement& s, const std::vector<Polygon3>& polygons, bool closed = false) {
    const Similarity& t = transforms_.back();
    const int material = current_material(file, s), group = current_group();
    std::string origin = where(file, s.line);
    for (auto it = includes_.rbegin(); it != includes_.rend(); ++it) origin += " (included from " + *it + ")";
    if (input_.faces.size() + polygons.size() > options_.max_faces)
      fail(file, s.line,
           "the scene passes " + std::to_string(options_.max_faces) +
               " faces (arrays and includes multiply what they hold)");
    for (const Polygon3& polygon : polygons) {
      InputFace face;
      face.vertices.reserve(polygon.size());
      for (const Vec3& p : polygon) face.vertices.push_back(t.apply(p));
      if (t.mirrors()) std::reverse(face.vertices.begin(), face.vertices.end());
      face.material = material;
      face.group = group;
      face.origin = origin;
      face.two_sided = materials_.current->sides == 2 && !closed;
      input_.faces.push_back(std::move(face));
    }
    if (closed && materials_.current->sides == 2)
      count_unmodelled("other sides of closed solids (sph, torus, prism), which no light reaches", file, s.line);
  }

  const MgfOpener& open_;
  MgfOptions options_;
  SceneInput input_;
  std::map<std::string, File> files_;  // each file read once, however often it is included
  Contexts<MgfVertex> vertices_;
  Contexts<CieColor> colors_;
  Contexts<MgfMaterial> materials_;
  std::vector<Similarity> transforms_{Similarity{}};
  std::vector<std::string> objects_;
  std::map<std::string, int> group_index_;
  std::string top_group_;
  std::vector<std::string> includes_;  // "file:line" of each include in effect
  std::vector<std::string> active_;    // the files those includes are in
  std::size_t statements_run_ = 0;
};

}  // namespace

SceneInput read_mgf(const std::string& path, const MgfOpener& open, const MgfOptions& options) {
  if (options.curve_divisions < 1 || options.curve_divisions > 64)
    throw std::invalid_argument("curve divisions must be from 1 to 64");
  return Reader(open, options).read(path);
}

}  // namespace hrad
