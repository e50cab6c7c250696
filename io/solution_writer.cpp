#include "io/solution_writer.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "io/atomic_file.h"
#include "solver/reconstruction.h"

namespace hrad {

namespace {

using PointKey = std::tuple<int, double, double, double>;  // (patch, x, y, z): shared within a patch

// The element arrays of docs/output.md, filled one cell at a time.
class ElementArrays {
 public:
  ElementArrays(vtkIdType cells, bool stochastic) : stochastic_(stochastic) {
    stderr_->SetNumberOfTuples(cells);
    stderr_->SetComponentName(0, "R");
    stderr_->SetComponentName(1, "G");
    stderr_->SetComponentName(2, "B");
    for (vtkDoubleArray* a :
         {radiosity_.Get(), luminance_.Get(), emission_.Get(), reflectance_.Get(), area_.Get(), entropy_.Get(),
          mutual_information_.Get(), delta_.Get(), delta_density_.Get(), oracle_.Get()})
      a->SetNumberOfTuples(cells);
    radiosity_->SetComponentName(0, "R");
    radiosity_->SetComponentName(1, "G");
    radiosity_->SetComponentName(2, "B");
    for (vtkIntArray* a : {level_.Get(), patch_id_.Get(), face_id_.Get(), covered_by_.Get(), element_id_.Get(),
                           parent_id_.Get(), n_links_.Get()})
      a->SetNumberOfTuples(cells);
    level_->SetName("level");
    patch_id_->SetName("patch_id");
    face_id_->SetName("face_id");
    covered_by_->SetName("covered_by");
    element_id_->SetName("element_id");
    parent_id_->SetName("parent_id");
    n_links_->SetName("n_links");
  }

  void set(vtkIdType c, const Scene& scene, const Solution& s, int e, int n_links) {
    const Element& el = s.hierarchy.elements[e];
    const Material& m = scene.material(scene.patches[el.surface.patch]);
    const ElementFields& f = s.fields[e];
    radiosity_->SetTuple3(c, el.radiosity.r, el.radiosity.g, el.radiosity.b);
    luminance_->SetValue(c, luminance(el.radiosity));
    emission_->SetTuple3(c, m.emission.r, m.emission.g, m.emission.b);
    reflectance_->SetTuple3(c, m.reflectance.r, m.reflectance.g, m.reflectance.b);
    area_->SetValue(c, el.surface.area);
    level_->SetValue(c, el.level);
    patch_id_->SetValue(c, el.surface.patch);
    face_id_->SetValue(c, scene.patches[el.surface.patch].face);
    covered_by_->SetValue(c, scene.patches[el.surface.patch].covered_by);
    element_id_->SetValue(c, e);
    parent_id_->SetValue(c, el.parent);
    n_links_->SetValue(c, n_links);
    entropy_->SetValue(c, f.entropy);
    mutual_information_->SetValue(c, f.mutual_information);
    delta_->SetValue(c, f.delta);
    delta_density_->SetValue(c, f.delta / el.surface.area);
    oracle_->SetValue(c, f.oracle);
    if (stochastic_) {
      const Rgb& e_b = s.radiosity_stderr[e];
      stderr_->SetTuple3(c, e_b.r, e_b.g, e_b.b);
    }
  }

  void add_to(vtkUnstructuredGrid* grid) {
    for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{
             radiosity_, luminance_, emission_, reflectance_, area_, level_, patch_id_, face_id_, covered_by_,
             element_id_, parent_id_, n_links_, entropy_, mutual_information_, delta_, delta_density_, oracle_})
      grid->GetCellData()->AddArray(a);
    if (stochastic_) grid->GetCellData()->AddArray(stderr_);
  }

