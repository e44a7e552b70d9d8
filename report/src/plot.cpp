#include "omnipitch/report/plot.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <variant>
#include <vector>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"
#include "omnipitch/field/field_polylines.hpp"

namespace omnipitch {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kPaper(255, 255, 255);

// A round step (1, 2 or 5 times a power of ten) giving about `target` ticks over `span`.
double niceStep(double span, int target) {
  const double raw = span / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

std::string tickLabel(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return fmt::format("{:.{}f}", std::abs(v) < step * 1e-6 ? 0.0 : v, decimals);
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, cv::Scalar color,
          int align_x = -1, int align_y = 1) {
  int base = 0;
  const cv::Size size = cv::getTextSize(s, kFont, scale, 1, &base);
  const int x = align_x < 0 ? at.x : align_x == 0 ? at.x - size.width / 2 : at.x - size.width;
  const int y = align_y > 0 ? at.y + size.height : align_y == 0 ? at.y + size.height / 2 : at.y;
  cv::putText(img, s, {x, y}, kFont, scale, color, 1, cv::LINE_AA);
}

std::pair<double, double> padded(double lo, double hi) {
  // One value: a range around it, wide enough to be a range at its magnitude (1e17 +- 1
  // is one double).
  if (!(hi > lo))
    return {lo - std::max(1.0, 1e-3 * std::abs(lo)), hi + std::max(1.0, 1e-3 * std::abs(hi))};
  const double pad = 0.04 * (hi - lo);
  return {lo - pad, hi + pad};
}

// The multiples of `step` within [lo, hi], at most 100 of them: none where the range or the
// step is not finite and positive (a plot of absurd values gets no grid, and never a
// loop that adds a step too small to change its value).
std::vector<double> ticks(double lo, double hi, double step) {
  std::vector<double> out;
  if (!(step > 0 && std::isfinite(step) && std::isfinite(lo) && std::isfinite(hi) && hi > lo))
    return out;
  const double first = std::ceil(lo / step), last = std::floor(hi / step + 1e-9);
  if (!(last - first < 100)) return out;
  for (int i = 0; i <= static_cast<int>(last - first); ++i) {
    const double v = (first + i) * step;
    if (out.empty() || v > out.back()) out.push_back(v);
  }
  return out;
}

// The data ranges: given, or from the finite points (padded); with `equal_aspect`,
// whichever range is short widened so that a metre has one length on both axes.
std::array<double, 4> plotRanges(const std::vector<PlotSeries>& series,
                                 const std::optional<std::pair<double, double>>& x_range,
                                 const std::optional<std::pair<double, double>>& y_range,
                                 bool equal_aspect, const cv::Rect& area) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PlotSeries& s : series) {
    for (const Eigen::Vector2d& p : s.points) {
      if (std::isfinite(p.x())) x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
      if (std::isfinite(p.y())) y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    }
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1;
  if (!std::isfinite(y0)) y0 = 0, y1 = 1;
  std::tie(x0, x1) = x_range ? *x_range : padded(x0, x1);
  std::tie(y0, y1) = y_range ? *y_range : padded(y0, y1);
  if (equal_aspect) {
    // Widen whichever range is short so that a metre has one length on both axes.
    const double sx = area.width / (x1 - x0), sy = area.height / (y1 - y0);
    if (sx > sy) {
      const double extra = area.width / sy - (x1 - x0);
      x0 -= extra / 2, x1 += extra / 2;
    } else {
      const double extra = area.height / sx - (y1 - y0);
      y0 -= extra / 2, y1 += extra / 2;
    }
  }
  return {x0, x1, y0, y1};
}

// The series into `img`, clipped to the plot area; an infinite x spans [x0, x1].
void drawSeries(cv::Mat& img, const cv::Rect& area, const std::vector<PlotSeries>& series,
                const Plot::ToPixel& to, double x0, double x1) {
  cv::Mat plot_area = img.clone();
  for (const PlotSeries& s : series) {
    if (s.style == PlotSeries::Style::kDots) {
      for (const Eigen::Vector2d& p : s.points) {
        if (p.allFinite())
          cv::circle(plot_area, to(p), s.thickness, s.color, cv::FILLED, cv::LINE_AA);
      }
      continue;
    }
    std::optional<cv::Point> last;
    for (Eigen::Vector2d p : s.points) {
      if (std::isinf(p.x())) p.x() = p.x() < 0 ? x0 : x1;
      if (!p.allFinite()) {
        last.reset();
        continue;
      }
      const cv::Point q = to(p);
      if (last) cv::line(plot_area, *last, q, s.color, s.thickness, cv::LINE_AA);
      last = q;
    }
  }
  plot_area(area).copyTo(img(area));
  cv::rectangle(img, area, kInk, 1);
}

// The legend: a box in whichever corner of the plot area covers the fewest data points
// (the lower right with `legend_bottom`), entries right-aligned in it.
void drawLegend(cv::Mat& img, const cv::Rect& area, const std::vector<PlotSeries>& series,
                const Plot::ToPixel& to, bool legend_bottom) {
  int entries = 0, widest = 0, line_h = 0;
  for (const PlotSeries& s : series) {
    if (s.label.empty()) continue;
    int base = 0;
    const cv::Size size = cv::getTextSize(s.label, kFont, 0.45, 1, &base);
    widest = std::max(widest, size.width);
    line_h = std::max(line_h, size.height + 10);
    ++entries;
  }
  const int box_w = widest + 50, box_h = entries * line_h + 6;
  const cv::Rect corners[4] = {
      {area.x + area.width - box_w - 6, area.y + 6, box_w, box_h},
      {area.x + 6, area.y + 6, box_w, box_h},
      {area.x + area.width - box_w - 6, area.y + area.height - box_h - 6, box_w, box_h},
      {area.x + 6, area.y + area.height - box_h - 6, box_w, box_h}};
  int best = legend_bottom ? 2 : 0, fewest = std::numeric_limits<int>::max();
  for (int c = 0; c < 4 && !legend_bottom; ++c) {
    int covered = 0;
    for (const PlotSeries& s : series) {
      for (const Eigen::Vector2d& p : s.points)
        covered += p.allFinite() && corners[c].contains(to(p));
    }
    if (covered < fewest) fewest = covered, best = c;
  }
  const cv::Rect box = corners[best];
  if (entries > 0) cv::rectangle(img, box, kPaper, cv::FILLED);
  int row = box.y + 4;
  for (const PlotSeries& s : series) {
    if (s.label.empty()) continue;
    int base = 0;
    const cv::Size size = cv::getTextSize(s.label, kFont, 0.45, 1, &base);
    const int x = box.x + box.width - size.width - 38;
    if (s.style == PlotSeries::Style::kDots) {
      cv::circle(img, {x + 12, row + size.height / 2 + 1}, std::max(3, s.thickness), s.color,
                 cv::FILLED, cv::LINE_AA);
    } else {
      cv::line(img, {x, row + size.height / 2 + 1}, {x + 24, row + size.height / 2 + 1}, s.color,
               std::max(2, s.thickness), cv::LINE_AA);
    }
    text(img, s.label, {x + 32, row}, 0.45, kInk, -1, 1);
    row += line_h;
  }
}

}  // namespace

