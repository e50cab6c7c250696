#pragma once
// The Materials and Geometry Format 1.0 (Ward 1995; RenderPark's input): geometry (v, p, n, f
// with seams for holes, sph, cyl, cone, ring, torus, prism), transforms and arrays (xf, i),
// objects (o) and materials (m, c, cxy, cspec, cct, cmix, sides, rd, ed). What hrad does not
// model (rs, ts, td, ir, ies, vertex normals on faces, unknown entities) is counted in the
// scene's `unmodelled` list, never dropped silently.
//
// Units: MGF lengths are metres; ed is in lumens per square metre and becomes W/m^2 through
// RenderPark's white luminous efficacy, 183.07 lm/W. Colours become linear RGB as cie_color.h
// says. Every error names the file and line and the includes that led there.

#include <cstddef>
#include <functional>
#include <istream>
#include <memory>
#include <string>

#include "solver/scene.h"

namespace hrad {

inline constexpr double white_efficacy_lm_per_w = 183.07;

struct MgfOptions {
  int curve_divisions = 4;  // polygons per quarter circle of a curved primitive
  // Arrays (xf -a) and includes multiply what they hold: a few lines can ask for more faces
  // than any memory holds, or for more statements than any time runs. Past these the reader
  // stops with an error at the statement that passed them.
  std::size_t max_faces = 5'000'000;        // about 1 GB of faces
  std::size_t max_statements = 50'000'000;  // statements run, each instance of an array counted
};

// Opens a file by the path the reader resolved (relative to the including file); the stream
// is null when it cannot be opened. `shown` names it in messages.
struct MgfSource {
  std::unique_ptr<std::istream> stream;
  std::string shown;
};
using MgfOpener = std::function<MgfSource(const std::string& path)>;

SceneInput read_mgf(const std::string& path, const MgfOpener& open, const MgfOptions& options = {});

}  // namespace hrad