 private:
  vtkNew<vtkDoubleArray> radiosity_ = make_array("radiosity", 3, 0), luminance_ = make_array("luminance", 1, 0);
  vtkNew<vtkDoubleArray> emission_ = make_array("emission", 3, 0), reflectance_ = make_array("reflectance", 3, 0);
  vtkNew<vtkDoubleArray> area_ = make_array("area", 1, 0), entropy_ = make_array("entropy", 1, 0);
  vtkNew<vtkDoubleArray> mutual_information_ = make_array("mutual_information", 1, 0);
  vtkNew<vtkDoubleArray> delta_ = make_array("delta", 1, 0), delta_density_ = make_array("delta_density", 1, 0);
  vtkNew<vtkDoubleArray> oracle_ = make_array("oracle", 1, 0);
  vtkNew<vtkIntArray> level_, patch_id_, face_id_, covered_by_, element_id_, parent_id_, n_links_;
  bool stochastic_;  // hmcr: each element's standard error too
  vtkNew<vtkDoubleArray> stderr_ = make_array("radiosity_stderr", 3, 0);
};

std::vector<int> links_per_receiver(const Solution& s) {
  std::vector<int> n(s.hierarchy.elements.size(), 0);
  for (const Link& l : s.links) ++n[l.receiver];
  return n;
}

vtkSmartPointer<vtkUnstructuredGrid> elements_grid(const Scene& scene, const Solution& s, const std::vector<int>& ids) {
  const auto cells = static_cast<vtkIdType>(ids.size());
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  std::map<PointKey, vtkIdType> point_id;
  ElementArrays arrays(cells, !s.radiosity_stderr.empty());
  const std::vector<int> n_links = links_per_receiver(s);
  grid->Allocate(cells);
  for (vtkIdType c = 0; c < cells; ++c) {
    const Element& el = s.hierarchy.elements[ids[c]];
    vtkIdType vertex[4];
    for (int k = 0; k < el.surface.shape.count; ++k) {
      const Vec3& v = el.surface.shape.vertex[k];
      auto [it, inserted] = point_id.emplace(PointKey{el.surface.patch, v.x, v.y, v.z}, points->GetNumberOfPoints());
      if (inserted) points->InsertNextPoint(v.x, v.y, v.z);
      vertex[k] = it->second;
    }
    grid->InsertNextCell(el.surface.shape.count == 3 ? VTK_TRIANGLE : VTK_QUAD, el.surface.shape.count, vertex);
    arrays.set(c, scene, s, ids[c], n_links[ids[c]]);
  }
  grid->SetPoints(points);
  arrays.add_to(grid);
  return grid;
}

// Whether two patches are one smooth surface for shading: same material, same plane (within a
// degree and a millionth of the scene), so that radiosity may be averaged across their seam. The
// patches of one face are (the two triangles of a quad bent out of plane, as the Cornell box's
// left wall, meet at a crease of 0.3 degrees, 1 mm off each other's plane), but for a piece
// that another face covers (Patch::covered_by) and those around it: with a two-sided light
// 1 cm under a ceiling (../shared's cube.mgf), the ceiling above it, lit by the light's back,
// raised the points of its outline, and Gouraud read 198% against 13% flat.
bool smooth_across(const Scene& scene, int p, int q) {
  if (p == q) return true;
  const Patch &a = scene.patches[p], &b = scene.patches[q];
  if (a.material != b.material || a.covered_by != b.covered_by ||
      dot(a.normal, b.normal) < std::cos(std::numbers::pi / 180))
    return false;
  if (a.face == b.face) return true;
  const Vec3 size = scene.bounds.upper - scene.bounds.lower;
  return std::fabs(dot(a.normal, b.centroid - a.centroid)) <= 1e-6 * length(size);
}

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

void write_collection(const std::filesystem::path& path, const std::string& type, const std::string& body) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"" << type
        << "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        << body << "</VTKFile>\n";
    if (!out) throw std::runtime_error(path.string() + ": cannot write");
  });
}

// Whether p lies on the polygon's outline: at a corner or on an edge, within rounding.
bool on_outline(const Vec3& p, const Polygon& shape, double near) {
  return distance_to_outline(p, shape.vertices()) <= near;
}

}  // namespace

