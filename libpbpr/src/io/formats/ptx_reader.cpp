// PTX: the ASCII export of terrestrial scanners (Leica Cyclone and others).
// A file holds one or more scans, each
//
//   COLUMNS
//   ROWS
//   sx sy sz                scanner position      } read and checked as
//   ax ay az  (3 lines)     scanner axes          } numbers; the position
//                                                 } goes into the metadata
//   m00 m01 m02 0           the registration, row by row: its first three
//   m10 m11 m12 0           rows hold the rotation's columns, the last the
//   m20 m21 m22 0           translation: world = R p + t with R's column i
//   tx  ty  tz  1           the file's row i
//   x y z intensity [r g b] ROWS x COLUMNS lines, column by column
//
// with `0 0 0 ...` for a missing return. Each scan becomes a RawScan with
// its grid (row and column per point; missing returns are empty cells, not
// dropped points), registered into world coordinates.
#include <pbpr/error.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>

#include "io/line_reader.h"
#include "io/point_sink.h"
#include "io/read_context.h"
#include "io/text_token.h"
#include "io/utf8_bom.h"
#include "sys/memory.h"

namespace pbpr::io {
namespace {

constexpr int kMaxValues = 8;  // a point line has 4 or 7; one more says "too many"
// The shortest line a grid cell can take ("0 0 0 0\n"): a count beyond what
// the rest of the file could hold is refused before anything is reserved.
constexpr std::uint64_t kShortestPointLine = 8;

class PtxParser {
 public:
  PtxParser(const std::string& path, ReadContext& context,
            const std::function<void(RawScan&&)>& onScan)
      : path_(path), context_(context), onScan_(onScan), lines_(path, 0) {
    std::error_code ec;
    fileSize_ = std::filesystem::file_size(path, ec);
  }

  // Returns the number of scans read.
  int run() {
    context_.report(path_, "reading", 0, fileSize_);
    std::uint64_t reported = 0;
    const char* b = nullptr;
    const char* e = nullptr;
    while (lines_.next(b, e)) {
      if (lines_.lineNo() == 1) skipUtf8Bom(b, e);
      const int n = numbers(b, e);
      if (n > 0) line(n);
      if (lines_.blocks() != reported) {
        reported = lines_.blocks();
        context_.report(path_, "reading", lines_.position(), fileSize_);
      }
    }
    if (stage_ != Stage::Columns) {
      if (stage_ == Stage::Points) {
        fail("truncated: " + scanName() + " promises " + std::to_string(cells_) + " point lines (" +
             gridText() + "), the file ends after " + std::to_string(cell_));
      }
      fail("truncated: the file ends inside " + scanName() + "'s header");
    }
    if (scans_ == 0) throw Error(path_ + ": not a PTX file: it holds no scan (only blank lines)");
    return scans_;
  }

 private:
  enum class Stage { Columns, Rows, Position, Axes, Matrix, Points };

  [[noreturn]] void fail(const std::string& why) const {
    throw Error(path_ + ":" + std::to_string(lines_.lineNo()) + ": " + why);
  }

  std::string scanName() const { return "scan " + std::to_string(scans_ + 1); }
  std::string gridText() const {
    return std::to_string(columns_) + " columns x " + std::to_string(rows_) + " rows";
  }

  // The blank-separated numbers of the line into v_; how many there are
  // (at most kMaxValues + 1: more are not parsed).
  int numbers(const char* q, const char* e) {
    int n = 0;
    for (;;) {
      while (q < e && isSpaceTabOrReturn(*q)) ++q;
      if (q == e) return n;
      if (n == kMaxValues + 1) return n;
      const char* start = q;
      if (*q == '+') ++q;                           // from_chars takes no leading '+'
      const auto r = doubleFromChars(q, e, v_[n]);  // 1e-400 reads as 0
      if (r.ec != std::errc() || (r.ptr < e && !isSpaceTabOrReturn(*r.ptr))) {
        const char* stop = start;
        while (stop < e && !isSpaceTabOrReturn(*stop)) ++stop;
        const bool tooLarge = r.ec == std::errc::result_out_of_range && r.ptr == stop;
        fail("'" + printableToken(start, stop) + "' is " +
             (tooLarge ? "a number too large for a double (beyond 1.8e308)" : "not a number"));
      }
      q = r.ptr;
      ++n;
    }
  }

