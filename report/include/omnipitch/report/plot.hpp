#pragma once
// Small 2-D plots as PNG images, drawn with OpenCV: axes with round-number ticks, line and
// dot series with a legend, and an optional painter for a backdrop in data coordinates
// (the field's lines under the paths). OpenCV's own cv::plot draws a single series
// without a legend or labels, too little for a report.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omnipitch/field/field_model.hpp"

namespace omnipitch {

struct PlotSeries {
  enum class Style { kLine, kDots };
  std::string label;
  std::vector<Eigen::Vector2d> points;  // a NaN coordinate breaks a line
  cv::Scalar color;                     // BGR
  Style style = Style::kLine;
  int thickness = 2;  // line width, or dot radius
};

class Plot {
 public:
  /// Maps data coordinates to pixels of the image being drawn.
  using ToPixel = std::function<cv::Point(const Eigen::Vector2d&)>;
  using Painter = std::function<void(cv::Mat&, const ToPixel&)>;

  Plot(std::string title, std::string x_label, std::string y_label);

  Plot& add(PlotSeries series);
  Plot& xRange(double lo, double hi);
  Plot& yRange(double lo, double hi);
  Plot& equalAspect();              // one metre is as long on both axes
  Plot& backdrop(Painter painter);  // drawn under the series
  Plot& horizontalLine(double y, const std::string& label, cv::Scalar color);
  Plot& legendBottom();  // the legend in the lower right corner (default: the
                         // corner that hides the fewest points)

  cv::Mat render(int width = 960, int height = 640) const;

 private:
  std::string title_, x_label_, y_label_;
  std::vector<PlotSeries> series_;
  std::optional<std::pair<double, double>> x_range_, y_range_;
  bool equal_aspect_ = false;
  bool legend_bottom_ = false;
  Painter backdrop_;
};

/// A grid of values as coloured cells (a sweep over two parameters): each cell coloured on
/// the viridis map from `dark` (its dark end) to `bright` (its bright end; either may be
/// the larger: a success rate runs from 100 down to 0) and labelled with its value; a
/// cell without a value (NaN) grey with "-"; a cell not given (nullopt) left blank.
struct HeatMap {
  std::string title;
  std::string caption;  // under the grid: what the rows and columns are, the unit
  std::vector<std::string> row_labels, column_labels;
  std::vector<std::optional<double>> cells;  // row-major, rows x columns
  double dark = 0, bright = 1;
  int decimals = 1;

  /// Cells of max(60, 720 / columns) x max(40, 360 / rows) pixels.
  cv::Mat render() const;
};

/// The field's lines (segments, arcs in 64 chords, marks as dots) drawn through `to`.
void drawFieldLines(cv::Mat& img, const FieldModel& field, const Plot::ToPixel& to,
                    const cv::Scalar& color);

/// Writes an image as PNG, whole or not at all; throws InputError naming `path`.
void writePng(const std::string& path, const cv::Mat& image);
/// Renders and writes a plot as PNG.
void writePlot(const std::string& path, const Plot& plot, int width = 960, int height = 640);
/// Plots one above the other in one PNG, each `width` x `height`.
void writeStackedPlots(const std::string& path, const std::vector<Plot>& plots, int width = 960,
                       int height = 400);

namespace plot_colors {
inline const cv::Scalar kBlue(180, 110, 30), kOrange(20, 130, 240), kGreen(60, 160, 40),
    kRed(40, 40, 210), kPurple(160, 80, 140), kGrey(140, 140, 140), kBlack(30, 30, 30);
}

}  // namespace omnipitch
