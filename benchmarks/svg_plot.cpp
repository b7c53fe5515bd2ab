#include "svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace isopart::bench {

namespace {

constexpr double width = 640, height = 420;
constexpr double left = 70, right = 190, top = 40, bottom = 55;  // margins; legend at right
constexpr std::array<const char*, 8> colours = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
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

// The opening of every plot: the svg element, a white background and the title centred
// over the frame.
std::string svg_opening(const std::string& title) {
  const double frame_width = width - left - right;
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} "
      "{1}\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect width=\"{0}\" height=\"{1}\" fill=\"white\"/>\n"
      "<text x=\"{2}\" y=\"22\" font-size=\"15\" text-anchor=\"middle\">{3}</text>\n",
      width, height, left + frame_width / 2, escaped(title));
}

}  // namespace

std::string render_svg(const LinePlot& plot) {
  const double frame_width = width - left - right, frame_height = height - top - bottom;
  auto px = [&](double x) {
    const double t =
        (std::clamp(x, plot.x_min, plot.x_max) - plot.x_min) / (plot.x_max - plot.x_min);
    return left + t * frame_width;
  };
  auto py = [&](double y) {
    const double t =
        (std::clamp(y, plot.y_min, plot.y_max) - plot.y_min) / (plot.y_max - plot.y_min);
    return top + (1 - t) * frame_height;
  };
  std::string svg = svg_opening(plot.title);
  for (int i = 0; i <= plot.x_ticks; ++i) {
    const double x = plot.x_min + (plot.x_max - plot.x_min) * i / plot.x_ticks;
    svg += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#ddd\"/>\n"
        "<text x=\"{0:.1f}\" y=\"{3:.1f}\" text-anchor=\"middle\">{4:g}</text>\n",
        px(x), top, top + frame_height, top + frame_height + 16, x);
  }
  for (int i = 0; i <= plot.y_ticks; ++i) {
    const double y = plot.y_min + (plot.y_max - plot.y_min) * i / plot.y_ticks;
    svg += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#ddd\"/>\n"
        "<text x=\"{3:.1f}\" y=\"{4:.1f}\" text-anchor=\"end\">{5:g}</text>\n",
        left, py(y), left + frame_width, left - 6, py(y) + 4, y);
  }
  svg += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n"
      "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n"
      "<text transform=\"translate(18 {}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
      left, top, frame_width, frame_height, left + frame_width / 2, height - 14,
      escaped(plot.x_label), top + frame_height / 2, escaped(plot.y_label));
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    const PlotSeries& series = plot.series[s];
    const char* colour =
        colours[(series.colour >= 0 ? static_cast<std::size_t>(series.colour) : s) %
                colours.size()];
    std::string points;
    for (const auto& [x, y] : series.points) points += fmt::format("{:.1f},{:.1f} ", px(x), py(y));
    svg +=
        fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"2\"{} points=\"{}\"/>\n",
                    colour, series.dashed ? " stroke-dasharray=\"6 4\"" : "", points);
    const double legend_y = top + 10 + 18 * static_cast<double>(s);
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\" stroke-width=\"2\"{4}/>\n"
        "<text x=\"{5}\" y=\"{6}\">{7}</text>\n",
        width - right + 12, legend_y, width - right + 36, colour,
        series.dashed ? " stroke-dasharray=\"6 4\"" : "", width - right + 42, legend_y + 4,
        escaped(series.name));
  }
  svg += "</svg>\n";
  return svg;
}

std::string render_bar_svg(const BarPlot& plot) {
  const double frame_width = width - left - right, frame_height = height - top - bottom;
  auto py = [&](double y) {
    return top + (1 - std::clamp(y, 0.0, plot.y_max) / plot.y_max) * frame_height;
  };
  std::string svg = svg_opening(plot.title);
  for (int i = 0; i <= plot.y_ticks; ++i) {
    const double y = plot.y_max * i / plot.y_ticks;
    svg += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#ddd\"/>\n"
        "<text x=\"{3:.1f}\" y=\"{4:.1f}\" text-anchor=\"end\">{5:g}</text>\n",
        left, py(y), left + frame_width, left - 6, py(y) + 4, y);
  }
  const double group_width = plot.groups.empty() ? frame_width : frame_width / plot.groups.size();
  const double bar_width =
      0.8 * group_width / static_cast<double>(std::max<std::size_t>(1, plot.series.size()));
  for (std::size_t g = 0; g < plot.groups.size(); ++g) {
    const BarGroup& group = plot.groups[g];
    const double x0 = left + group_width * static_cast<double>(g) + 0.1 * group_width;
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n",
                       left + group_width * (static_cast<double>(g) + 0.5), top + frame_height + 16,
                       escaped(group.name));
    for (std::size_t s = 0; s < group.values.size() && s < plot.series.size(); ++s) {
      const double value = group.values[s];
      const double x = x0 + bar_width * static_cast<double>(s);
      if (std::isnan(value)) {
        svg += fmt::format(
            "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" fill=\"#888\">n/a</text>\n",
            x + bar_width / 2, top + frame_height - 4);
        continue;
      }
      svg += fmt::format(
          "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n"
          "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:.3g}</text>\n",
          x, py(value), bar_width * 0.95, top + frame_height - py(value),
          colours[s % colours.size()], x + bar_width / 2, py(value) - 4, value);
    }
  }
  svg += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n"
      "<text transform=\"translate(18 {}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
      left, top, frame_width, frame_height, top + frame_height / 2, escaped(plot.y_label));
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    const double legend_y = top + 10 + 18 * static_cast<double>(s);
    svg += fmt::format(
        "<rect x=\"{}\" y=\"{}\" width=\"24\" height=\"10\" fill=\"{}\"/>\n"
        "<text x=\"{}\" y=\"{}\">{}</text>\n",
        width - right + 12, legend_y - 5, colours[s % colours.size()], width - right + 42,
        legend_y + 4, escaped(plot.series[s]));
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace isopart::bench