  void expectCount(int n, int wanted, const std::string& what) const {
    if (n == wanted) {
      for (int k = 0; k < n; ++k) {
        if (!std::isfinite(v_[k])) fail(what + ": " + std::to_string(v_[k]) + " is not finite");
      }
      return;
    }
    fail(what + " needs " + std::to_string(wanted) + (wanted == 1 ? " number" : " numbers") +
         ", this line has " + std::to_string(n));
  }

  int count(const std::string& what) const {
    if (!(v_[0] >= 1.0 && v_[0] <= 2147483647.0) || v_[0] != std::floor(v_[0]))
      fail(what + " " + std::to_string(v_[0]) + " is not a whole number from 1 to 2^31 - 1");
    return static_cast<int>(v_[0]);
  }

  void line(int n) {
    switch (stage_) {
      case Stage::Columns:
        if (n != 1 && scans_ > 0) {
          fail(std::to_string(n) + " values where " + scanName() +
               "'s column count should be: scan " + std::to_string(scans_) +
               " has more point lines than its counts promise");
        }
        expectCount(n, 1, "not a PTX file: a scan starts with its column count, which");
        columns_ = count("the column count");
        stage_ = Stage::Rows;
        return;
      case Stage::Rows:
        expectCount(n, 1, "the row count");
        rows_ = count("the row count");
        stage_ = Stage::Position;
        return;
      case Stage::Position:
        expectCount(n, 3, "the scanner position");
        context_.setMetadata(poseKey("scanner_position"),
                             exactText(glm::dvec3(v_[0], v_[1], v_[2])));
        stage_ = Stage::Axes;
        headerRow_ = 0;
        return;
      case Stage::Axes:
        expectCount(n, 3, "scanner axis " + std::to_string(headerRow_ + 1));
        if (++headerRow_ == 3) {
          stage_ = Stage::Matrix;
          headerRow_ = 0;
        }
        return;
      case Stage::Matrix:
        expectCount(n, 4, "row " + std::to_string(headerRow_ + 1) + " of the registration matrix");
        for (int k = 0; k < 4; ++k) m_[headerRow_][k] = v_[k];
        if (++headerRow_ == 4) beginScan();
        return;
      case Stage::Points: point(n); return;
    }
  }

  // The 4 x 4 must be a rigid transform written as PTX writes it.
  void checkMatrix() const {
    for (int i = 0; i < 4; ++i) {
      if (std::abs(m_[i][3] - (i == 3 ? 1.0 : 0.0)) > 1e-6) {
        fail("malformed registration matrix: its last column must be 0 0 0 1, row " +
             std::to_string(i + 1) + " ends in " + std::to_string(m_[i][3]));
      }
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const double d = m_[i][0] * m_[j][0] + m_[i][1] * m_[j][1] + m_[i][2] * m_[j][2];
        if (std::abs(d - (i == j ? 1.0 : 0.0)) > 1e-3) {
          fail(
              "malformed registration matrix: its first three rows are not a rotation's "
              "(rows " +
              std::to_string(i + 1) + " and " + std::to_string(j + 1) + " have the dot product " +
              std::to_string(d) + ")");
        }
      }
    }
    const double det = m_[0][0] * (m_[1][1] * m_[2][2] - m_[1][2] * m_[2][1]) -
                       m_[0][1] * (m_[1][0] * m_[2][2] - m_[1][2] * m_[2][0]) +
                       m_[0][2] * (m_[1][0] * m_[2][1] - m_[1][1] * m_[2][0]);
    if (det < 0.0) fail("malformed registration matrix: it mirrors (determinant -1)");
  }

  // The scan's pose in the load report: "ptx.scan.K.KEY".
  std::string poseKey(const char* key) const {
    return "ptx.scan." + std::to_string(scans_) + "." + key;
  }

