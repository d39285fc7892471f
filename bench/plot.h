#pragma once
// A line chart of times against point counts, both axes logarithmic, drawn
// with OpenCV: pbpr-bench --plot.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace pbpr::bench {

struct PlotPoint {
  double points = 0.0;
  double ms = 0.0;
  bool blank = false;  ///< the frame drew nothing: marked with a red cross
};

struct PlotSeries {
  std::string label;
  std::vector<PlotPoint> values;  ///< in ascending points
  cv::Scalar colour;              ///< BGR
  bool dashed = false;
  bool markerOnly = false;  ///< points with no line (single measurements)
};

/// A horizontal line across the plot: a target time.
struct PlotReference {
  double ms = 0.0;  ///< 0: none
  std::string label;
  cv::Scalar colour;
};

/// Draws the series on log-log axes (points; milliseconds) with ticks,
/// labels, a title, a note line under it and a legend, and writes the PNG
/// (pbpr::writeImage: atomic, error naming the file). A line does not run
/// to or from a blank point (its time measures no drawing). Series without
/// values are left out; throws pbpr::Error when none has any.
void writeScalePlot(const std::string& path, const std::vector<PlotSeries>& series,
                    const std::string& title, const std::string& note,
                    const PlotReference& reference = {});

}  // namespace pbpr::bench