vtkSmartPointer<vtkUnstructuredGrid> leaves_grid(const Scene& scene, const Solution& s) {
  const auto& elements = s.hierarchy.elements;
  std::vector<int> leaves;
  for (size_t e = 0; e < elements.size(); ++e)
    if (elements[e].is_leaf()) leaves.push_back(static_cast<int>(e));
  const auto cells = static_cast<vtkIdType>(leaves.size());

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  std::map<PointKey, vtkIdType> point_id;
  std::vector<int> point_patch;
  for (int e : leaves)
    for (const Vec3& v : elements[e].surface.shape.vertices()) {
      const int patch = elements[e].surface.patch;
      if (point_id.emplace(PointKey{patch, v.x, v.y, v.z}, points->GetNumberOfPoints()).second) {
        points->InsertNextPoint(v.x, v.y, v.z);
        point_patch.push_back(patch);
      }
    }

  // A finer neighbour's vertices on an edge are its recursive midpoints (subdivision is by
  // midpoints, computed identically on both sides), so they are found exactly.
  auto add_midpoints = [&](int patch, const Vec3& a, const Vec3& b, std::vector<vtkIdType>& on_edge,
                           auto& self) -> void {
    const Vec3 m = midpoint(a, b);
    auto it = point_id.find(PointKey{patch, m.x, m.y, m.z});
    if (it == point_id.end()) return;
    self(patch, a, m, on_edge, self);
    on_edge.push_back(it->second);
    self(patch, m, b, on_edge, self);
  };
  // Where the patches of one face meet (the pieces contacts cut it into, each refined on its
  // own), a corner of one may lie inside the edge of another's leaf: per patch, such corners of
  // its face's other patches on its outline, so that its leaves take them into their outlines.
  // Patches of different faces share only corners they have in common.
  const double near = 1e-9 * scene.bounds.diagonal();
  std::map<int, std::vector<int>> patches_of_face;
  for (const Patch& p : scene.patches) patches_of_face[p.face].push_back(p.patch);
  std::map<int, std::vector<std::pair<Vec3, vtkIdType>>> seam_points;
  for (const auto& [key, id] : point_id) {
    const auto& [own, x, y, z] = key;
    const Vec3 p{x, y, z};
    for (int other : patches_of_face[scene.patches[own].face]) {
      if (other == own || point_id.count({other, x, y, z}) || !smooth_across(scene, own, other)) continue;
      auto& seam = seam_points[other];
      const bool placed =
          std::any_of(seam.begin(), seam.end(), [&](const auto& q) { return length(q.first - p) <= near; });
      if (!placed && on_outline(p, scene.patches[other].shape, near)) seam.push_back({p, id});
    }
  }
  auto edge_points = [&](int patch, const Vec3& a, const Vec3& b) {
    std::vector<vtkIdType> on_edge;
    add_midpoints(patch, a, b, on_edge, add_midpoints);
    const auto seam = seam_points.find(patch);
    if (seam == seam_points.end() || !on_outline(midpoint(a, b), scene.patches[patch].shape, near)) return on_edge;
    const Vec3 ab = b - a;
    auto along = [&](const Vec3& p) { return dot(p - a, ab) / dot(ab, ab); };
    std::vector<std::pair<double, vtkIdType>> ordered;
    for (vtkIdType id : on_edge) {
      const double* x = points->GetPoint(id);
      ordered.push_back({along({x[0], x[1], x[2]}), id});
    }
    for (const auto& [p, id] : seam->second) {
      const double t = along(p);
      // Strictly inside: a corner computed another way may differ from this edge's ends in its last bits.
      if (t * length(ab) > near && (1 - t) * length(ab) > near && length(p - (a + ab * t)) <= near &&
          std::none_of(ordered.begin(), ordered.end(),
                       [&](const auto& o) { return std::fabs(o.first - t) * length(ab) <= near; }))
        ordered.push_back({t, id});
    }
    std::sort(ordered.begin(), ordered.end());
    on_edge.clear();
    for (const auto& o : ordered) on_edge.push_back(o.second);
    return on_edge;
  };

  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->Allocate(cells);
  ElementArrays arrays(cells, !s.radiosity_stderr.empty());
  const std::vector<int> n_links = links_per_receiver(s);
  std::vector<std::vector<vtkIdType>> loops(static_cast<size_t>(cells));
  std::vector<LeafValue> values(static_cast<size_t>(cells));
  for (vtkIdType c = 0; c < cells; ++c) {
    const Element& el = elements[leaves[c]];
    const Polygon& shape = el.surface.shape;
    const int patch = el.surface.patch;
    std::vector<vtkIdType>& loop = loops[static_cast<size_t>(c)];
    for (int k = 0; k < shape.count; ++k) {
      const Vec3 &a = shape.vertex[k], &b = shape.vertex[(k + 1) % shape.count];
      loop.push_back(point_id.at(PointKey{patch, a.x, a.y, a.z}));
      for (vtkIdType id : edge_points(patch, a, b)) loop.push_back(id);
    }
    const bool plain = static_cast<int>(loop.size()) == shape.count;
    grid->InsertNextCell(plain ? (shape.count == 3 ? VTK_TRIANGLE : VTK_QUAD) : VTK_POLYGON,
                         static_cast<vtkIdType>(loop.size()), loop.data());
    arrays.set(c, scene, s, leaves[c], n_links[leaves[c]]);
    LeafValue& value = values[static_cast<size_t>(c)];
    for (vtkIdType p : loop) {
      const double* x = points->GetPoint(p);
      value.corners.push_back({x[0], x[1], x[2]});
    }
    value.face = scene.patches[patch].face;
    value.covered_by = scene.patches[patch].covered_by;
    value.radiosity = el.radiosity;
  }
  // A point's value is the area-weighted mean of what its leaves' linear fits give there: on
  // the Cornell box at 5,000 leaves (TP), 2.4% against 3.6% for the mean of their constants.
  // Not where the leaves' values are Monte Carlo estimates (hmcr): their differences are then
  // mostly noise, which gradients spread (MI at 5,000 leaves, 10^6 rays: 5.46% against 5.38%).
  const std::vector<LinearLeaf> fits =
      s.radiosity_stderr.empty() ? linear_fits(values, near) : std::vector<LinearLeaf>(values.size());
  std::vector<double> weighted(3 * points->GetNumberOfPoints(), 0), weight(points->GetNumberOfPoints(), 0);
  for (size_t c = 0; c < values.size(); ++c) {
    const double area = elements[leaves[c]].surface.area;
    for (size_t k = 0; k < loops[c].size(); ++k) {
      const Rgb b = evaluate(fits[c], values[c].radiosity, values[c].corners[k]);
      for (int channel = 0; channel < 3; ++channel) weighted[3 * loops[c][k] + channel] += area * b[channel];
      weight[loops[c][k]] += area;
    }
  }

  // Points at the same place on smoothly joined patches pool their sums.
  std::map<std::tuple<double, double, double>, std::vector<vtkIdType>> coincident;
  for (const auto& [key, id] : point_id)
    coincident[{std::get<1>(key), std::get<2>(key), std::get<3>(key)}].push_back(id);
  auto radiosity = make_array("radiosity", 3, points->GetNumberOfPoints());
  radiosity->SetComponentName(0, "R");
  radiosity->SetComponentName(1, "G");
  radiosity->SetComponentName(2, "B");
  for (const auto& [where, ids] : coincident)
    for (vtkIdType p : ids) {
      double sum[3] = {0, 0, 0}, total = 0;
      for (vtkIdType q : ids)
        if (smooth_across(scene, point_patch[p], point_patch[q])) {
          for (int k = 0; k < 3; ++k) sum[k] += weighted[3 * q + k];
          total += weight[q];
        }
      for (int k = 0; k < 3; ++k) radiosity->SetComponent(p, k, total > 0 ? sum[k] / total : 0);
    }

  grid->SetPoints(points);
  arrays.add_to(grid);
  grid->GetPointData()->AddArray(radiosity);
  return grid;
}