  void beginScan() {
    checkMatrix();
    std::string registration;
    for (const auto& row : m_) {
      for (const double v : row) registration += (registration.empty() ? "" : " ") + exactText(v);
    }
    context_.setMetadata(poseKey("registration"), registration);
    cells_ = static_cast<std::uint64_t>(rows_) * static_cast<std::uint64_t>(columns_);
    const std::uint64_t rest = fileSize_ - std::min(fileSize_, lines_.position());
    if (cells_ > rest / kShortestPointLine + 1) {
      fail("truncated: " + scanName() + " promises " + std::to_string(cells_) + " point lines (" +
           gridText() + "), the " + std::to_string(rest) + " bytes left in the file hold at most " +
           std::to_string(rest / kShortestPointLine + 1));
    }
    SinkAttributes a;
    a.intensity = a.grid = a.color = true;
    sys::checkMemory(path_, cells_, ScanSink::bytesFor(cells_, a));
    scan_ = RawScan{};
    scan_.xyz.reserve(cells_);
    scan_.intensities.reserve(cells_);
    scan_.rows.reserve(cells_);
    scan_.cols.reserve(cells_);
    cell_ = 0;
    width_ = 0;
    stage_ = Stage::Points;
  }

  void point(int n) {
    if (n < 4) {
      fail("a short line: " + std::to_string(n) + (n == 1 ? " value" : " values") +
           ", a point line holds x y z intensity [r g b] (" + scanName() + " promises " +
           std::to_string(cells_) + " point lines, " + gridText() + "; this is its line " +
           std::to_string(cell_ + 1) + ")");
    }
    if (n != 4 && n != 7) {
      fail(std::to_string(n) +
           " values: a point line holds 4 (x y z intensity) or 7 (x y z "
           "intensity r g b)");
    }
    if (width_ == 0) width_ = n;
    if (n != width_) {
      fail(std::to_string(n) + " values, the earlier point lines of " + scanName() + " have " +
           std::to_string(width_));
    }
    const std::uint64_t k = cell_++;
    const glm::dvec3 p(v_[0], v_[1], v_[2]);
    if (p.x == 0.0 && p.y == 0.0 && p.z == 0.0) {  // a missing return: an empty cell
      if (cell_ == cells_) endScan();
      return;
    }
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++scan_.droppedNonFinite;
    } else {
      scan_.xyz.emplace_back(m_[0][0] * p.x + m_[1][0] * p.y + m_[2][0] * p.z + m_[3][0],
                             m_[0][1] * p.x + m_[1][1] * p.y + m_[2][1] * p.z + m_[3][1],
                             m_[0][2] * p.x + m_[1][2] * p.y + m_[2][2] * p.z + m_[3][2]);
      scan_.intensities.push_back(static_cast<float>(v_[3]));
      scan_.cols.push_back(static_cast<std::int32_t>(k / static_cast<std::uint64_t>(rows_)));
      scan_.rows.push_back(static_cast<std::int32_t>(k % static_cast<std::uint64_t>(rows_)));
      if (n == 7) {
        if (scan_.colors.empty()) scan_.colors.reserve(cells_);
        scan_.colors.emplace_back(channel(v_[4]), channel(v_[5]), channel(v_[6]));
      }
    }
    if (cell_ == cells_) endScan();
  }

  std::uint8_t channel(double c) const {
    if (!(c >= 0.0 && c <= 255.0) || c != std::floor(c))
      fail("colour " + std::to_string(c) + " is not a whole number in 0..255");
    return static_cast<std::uint8_t>(c);
  }

  void endScan() {
    scan_.source = path_ + "#" + std::to_string(scans_);
    scan_.gridWidth = columns_;
    scan_.gridHeight = rows_;
    ++scans_;
    context_.setMetadata("ptx.scans", std::to_string(scans_));
    stage_ = Stage::Columns;
    onScan_(std::move(scan_));
  }

  const std::string& path_;
  ReadContext& context_;
  const std::function<void(RawScan&&)>& onScan_;
  LineReader lines_;
  std::uint64_t fileSize_ = 0;
  double v_[kMaxValues + 1] = {};
  double m_[4][4] = {};
  Stage stage_ = Stage::Columns;
  int headerRow_ = 0;
  int columns_ = 0, rows_ = 0;
  int width_ = 0;  ///< values per point line in this scan: 4 or 7
  std::uint64_t cells_ = 0, cell_ = 0;
  int scans_ = 0;
  RawScan scan_;
};

}  // namespace

int readPtx(const std::string& path, ReadContext& context,
            const std::function<void(RawScan&&)>& onScan) {
  context.reader = "PTX";
  PtxParser parser(path, context, onScan);
  return parser.run();
}

}  // namespace pbpr::io
