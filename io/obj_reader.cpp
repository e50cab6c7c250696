#include "io/obj_reader.h"

#include <charconv>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "io/input_error.h"
#include "io/statements.h"

namespace hrad {

namespace {

Rgb parse_color(const Statement& line, const std::string& file, int number) {
  if (line.args.size() != 1 && line.args.size() != 3)
    throw InputError(file, number,
                     line.keyword + " needs 1 or 3 numbers (r [g b]), got " + std::to_string(line.args.size()));
  double r = parse_number(line.args[0], file, number);
  if (line.args.size() == 1) return {r, r, r};
  return {r, parse_number(line.args[1], file, number), parse_number(line.args[2], file, number)};
}

bool all_in(const Rgb& c, double low, double high_exclusive) {
  for (int k = 0; k < 3; ++k)
    if (!(c[k] >= low && c[k] < high_exclusive)) return false;
  return true;
}

void read_mtl(std::istream& in, const std::string& file, std::vector<Material>& materials,
              std::map<std::string, int>& by_name) {
  int current = -1;  // index: the vector grows
  for_each_statement(in, '#', true, [&](const Statement& line) {
    const int number = line.line;
    const std::string origin = file + ":" + std::to_string(number);
    if (line.keyword == "newmtl") {
      if (line.args.size() != 1) throw InputError(file, number, "newmtl needs one name");
      auto [it, inserted] = by_name.emplace(line.args[0], static_cast<int>(materials.size()));
      if (!inserted) throw InputError(file, number, "material '" + line.args[0] + "' is defined twice");
      materials.push_back({line.args[0], {}, {}, origin});
      current = static_cast<int>(materials.size()) - 1;
    } else if (line.keyword == "Kd" || line.keyword == "Ke") {
      if (current < 0) throw InputError(file, number, line.keyword + " before any newmtl");
      Material& m = materials[current];
      Rgb color = parse_color(line, file, number);
      if (line.keyword == "Kd") {
        if (!all_in(color, 0, 1))
          throw InputError(
              file, number,
              "material '" + m.name + "': Kd components must be in [0, 1) (a reflectance >= 1 creates energy)");
        m.reflectance = color;
        m.origin = origin;
      } else {
        if (!all_in(color, 0, INFINITY))
          throw InputError(file, number, "material '" + m.name + "': Ke components must be finite and >= 0");
        m.emission = color * 3.14159265358979323846;  // E = pi * L_e
      }
    }
    // Other statements (Ka, Ks, Ns, illum, maps, ...) do not concern a diffuse solver.
  });
}

const std::set<std::string>& ignored_obj_statements() {
  static const std::set<std::string> ignored = {
      "vt",        "vn",    "vp",       "s",        "l",      "p",   "mg",   "lod",   "usemap", "maplib", "shadow_obj",
      "trace_obj", "bevel", "c_interp", "d_interp", "cstype", "deg", "bmat", "step",  "curv",   "curv2",  "surf",
      "parm",      "trim",  "hole",     "scrv",     "sp",     "end", "con",  "ctech", "stech",  "call",   "csh"};
  return ignored;
}

}  // namespace

SceneInput read_obj(std::istream& obj, const std::string& name, const MtlOpener& open_mtl) {
  SceneInput scene;
  std::map<std::string, int> material_index;
  std::map<std::string, int> group_index;
  std::vector<Vec3> positions;
  // Faces keep their raw indices until the end: OBJ allows forward references.
  struct PendingFace {
    std::vector<long> index;
    int line;
  };
  std::vector<PendingFace> pending;
  int material = -1, group = 0;
  scene.groups.push_back("default");
  group_index["default"] = 0;

  auto default_material = [&] {
    auto [it, inserted] = material_index.emplace("default", static_cast<int>(scene.materials.size()));
    if (inserted) scene.materials.push_back({"default", {0.5, 0.5, 0.5}, {}, name});
    return it->second;
  };

  for_each_statement(obj, '#', true, [&](const Statement& line) {
    const int number = line.line;
    const auto& k = line.keyword;
    if (k == "v") {
      if (line.args.size() < 3 || line.args.size() > 4)
        throw InputError(name, number, "a vertex needs 3 coordinates (x y z [w])");
      Vec3 p{parse_number(line.args[0], name, number), parse_number(line.args[1], name, number),
             parse_number(line.args[2], name, number)};
      if (!is_finite(p)) throw InputError(name, number, "vertex has a NaN or infinite coordinate");
      positions.push_back(p);
    } else if (k == "f") {
      if (line.args.size() < 3) throw InputError(name, number, "a face needs at least 3 vertices");
      PendingFace face{{}, number};
      for (const std::string& token : line.args) {
        std::string position = token.substr(0, token.find('/'));
        long index = 0;
        auto [end, error] = std::from_chars(position.data(), position.data() + position.size(), index);
        if (error != std::errc() || end != position.data() + position.size() || index == 0)
          throw InputError(name, number, "'" + token + "' is not a vertex reference (indices start at 1)");
        if (index < 0) index += static_cast<long>(positions.size()) + 1;  // relative to the last vertex
        if (index <= 0)
          throw InputError(name, number, "relative vertex index " + position + " refers before the first vertex");
        face.index.push_back(index);
      }
      if (material < 0) material = default_material();
      pending.push_back(face);
      scene.faces.push_back({{}, material, group, name + ":" + std::to_string(number)});
    } else if (k == "o" || k == "g") {
      std::string group_name;
      for (const std::string& part : line.args) group_name += (group_name.empty() ? "" : " ") + part;
      if (group_name.empty()) group_name = "default";
      auto [it, inserted] = group_index.emplace(group_name, static_cast<int>(scene.groups.size()));
      if (inserted) scene.groups.push_back(group_name);
      group = it->second;
    } else if (k == "usemtl") {
      if (line.args.size() != 1) throw InputError(name, number, "usemtl needs one material name");
      auto it = material_index.find(line.args[0]);
      if (it == material_index.end())
        throw InputError(name, number, "material '" + line.args[0] + "' is not defined by any mtllib before it");
      material = it->second;
    } else if (k == "mtllib") {
      if (line.args.empty()) throw InputError(name, number, "mtllib needs a file name");
      for (const std::string& library : line.args) {
        MtlSource mtl = open_mtl(library);
        if (!mtl.stream) throw InputError(name, number, "cannot open material library '" + library + "'");
        read_mtl(*mtl.stream, mtl.name, scene.materials, material_index);
      }
    } else if (!ignored_obj_statements().count(k)) {
      throw InputError(name, number, "unknown statement '" + k + "'");
    }
  });

  for (size_t f = 0; f < pending.size(); ++f) {
    for (long index : pending[f].index) {
      if (index > static_cast<long>(positions.size()))
        throw InputError(name, pending[f].line,
                         "vertex index " + std::to_string(index) + " is out of range (the file has " +
                             std::to_string(positions.size()) + " vertices)");
      scene.faces[f].vertices.push_back(positions[index - 1]);
    }
  }
  if (scene.faces.empty()) throw InputError(name, 0, "no faces");
  return scene;
}

}  // namespace hrad
