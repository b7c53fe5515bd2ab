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

}  // namespace isopart::bench
