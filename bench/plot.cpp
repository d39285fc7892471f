#include "plot.h"

#include <pbpr/error.h>
#include <pbpr/image_io.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace pbpr::bench {

namespace {

constexpr int kWidth = 1200, kHeight = 620;
constexpr int kLeft = 110, kRight = 370, kTop = 78, kBottom = 62;  // the plot area's margins
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kMinorGrid(242, 242, 242);
const cv::Scalar kBlank(40, 40, 220);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

std::string trimmed(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// 100000 -> "100k", 2000000 -> "2M", 20000000 -> "20M".
std::string pointsLabel(double v) {
  if (v >= 1e9) return trimmed(v / 1e9) + "G";
  if (v >= 1e6) return trimmed(v / 1e6) + "M";
  if (v >= 1e3) return trimmed(v / 1e3) + "k";
  return trimmed(v);
}

// 20 -> "20 ms", 1000 -> "1 s", 200000 -> "200 s".
std::string msLabel(double v) {
  if (v >= 1000.0) return trimmed(v / 1000.0) + " s";
  return trimmed(v) + " ms";
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5,
          const cv::Scalar& colour = kInk, int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, colour, thickness, cv::LINE_AA);
}

cv::Size textSize(const std::string& s, double scale = 0.5, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &baseline);
}

void dashedLine(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour, int width) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const double on = 9.0, off = 6.0;
  for (double t = 0.0; t < length; t += on + off) {
    const double t1 = std::min(length, t + on);
    const cv::Point2d p = a + (b - a) * (t / length), q = a + (b - a) * (t1 / length);
    cv::line(img, cv::Point(cvRound(p.x), cvRound(p.y)), cv::Point(cvRound(q.x), cvRound(q.y)),
             colour, width, cv::LINE_AA);
  }
}

void cross(cv::Mat& img, cv::Point c, int r, const cv::Scalar& colour) {
  cv::line(img, c + cv::Point(-r, -r), c + cv::Point(r, r), colour, 2, cv::LINE_AA);
  cv::line(img, c + cv::Point(-r, r), c + cv::Point(r, -r), colour, 2, cv::LINE_AA);
}

/// Decades [lo, hi] (powers of ten) covering [minV, maxV], at least one wide.
void decadeRange(double minV, double maxV, int& lo, int& hi) {
  lo = static_cast<int>(std::floor(std::log10(minV) + 1e-9));
  hi = static_cast<int>(std::ceil(std::log10(maxV) - 1e-9));
  if (hi <= lo) hi = lo + 1;
}

/// The plot area and its log-log mapping: points on x, milliseconds on y,
/// each axis whole decades.
struct LogAxes {
  cv::Rect area{kLeft, kTop, kWidth - kLeft - kRight, kHeight - kTop - kBottom};
  int x0 = 0, x1 = 1, y0 = 0, y1 = 1;  ///< the decades each axis spans

  double px(double points) const {
    return area.x + area.width * (std::log10(points) - x0) / (x1 - x0);
  }
  double py(double ms) const {
    return area.y + area.height * (1.0 - (std::log10(ms) - y0) / (y1 - y0));
  }
};

bool plotted(const PlotPoint& p) {
  return p.points > 0.0 && p.ms > 0.0;
}

/// Axes that hold every plotted point and the reference line; throws
/// pbpr::Error naming `path` when no series has a point.
LogAxes axesFor(const std::string& path, const std::vector<PlotSeries>& series,
                const PlotReference& reference) {
  double minP = 0.0, maxP = 0.0, minMs = 0.0, maxMs = 0.0;
  bool any = false;
  for (const PlotSeries& s : series) {
    for (const PlotPoint& p : s.values) {
      if (!plotted(p)) continue;
      minP = any ? std::min(minP, p.points) : p.points;
      maxP = any ? std::max(maxP, p.points) : p.points;
      minMs = any ? std::min(minMs, p.ms) : p.ms;
      maxMs = any ? std::max(maxMs, p.ms) : p.ms;
      any = true;
    }
  }
  if (!any) throw Error(path + ": nothing to plot (no scale row was measured)");
  if (reference.ms > 0.0) {
    minMs = std::min(minMs, reference.ms);
    maxMs = std::max(maxMs, reference.ms);
  }
  LogAxes axes;
  decadeRange(minP, maxP, axes.x0, axes.x1);
  decadeRange(minMs, maxMs, axes.y0, axes.y1);
  return axes;
}

/// Grid and ticks: every decade labelled; 2 and 5 between them as well when
/// the axis spans few decades.
void drawGrid(cv::Mat& img, const LogAxes& axes) {
  const cv::Rect& area = axes.area;
  for (int d = axes.x0; d <= axes.x1; ++d) {
    for (int m : {1, 2, 5}) {
      const double v = m * std::pow(10.0, d);
      if (d == axes.x1 && m > 1) break;
      const int x = cvRound(axes.px(v));
      cv::line(img, {x, area.y}, {x, area.y + area.height}, m == 1 ? kGrid : kMinorGrid, 1);
      cv::line(img, {x, area.y + area.height}, {x, area.y + area.height + (m == 1 ? 6 : 3)}, kInk,
               1);
      if (m == 1 || axes.x1 - axes.x0 <= 3) {
        const std::string label = pointsLabel(v);
        text(img, label, {x - textSize(label).width / 2, area.y + area.height + 22});
      }
    }
  }
  for (int d = axes.y0; d <= axes.y1; ++d) {
    for (int m : {1, 2, 5}) {
      const double v = m * std::pow(10.0, d);
      if (d == axes.y1 && m > 1) break;
      const int y = cvRound(axes.py(v));
      cv::line(img, {area.x, y}, {area.x + area.width, y}, m == 1 ? kGrid : kMinorGrid, 1);
      cv::line(img, {area.x - (m == 1 ? 6 : 3), y}, {area.x, y}, kInk, 1);
      if (m == 1 || axes.y1 - axes.y0 <= 3) {
        const std::string label = msLabel(v);
        text(img, label, {area.x - 10 - textSize(label).width, y + 5});
      }
    }
  }
  cv::rectangle(img, area, kInk, 1);
}

