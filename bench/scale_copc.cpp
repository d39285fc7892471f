#include "scale_copc.h"

#include <pbpr/builtin.h>
#include <pbpr/copc.h>
#include <pbpr/error.h>
#include <pbpr/stream.h>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "common/timing.h"
#include "measure.h"

namespace pbpr::bench {

namespace {

std::vector<std::size_t> sizesOf(const std::string& list) {
  std::vector<std::size_t> sizes;
  std::string item;
  std::istringstream in(list);
  while (std::getline(in, item, ','))
    if (!item.empty()) sizes.push_back(parsePointCount(item, "--scale-copc " + item));
  if (sizes.empty())
    throw UsageError("--scale-copc '" + list + "': no point counts (e.g. --scale-copc 20M,200M)");
  return sizes;
}

// builtin:dense:N as COPC in the scratch folder: an earlier run's file when
// it holds N points, else written now (the cloud generated, then the
// octree built within the machine's memory).
CopcScaleRow copcFile(const CopcScaleArgs& args, std::size_t points) {
  CopcScaleRow row;
  row.points = points;
  std::filesystem::create_directories(args.scratchDir);
  row.file =
      (std::filesystem::path(args.scratchDir) / ("dense-" + shortCount(points) + ".copc.laz"))
          .string();
  std::error_code ec;
  if (std::filesystem::exists(row.file, ec)) {
    try {
      if (StreamedCloud(row.file).points() == points) {
        std::cerr << kProgram << ": reusing " << row.file << "\n";
        row.fileBytes = std::filesystem::file_size(row.file, ec);
        return row;
      }
    } catch (const Error&) {
      // Not a COPC file of these points: written again.
    }
  }
  std::cerr << kProgram << ": writing builtin:dense:" << shortCount(points) << " to " << row.file
            << " (once; later runs reuse it)\n";
  const auto t0 = app::Clock::now();
  DenseSurfaceOptions o;
  o.points = points;
  const CopcWriteReport report = writePointCloudCopc(row.file, makeDenseSurface(o));
  row.writeSeconds = app::secondsSince(t0);
  row.fileBytes = report.fileBytes;
  std::cerr << kProgram << ": wrote " << row.file << " (" << report.nodes << " nodes, depth "
            << report.depth << ", " << report.fileBytes / 1000000 << " MB) in "
            << fixed(row.writeSeconds, 1) << " s\n";
  return row;
}

}  // namespace

std::vector<CopcScaleRow> measureScaleCopc(const CopcScaleArgs& args, const FrameSettings& frame) {
  parseMemorySize(args.memoryLimit, "--memory-limit");  // checked before any work
  std::vector<CopcScaleRow> rows;
  for (std::size_t points : sizesOf(args.sizes)) {
    CopcScaleRow row = copcFile(args, points);
    row.memoryLimit = args.memoryLimit;
    ChildSpec spec;
    spec.input = row.file;
    spec.label = "copc " + shortCount(points) + " within " + args.memoryLimit;
    spec.path = PointPath::Auto;
    spec.timedFrames = true;
    spec.memoryLimit = args.memoryLimit;
    row.child = runChild(spec, frame);
    if (!row.child.ok)
      std::cerr << kProgram << ": " << spec.label << ": " << row.child.error << "\n";
    rows.push_back(std::move(row));
  }
  return rows;
}

void printScaleCopc(const std::vector<CopcScaleRow>& rows, std::ostream& out) {
  out << "COPC streamed (builtin:dense:N written as COPC, painterly turntable, one child each)\n";
  out << std::left << std::setw(8) << "points" << std::right << std::setw(10) << "file MB"
      << std::setw(8) << "limit" << std::setw(14) << "first frame" << std::setw(12) << "open ms"
      << std::setw(12) << "frame ms" << std::setw(14) << "peak RSS MB"
      << "\n";
  for (const CopcScaleRow& r : rows) {
    out << std::left << std::setw(8) << shortCount(r.points) << std::right << std::setw(10)
        << r.fileBytes / 1000000 << std::setw(8) << r.memoryLimit;
    if (!r.child.ok) {
      out << "  failed: " << r.child.error << "\n";
      continue;
    }
    out << std::setw(14) << fixed(r.child.firstFrameMs, 0) << std::setw(12)
        << fixed(r.child.loadMs, 0) << std::setw(12) << fixed(r.child.medianMs, 1) << std::setw(14)
        << fixed(r.child.peakRssMb, 0) << "\n";
  }
}

nlohmann::json scaleCopcJson(const std::vector<CopcScaleRow>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const CopcScaleRow& r : rows) {
    out.push_back({{"points", r.points},
                   {"file", r.file},
                   {"file_bytes", r.fileBytes},
                   {"write_s", r.writeSeconds},
                   {"memory_limit", r.memoryLimit},
                   {"ok", r.child.ok},
                   {"error", r.child.error},
                   {"first_frame_ms", r.child.firstFrameMs},
                   {"open_ms", r.child.loadMs},
                   {"first_render_ms", r.child.firstRenderMs},
                   {"median_ms", r.child.medianMs},
                   {"frames", r.child.frames},
                   {"peak_rss_mb", r.child.peakRssMb},
                   {"coverage", r.child.coverage}});
  }
  return out;
}

}  // namespace pbpr::bench