vtkSmartPointer<vtkUnstructuredGrid> level_grid(const Scene& scene, const Solution& s, int level) {
  std::vector<int> ids;
  for (size_t e = 0; e < s.hierarchy.elements.size(); ++e)
    if (s.hierarchy.elements[e].level == level) ids.push_back(static_cast<int>(e));
  return elements_grid(scene, s, ids);
}

vtkSmartPointer<vtkUnstructuredGrid> links_grid(const Solution& s) {
  const auto& elements = s.hierarchy.elements;
  const auto& clusters = s.clusters.clusters;
  const auto cells = static_cast<vtkIdType>(s.links.size() + s.cluster_links.size());
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  // An element's end is its centroid, a cluster's the centre of its bounds.
  std::vector<vtkIdType> centroid_id(elements.size(), -1), centre_id(clusters.size(), -1);
  auto end_point = [&](int node) {
    vtkIdType& id = is_cluster(node) ? centre_id[cluster_index(node)] : centroid_id[node];
    if (id < 0) {
      const Vec3 c =
          is_cluster(node)
              ? (clusters[cluster_index(node)].bounds.lower + clusters[cluster_index(node)].bounds.upper) * 0.5
              : elements[node].surface.centroid;
      id = points->InsertNextPoint(c.x, c.y, c.z);
    }
    return id;
  };
  auto form_factor = make_array("form_factor", 1, cells), entropy = make_array("entropy", 1, cells);
  auto mutual_information = make_array("mutual_information", 1, cells), delta = make_array("delta", 1, cells);
  auto oracle = make_array("oracle", 1, cells);
  vtkNew<vtkIntArray> receiver_id, source_id, receiver_level, source_level, receiver_cluster, source_cluster;
  receiver_id->SetName("receiver_id");
  source_id->SetName("source_id");
  receiver_level->SetName("receiver_level");
  source_level->SetName("source_level");
  receiver_cluster->SetName("receiver_cluster");
  source_cluster->SetName("source_cluster");
  grid->Allocate(cells);
  for (vtkIdType c = 0; c < cells; ++c) {
    const bool with_cluster = c >= static_cast<vtkIdType>(s.links.size());
    const Link& l = with_cluster ? s.cluster_links[c - s.links.size()].link : s.links[c];
    const vtkIdType ends[2] = {end_point(l.receiver), end_point(l.source)};
    grid->InsertNextCell(VTK_LINE, 2, ends);
    form_factor->SetValue(c, l.form_factor);
    entropy->SetValue(c, l.entropy);
    mutual_information->SetValue(c, l.mutual_information);
    delta->SetValue(c, l.delta);
    oracle->SetValue(c, s.stats.eps > 0 ? l.oracle / s.stats.eps : 0);
    for (auto [node, id, level, cluster] : {std::tuple{l.receiver, &*receiver_id, &*receiver_level, &*receiver_cluster},
                                            std::tuple{l.source, &*source_id, &*source_level, &*source_cluster}}) {
      id->InsertNextValue(is_cluster(node) ? -1 : node);
      level->InsertNextValue(is_cluster(node) ? -1 : elements[node].level);
      cluster->InsertNextValue(is_cluster(node) ? cluster_index(node) : -1);
    }
  }
  grid->SetPoints(points);
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{form_factor, entropy, mutual_information, delta,
                                                                      oracle, receiver_id, source_id, receiver_level,
                                                                      source_level, receiver_cluster, source_cluster})
    grid->GetCellData()->AddArray(a);
  return grid;
}