Plot::Plot(std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

Plot& Plot::add(PlotSeries series) {
  series_.push_back(std::move(series));
  return *this;
}
Plot& Plot::xRange(double lo, double hi) {
  x_range_ = {lo, hi};
  return *this;
}
Plot& Plot::yRange(double lo, double hi) {
  y_range_ = {lo, hi};
  return *this;
}
Plot& Plot::equalAspect() {
  equal_aspect_ = true;
  return *this;
}
Plot& Plot::backdrop(Painter painter) {
  backdrop_ = std::move(painter);
  return *this;
}
Plot& Plot::legendBottom() {
  legend_bottom_ = true;
  return *this;
}
Plot& Plot::horizontalLine(double y, const std::string& label, cv::Scalar color) {
  PlotSeries s{label, {}, color, PlotSeries::Style::kLine, 1};
  // Spans the x range once it is known: infinite x, resolved in render().
  s.points = {{-std::numeric_limits<double>::infinity(), y},
              {std::numeric_limits<double>::infinity(), y}};
  series_.push_back(std::move(s));
  return *this;
}

cv::Mat Plot::render(int width, int height) const {
  cv::Mat img(height, width, CV_8UC3, kPaper);
  const int left = 80, right = 20, top = 44, bottom = 60;
  cv::Rect area(left, top, width - left - right, height - top - bottom);

  const std::array<double, 4> range = plotRanges(series_, x_range_, y_range_, equal_aspect_, area);
  const double x0 = range[0], x1 = range[1], y0 = range[2], y1 = range[3];
  const ToPixel to = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(area.x + (p.x() - x0) / (x1 - x0) * area.width)),
                     static_cast<int>(std::lround(area.y + area.height -
                                                  (p.y() - y0) / (y1 - y0) * area.height)));
  };

  // Grid and ticks.
  const double xs = niceStep(x1 - x0, 8), ys = niceStep(y1 - y0, 6);
  for (const double v : ticks(x0, x1, xs)) {
    const int u = to({v, y0}).x;
    cv::line(img, {u, area.y}, {u, area.y + area.height}, kGrid, 1);
    text(img, tickLabel(v, xs), {u, area.y + area.height + 6}, 0.45, kInk, 0, 1);
  }
  for (const double v : ticks(y0, y1, ys)) {
    const int w = to({x0, v}).y;
    cv::line(img, {area.x, w}, {area.x + area.width, w}, kGrid, 1);
    text(img, tickLabel(v, ys), {area.x - 6, w}, 0.45, kInk, 1, 0);
  }
  if (backdrop_) {
    cv::Mat inner = img.clone();
    backdrop_(inner, to);
    inner(area).copyTo(img(area));
  }

  drawSeries(img, area, series_, to, x0, x1);
  // Labels, title and legend.
  text(img, title_, {width / 2, 12}, 0.6, kInk, 0, 1);
  text(img, x_label_, {area.x + area.width / 2, height - 26}, 0.5, kInk, 0, 1);
  {
    int base = 0;
    const cv::Size size = cv::getTextSize(y_label_, kFont, 0.5, 1, &base);
    cv::Mat label(size.height + base + 4, size.width + 4, CV_8UC3, kPaper);
    cv::putText(label, y_label_, {2, size.height + 1}, kFont, 0.5, kInk, 1, cv::LINE_AA);
    cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y = std::max(0, area.y + area.height / 2 - label.rows / 2);
    if (label.rows <= height - y && label.cols <= left)
      label.copyTo(img(cv::Rect(8, y, label.cols, label.rows)));
  }
  drawLegend(img, area, series_, to, legend_bottom_);
  return img;
}

