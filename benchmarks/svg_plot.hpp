// Line plots as self-contained SVG text (no fonts or scripts referenced): what the
// benchmark report draws its precision-recall and error curves with.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace isopart::bench {

struct PlotSeries {
  std::string name;
  std::vector<std::pair<double, double>> points;  // (x, y), drawn in order
  bool dashed = false;
  int colour = -1;  // index into the palette; -1: the series' own index
};

struct LinePlot {
  std::string title, x_label, y_label;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  int x_ticks = 5, y_ticks = 5;  // intervals between labelled grid lines
  std::vector<PlotSeries> series;
};

// An SVG 1.1 document, 640 x 420, axes, grid, one coloured polyline per series and a
// legend. Points outside the ranges are clamped to the frame.
std::string render_svg(const LinePlot& plot);

// Grouped bars: per group (e.g. a kind of query) one bar per series (e.g. a pipeline).
struct BarGroup {
  std::string name;
  std::vector<double> values;  // one per series; NaN: not measured (no bar, "n/a")
};

struct BarPlot {
  std::string title, y_label;
  double y_max = 1;  // bars from 0; taller values are clamped to the frame
  int y_ticks = 5;
  std::vector<std::string> series;
  std::vector<BarGroup> groups;
};

// An SVG 1.1 document, 640 x 420: axes, grid, the bars with their values written above
// them, the group names below and a legend of the series.
std::string render_bar_svg(const BarPlot& plot);

}  // namespace isopart::bench