vtkSmartPointer<vtkUnstructuredGrid> clusters_grid(const Solution& s) {
  const auto& clusters = s.clusters.clusters;
  const auto cells = static_cast<vtkIdType>(clusters.size());
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  auto area = make_array("area", 1, cells), radiosity = make_array("radiosity", 3, cells);
  vtkNew<vtkIntArray> cluster_id, cluster_level, patches, n_links, planarity;
  cluster_id->SetName("cluster_id");
  cluster_level->SetName("cluster_level");
  patches->SetName("patches");
  n_links->SetName("n_links");
  planarity->SetName("planarity");
  std::vector<int> gathering(clusters.size(), 0);
  for (const ClusterLink& link : s.cluster_links)
    if (is_cluster(link.link.receiver)) ++gathering[cluster_index(link.link.receiver)];
  grid->Allocate(cells);
  for (vtkIdType c = 0; c < cells; ++c) {
    const Cluster& cl = clusters[c];
    vtkIdType corners[8];
    for (int k = 0; k < 8; ++k)  // VTK_VOXEL's order: x fastest, then y, then z
      corners[k] = points->InsertNextPoint(k & 1 ? cl.bounds.upper.x : cl.bounds.lower.x,
                                           k & 2 ? cl.bounds.upper.y : cl.bounds.lower.y,
                                           k & 4 ? cl.bounds.upper.z : cl.bounds.lower.z);
    grid->InsertNextCell(VTK_VOXEL, 8, corners);
    area->SetValue(c, cl.area);
    radiosity->SetTuple3(c, cl.radiosity.r, cl.radiosity.g, cl.radiosity.b);
    cluster_id->InsertNextValue(static_cast<int>(c));
    cluster_level->InsertNextValue(cl.level);
    patches->InsertNextValue(cl.count);
    n_links->InsertNextValue(gathering[c]);
    planarity->InsertNextValue(cl.flat ? 2 : cl.planar ? 1 : 0);
  }
  grid->SetPoints(points);
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{cluster_id, cluster_level, patches, area,
                                                                      radiosity, n_links, planarity})
    grid->GetCellData()->AddArray(a);
  return grid;
}

