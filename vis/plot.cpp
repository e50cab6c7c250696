#include "vis/plot.h"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "vis/display.h"
#include "vis/render.h"

namespace hrad {

namespace {

// VTK fits an axis to the data exactly, which puts a lone point on the frame, half hidden; and
// on a log axis over a narrow span of large values (148 and 151 leaves) it drew no marker at all.
// So the axis gets a margin of a tenth of the data's span (in decades on a log axis; a tenth of
// the value where the span is nothing), and is linear where the data span less than a factor 2.
void fit_with_margin(vtkAxis* axis, const std::vector<double>& values, bool log) {
  double low = INFINITY, high = -INFINITY;
  for (double v : values)
    if (std::isfinite(v)) low = std::min(low, v), high = std::max(high, v);
  if (!(low <= high)) return;
  log = log && low > 0 && high >= 2 * low;
  if (log) low = std::log10(low), high = std::log10(high);
  const double margin = high > low ? 0.1 * (high - low) : std::max(0.1 * std::fabs(low), 1e-12);
  low -= margin, high += margin;
  axis->SetLogScale(log);
  axis->SetBehavior(vtkAxis::FIXED);
  axis->SetUnscaledRange(log ? std::pow(10.0, low) : low, log ? std::pow(10.0, high) : high);
}

}  // namespace

void write_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& o, const std::filesystem::path& path) {
  if (auto problem = display_problem()) throw std::runtime_error(*problem);
  // Okabe-Ito colours, distinguishable by colour-blind readers.
  constexpr std::array<std::array<unsigned char, 3>, 7> colours = {
      {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167}, {230, 159, 0}, {86, 180, 233}, {0, 0, 0}}};
  vtkNew<vtkContextView> view;
  view->GetRenderer()->SetBackground(1, 1, 1);
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetSize(o.width, o.height);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(o.title);
  chart->SetShowLegend(true);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(o.x_title);
  chart->GetAxis(vtkAxis::LEFT)->SetTitle(o.y_title);
  chart->GetAxis(vtkAxis::BOTTOM)->SetLogScale(o.log_x);
  chart->GetAxis(vtkAxis::LEFT)->SetLogScale(o.log_y);
  std::vector<vtkSmartPointer<vtkTable>> tables;
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    auto table = vtkSmartPointer<vtkTable>::New();
    vtkNew<vtkDoubleArray> x, y;
    x->SetName("x");
    y->SetName(s.name.c_str());
    for (size_t i = 0; i < s.x.size(); ++i) x->InsertNextValue(s.x[i]), y->InsertNextValue(s.y[i]);
    table->AddColumn(x);
    table->AddColumn(y);
    tables.push_back(table);
    // A series of one point has no line to draw (VTK reports it as an error): it gets a marker,
    // and the axes a margin (fit_with_margin).
    vtkPlot* plot = chart->AddPlot(s.x.size() > 1 ? vtkChart::LINE : vtkChart::POINTS);
    plot->SetInputData(table, 0, 1);
    const auto& c = colours[k % colours.size()];
    plot->SetColor(c[0], c[1], c[2], 255);
    plot->SetWidth(2);
    plot->GetPen()->SetLineType(s.dashed ? vtkPen::DASH_LINE : vtkPen::SOLID_LINE);
  }
  if (std::any_of(series.begin(), series.end(), [](const PlotSeries& s) { return s.x.size() == 1; })) {
    std::vector<double> xs, ys;
    for (const PlotSeries& s : series)
      xs.insert(xs.end(), s.x.begin(), s.x.end()), ys.insert(ys.end(), s.y.begin(), s.y.end());
    fit_with_margin(chart->GetAxis(vtkAxis::BOTTOM), xs, o.log_x);
    fit_with_margin(chart->GetAxis(vtkAxis::LEFT), ys, o.log_y);
  }
  view->GetRenderWindow()->Render();
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(view->GetRenderWindow());
  capture->SetInputBufferTypeToRGB();
  capture->ReadFrontBufferOff();
  capture->Update();
  write_png(capture->GetOutput(), path);
}

}  // namespace hrad
