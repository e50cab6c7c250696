#pragma once
// Line plots through VTK's charts, rendered offscreen (an X server is needed, as for figures).

#include <filesystem>
#include <string>
#include <vector>

namespace hrad {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;
  bool dashed = false;
};

struct PlotOptions {
  std::string title, x_title, y_title;
  bool log_x = true, log_y = true;
  int width = 900, height = 600;
};

// Writes the series as lines with markers, a legend, and the axes' titles, to a PNG.
void write_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& options,
                     const std::filesystem::path& path);

}  // namespace hrad