cv::Mat HeatMap::render() const {
  const int nx = static_cast<int>(column_labels.size());
  const int ny = static_cast<int>(row_labels.size());
  if (nx < 1 || ny < 1 || cells.size() != static_cast<std::size_t>(nx) * ny)
    throw InternalError("heat map '" + title + "': " + std::to_string(cells.size()) +
                        " cells for " + std::to_string(ny) + " x " + std::to_string(nx));
  const int cw = std::max(60, 720 / nx), ch = std::max(40, 360 / ny);
  const int left = 120, top = 50, bottom = 60;
  cv::Mat img(top + ny * ch + bottom, left + nx * cw + 20, CV_8UC3, kPaper);
  cv::putText(img, title, {10, 28}, kFont, 0.6, kInk, 1, cv::LINE_AA);
  for (int row = 0; row < ny; ++row) {
    for (int col = 0; col < nx; ++col) {
      const std::optional<double>& cell = cells[static_cast<std::size_t>(row) * nx + col];
      if (!cell) continue;
      const double v = *cell;
      cv::Scalar color(220, 220, 220);
      if (std::isfinite(v)) {
        // Equal ends: all dark.
        const double span = bright - dark;
        const double t = std::abs(span) > 1e-12 ? std::clamp((v - dark) / span, 0.0, 1.0) : 0.0;
        cv::Mat c(1, 1, CV_8U, cv::Scalar(static_cast<int>(255 * t)));
        cv::applyColorMap(c, c, cv::COLORMAP_VIRIDIS);
        const cv::Vec3b b = c.at<cv::Vec3b>(0, 0);
        color = cv::Scalar(b[0], b[1], b[2]);
      }
      const cv::Rect r(left + col * cw, top + row * ch, cw - 2, ch - 2);
      cv::rectangle(img, r, color, cv::FILLED);
      cv::putText(img, std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "-",
                  {r.x + 6, r.y + ch / 2 + 5}, kFont, 0.45, {255, 255, 255}, 1, cv::LINE_AA);
    }
  }
  for (int col = 0; col < nx; ++col) {
    cv::putText(img, column_labels[static_cast<std::size_t>(col)],
                {left + col * cw + 4, top + ny * ch + 20}, kFont, 0.42, kInk, 1, cv::LINE_AA);
  }
  for (int row = 0; row < ny; ++row) {
    cv::putText(img, row_labels[static_cast<std::size_t>(row)], {10, top + row * ch + ch / 2 + 5},
                kFont, 0.42, kInk, 1, cv::LINE_AA);
  }
  cv::putText(img, caption, {10, top + ny * ch + 48}, kFont, 0.45, kInk, 1, cv::LINE_AA);
  return img;
}

void drawFieldLines(cv::Mat& img, const FieldModel& field, const Plot::ToPixel& to,
                    const cv::Scalar& color) {
  for (const std::vector<Eigen::Vector2d>& line :
       fieldPolylines(field, std::numeric_limits<double>::infinity())) {
    if (line.size() == 1) cv::circle(img, to(line.front()), 3, color, cv::FILLED, cv::LINE_AA);
    for (std::size_t i = 1; i < line.size(); ++i)
      cv::line(img, to(line[i - 1]), to(line[i]), color, 2, cv::LINE_AA);
  }
}

void writePng(const std::string& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes)) throw InputError(path + ": PNG encoding failed");
  writeFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

void writePlot(const std::string& path, const Plot& plot, int width, int height) {
  writePng(path, plot.render(width, height));
}

void writeStackedPlots(const std::string& path, const std::vector<Plot>& plots, int width,
                       int height) {
  std::vector<cv::Mat> images;
  for (const Plot& p : plots) images.push_back(p.render(width, height));
  cv::Mat all;
  cv::vconcat(images, all);
  writePng(path, all);
}

}  // namespace omnipitch
