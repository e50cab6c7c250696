#include <iostream>
#include <sstream>

#include "app/commands.h"
#include "io/atomic_file.h"
#include "vis/display.h"
#include "vis/render.h"

namespace hrad {

namespace {

struct RenderCommandOptions {
  std::string input, output = "render.png", size = "800x800", range;
  std::string points, point_field;  // hrad error's points (.vtp) to draw, and the array that colours them
  std::vector<double> eye, center, up;
  double fov = 0;
  RenderOptions render;
};

std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || x != 'x' || w < 16 || h < 16 || w > 16384 || h > 16384)
    throw std::runtime_error("--size must be WxH, e.g. 800x600, got '" + text + "'");
  return {w, h};
}

void run_render(RenderCommandOptions o) {
  require_writable_directory(std::filesystem::absolute(o.output).parent_path());
  std::tie(o.render.width, o.render.height) = parse_size(o.size);
  if (!o.range.empty()) {
    double low = 0, high = 0;
    char comma = 0;
    std::istringstream in(o.range);
    if (!(in >> low >> comma >> high) || comma != ',' || !(low < high))
      throw std::runtime_error("--range must be LOW,HIGH with LOW < HIGH, got '" + o.range + "'");
    o.render.range = std::pair{low, high};
  }
  if (!o.eye.empty()) {
    if (o.center.empty()) throw std::runtime_error("--eye needs --center");
    const Vec3 eye{o.eye[0], o.eye[1], o.eye[2]}, center{o.center[0], o.center[1], o.center[2]};
    const Vec3 up = o.up.empty() ? Vec3{0, 1, 0} : Vec3{o.up[0], o.up[1], o.up[2]};
    o.render.camera = Camera{eye, center - eye, up, o.fov > 0 ? o.fov : 40, {}};
  }
  if (!o.points.empty()) {
    // The error of the shading drawn, unless another is asked for.
    o.render.point_field = o.point_field.empty() ? (o.render.flat ? "error_flat" : "error_gouraud") : o.point_field;
    o.render.points = read_error_points(o.points, o.render.point_field);
  }
  auto leaves = read_leaves(o.input);
  if (!o.render.camera && !stored_camera(leaves))
    note_view_of_bounds(o.input, "give --eye, --center and --up, or solve the scene with a <scene>.camera beside it");
  if (o.render.field != "radiosity") field_range(leaves, o.render.field, false);  // fails before any X server
  const auto x_server = ensure_display();
  OffscreenRenderer renderer;
  write_png(renderer.render(leaves, o.render), o.output);
}

}  // namespace

void note_view_of_bounds(const std::string& what, const std::string& ask) {
  std::cerr << "hrad: note: " << what
            << " has no camera: the view is of its bounds, from outside them along -z, where an interior shows "
               "its unlit outside; "
            << ask << "\n";
}

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render a solution offscreen to a PNG");
  cmd->add_option("file", o->input, "A leaves .vtu, a .vtm bundle (its first block), or hrad solve's output folder")
      ->required();
  cmd->add_option("--field", o->render.field, "radiosity, or a scalar cell array (level, entropy, delta_density, ...)")
      ->capture_default_str();
  cmd->add_option("-o,--output", o->output, "PNG to write")->capture_default_str();
  cmd->add_option("--size", o->size, "Image size WxH")->capture_default_str();
  cmd->add_flag("--flat", o->render.flat, "Radiosity: flat cell colours instead of Gouraud");
  cmd->add_flag("--edges", o->render.edges, "Overlay the elements' edges");
  cmd->add_flag("--log", o->render.log_scale, "Heat maps: logarithmic colour scale");
  cmd->add_option("--exposure", o->render.exposure, "Radiosity: multiplier on B/pi (default: automatic)")
      ->check(positive_number);
  cmd->add_option("--range", o->range, "Heat maps: colour range LOW,HIGH (default: the field's)");
  cmd->add_option("--eye", o->eye, "Camera position x y z (default: the scene's camera)")->expected(3);
  cmd->add_option("--center", o->center, "Camera focal point x y z")->expected(3);
  cmd->add_option("--up", o->up, "Camera up vector x y z")->expected(3);
  cmd->add_option("--fov", o->fov, "Vertical field of view, degrees")->check(CLI::Range(1.0, 179.0));
  cmd->add_option("--label", o->render.label, "Text in the top left corner");
  cmd->add_option("--points", o->points,
                  "Draw the points of hrad error -o over the surfaces, coloured by their error: blue where the "
                  "solution is below the reference, red above");
  cmd->add_option("--point-field", o->point_field,
                  "The points' array that colours them (default: error_gouraud, or error_flat with --flat; also "
                  "error_linear)");
  cmd->add_option("--point-range", o->render.point_range,
                  "The |error| at which the points' colours saturate (default: the largest)")
      ->check(positive_number);
  cmd->callback([o] { run_render(*o); });
}

}  // namespace hrad