/// The axis titles (y written sideways: drawn on its own strip, then
/// rotated), the title and the note under it.
void drawTitles(cv::Mat& img, const LogAxes& axes, const std::string& title,
                const std::string& note) {
  const cv::Rect& area = axes.area;
  const std::string xTitle = "points in the cloud (log scale)";
  text(img, xTitle, {area.x + area.width / 2 - textSize(xTitle).width / 2, kHeight - 14}, 0.55);
  const std::string yTitle = "time (log scale)";
  const cv::Size s = textSize(yTitle, 0.55);
  cv::Mat strip(s.height + 10, s.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  text(strip, yTitle, {2, s.height + 3}, 0.55);
  cv::Mat turned;
  cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int y = area.y + area.height / 2 - turned.rows / 2;
  turned.copyTo(img(cv::Rect(8, y, turned.cols, turned.rows)));
  text(img, title, {kLeft, 30}, 0.65, kInk, 2);
  text(img, note, {kLeft, 56}, 0.48, cv::Scalar(90, 90, 90));
}

/// One series: its line (not to or from a blank point), then its markers
/// on top, a blank point crossed out.
void drawSeries(cv::Mat& img, const LogAxes& axes, const PlotSeries& s) {
  std::vector<cv::Point2d> pts;
  std::vector<bool> blank;
  for (const PlotPoint& p : s.values) {
    if (!plotted(p)) continue;
    pts.emplace_back(axes.px(p.points), axes.py(p.ms));
    blank.push_back(p.blank);
  }
  for (std::size_t i = 1; i < pts.size() && !s.markerOnly; ++i) {
    if (blank[i - 1] || blank[i]) continue;
    if (s.dashed) {
      dashedLine(img, pts[i - 1], pts[i], s.colour, 2);
    } else {
      cv::line(img, cv::Point(cvRound(pts[i - 1].x), cvRound(pts[i - 1].y)),
               cv::Point(cvRound(pts[i].x), cvRound(pts[i].y)), s.colour, 2, cv::LINE_AA);
    }
  }
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const cv::Point c(cvRound(pts[k].x), cvRound(pts[k].y));
    if (s.dashed) {
      cv::circle(img, c, 5, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
      cv::circle(img, c, 5, s.colour, 2, cv::LINE_AA);
    } else {
      cv::circle(img, c, 5, s.colour, cv::FILLED, cv::LINE_AA);
    }
    if (blank[k]) cross(img, c, 8, kBlank);
  }
}

/// The legend, right of the plot: each series with values, the reference
/// line, and the blank-frame cross when a point is blank.
void drawLegend(cv::Mat& img, const LogAxes& axes, const std::vector<PlotSeries>& series,
                const PlotReference& reference) {
  int y = axes.area.y + 14;
  const int x = axes.area.x + axes.area.width + 24;
  bool anyBlank = false;
  for (const PlotSeries& s : series) {
    for (const PlotPoint& p : s.values) anyBlank = anyBlank || (plotted(p) && p.blank);
    if (s.values.empty()) continue;
    if (s.markerOnly) {
      cv::circle(img, {x + 20, y - 4}, 5, s.colour, cv::FILLED, cv::LINE_AA);
    } else if (s.dashed) {
      dashedLine(img, {double(x), double(y - 4)}, {double(x + 40), double(y - 4)}, s.colour, 2);
    } else {
      cv::line(img, {x, y - 4}, {x + 40, y - 4}, s.colour, 2, cv::LINE_AA);
    }
    text(img, s.label, {x + 50, y});
    y += 26;
  }
  if (reference.ms > 0.0) {
    dashedLine(img, {double(x), double(y - 4)}, {double(x + 40), double(y - 4)}, reference.colour,
               1);
    text(img, reference.label, {x + 50, y});
    y += 26;
  }
  if (anyBlank) {
    cross(img, {x + 20, y - 4}, 7, kBlank);
    text(img, "blank frame (nothing drawn)", {x + 50, y});
  }
}

}  // namespace

void writeScalePlot(const std::string& path, const std::vector<PlotSeries>& series,
                    const std::string& title, const std::string& note,
                    const PlotReference& reference) {
  const LogAxes axes = axesFor(path, series, reference);
  cv::Mat img(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  drawGrid(img, axes);
  drawTitles(img, axes, title, note);
  if (reference.ms > 0.0) {
    const double y = axes.py(reference.ms);
    dashedLine(img, {double(axes.area.x), y}, {double(axes.area.x + axes.area.width), y},
               reference.colour, 1);
  }
  for (const PlotSeries& s : series) drawSeries(img, axes, s);
  drawLegend(img, axes, series, reference);
  writeImage(path, img);
}

}  // namespace pbpr::bench
