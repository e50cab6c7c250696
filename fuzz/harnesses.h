#pragma once
// One input of each fuzzed reader, run the way users' files are: read, then (for scenes) built
// into a scene, contacts and all. Each ends in a scene, or in an error of the readers' or the
// scene builder's own kinds whose message a terminal can show as it is. Anything else is a
// defect: a crash or a sanitizer's report, another exception, or a HarnessViolation (a raw byte
// in a message, a camera file read into no camera). The fuzzers of this folder and the test
// suite's regression inputs (tests/fuzz_regressions/) both run these.

#include <cstddef>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "io/input_error.h"
#include "io/mgf_reader.h"
#include "io/obj_reader.h"
#include "io/scene_reader.h"
#include "solver/scene.h"

namespace hrad::fuzz {

struct HarnessViolation : std::logic_error {
  using std::logic_error::logic_error;
};

inline void expect_printable(const std::string& message) {
  if (message.empty() || !InputError::printable_as_is(message))
    throw HarnessViolation("message not printable as it is: " + InputError::printable(message));
}

// Builds what read() returns. Contacts are cut only in scenes of up to 3,000 faces: beyond, one
// run would outlast the second allowed an input, and what it spends is the geometry's, not
// the reader's.
template <typename Read>
void read_and_build(Read read) {
  try {
    SceneInput input = read();
    SceneBuildOptions options;
    options.contacts.cut = input.faces.size() <= 3000;
    build_scene(std::move(input), options);
  } catch (const InputError& e) {
    expect_printable(e.what());
  } catch (const SceneError& e) {
    expect_printable(e.what());
  }
}

// An OBJ, and after a line "#mtl" the MTL that every mtllib statement opens.
inline void run_obj(const std::string& text) {
  const std::size_t split = text.find("#mtl\n");
  const std::string obj = text.substr(0, split), mtl = split == std::string::npos ? "" : text.substr(split + 5);
  read_and_build([&] {
    std::istringstream in(obj);
    return read_obj(in, "fuzz.obj", [&](const std::string& name) {
      return MtlSource{std::make_unique<std::istringstream>(mtl), name};
    });
  });
}

// An MTL behind a fixed OBJ that uses its materials.
inline void run_mtl(const std::string& mtl) {
  static const char* const obj =
      "mtllib fuzz.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\n"
      "usemtl light\nf 5 6 7\nusemtl white\nf 1 2 3 4\nusemtl red\nf 1 4 7\n";
  read_and_build([&] {
    std::istringstream in(obj);
    return read_obj(in, "fuzz.obj", [&](const std::string& name) {
      return MtlSource{std::make_unique<std::istringstream>(mtl), name};
    });
  });
}

// An MGF file. Every include opens the same text, so includes nest and repeat as deep as the
// reader lets them, under budgets that keep one input within a second (well below the
// defaults, which the reader's own tests try).
inline void run_mgf(const std::string& text) {
  MgfOptions options;
  options.max_faces = 100'000;
  options.max_statements = 1'000'000;
  read_and_build([&] {
    return read_mgf(
        "fuzz.mgf",
        [&](const std::string& path) {
          return MgfSource{std::make_unique<std::istringstream>(text), path};
        },
        options);
  });
}

// A camera file (its views).
inline void run_camera(const std::string& text) {
  std::istringstream in(text);
  try {
    if (read_views(in, "fuzz.camera").views.empty()) throw HarnessViolation("a camera file read into no camera");
  } catch (const InputError& e) {
    expect_printable(e.what());
  }
}

}  // namespace hrad::fuzz