void write_leaves_vtu(const Scene& scene, const Solution& solution, const std::filesystem::path& path,
                      const VtuOptions& options) {
  auto grid = leaves_grid(scene, solution);
  add_metadata(grid->GetFieldData(), options);
  write_grid(grid, path, options);
}

void write_links_vtu(const Solution& solution, const std::filesystem::path& path, const VtuOptions& options) {
  auto grid = links_grid(solution);
  add_metadata(grid->GetFieldData(), options);
  write_grid(grid, path, options);
}

void write_hierarchy_vtm(const Scene& scene, const Solution& solution, const std::filesystem::path& path,
                         const VtuOptions& options) {
  int deepest = 0;
  for (const Element& e : solution.hierarchy.elements) deepest = std::max(deepest, e.level);
  const std::filesystem::path dir = path.parent_path() / path.stem();
  std::filesystem::create_directories(dir);
  std::vector<CollectionEntry> blocks;
  for (int level = 0; level <= deepest; ++level) {
    const std::string file = "level_" + std::to_string(level) + ".vtu";
    auto grid = level_grid(scene, solution, level);
    add_metadata(grid->GetFieldData(), options);
    write_grid(grid, dir / file, options);
    blocks.push_back({"level " + std::to_string(level), path.stem() / file, static_cast<double>(level)});
  }
  if (!solution.clusters.clusters.empty()) {
    auto grid = clusters_grid(solution);
    add_metadata(grid->GetFieldData(), options);
    write_grid(grid, dir / "clusters.vtu", options);
    blocks.push_back({"clusters", path.stem() / "clusters.vtu", -1});
  }
  write_bundle_vtm(path, blocks);
}

void write_pvd(const std::filesystem::path& path, const std::vector<CollectionEntry>& entries) {
  std::string body = "  <Collection>\n";
  for (const CollectionEntry& e : entries) {
    std::ostringstream time;
    time.precision(17);
    time << e.time;
    body += "    <DataSet timestep=\"" + time.str() + "\" group=\"\" part=\"0\" name=\"" + xml_escaped(e.name) +
            "\" file=\"" + xml_escaped(e.file.generic_string()) + "\"/>\n";
  }
  write_collection(path, "Collection", body + "  </Collection>\n");
}

void write_bundle_vtm(const std::filesystem::path& path, const std::vector<CollectionEntry>& entries) {
  std::string body = "  <vtkMultiBlockDataSet>\n";
  for (size_t k = 0; k < entries.size(); ++k)
    body += "    <DataSet index=\"" + std::to_string(k) + "\" name=\"" + xml_escaped(entries[k].name) + "\" file=\"" +
            xml_escaped(entries[k].file.generic_string()) + "\"/>\n";
  write_collection(path, "vtkMultiBlockDataSet", body + "  </vtkMultiBlockDataSet>\n");
}

}  // namespace hrad
