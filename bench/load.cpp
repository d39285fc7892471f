// pbpr-bench's load rows (load.h): LAS against LAZ of one cloud, and E57.
#include "load.h"

#include <pbpr/builtin.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <thread>

#include "common/options.h"
#include "common/timing.h"
#include "e57_writer.h"

namespace pbpr::bench {
namespace {

namespace fs = std::filesystem;

// This process's CPU time (user and system, every thread), in ms.
double cpuMs() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const auto ms = [](const timeval& t) { return t.tv_sec * 1000.0 + t.tv_usec / 1000.0; };
  return ms(u.ru_utime) + ms(u.ru_stime);
}

// `runs` loads of `path` into `row`: the median wall and CPU times, the
// points of the last.
void timeLoads(const std::string& path, int runs, LoadRow& row) {
  LoadOptions options;
  options.computeSamplingInterval = false;
  std::vector<double> wall, cpu;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = app::Clock::now();
    const double c0 = cpuMs();
    const PointCloud cloud = loadInputs({path}, options);
    wall.push_back(app::msSince(t0));
    cpu.push_back(cpuMs() - c0);
    row.points = cloud.size();
  }
  row.loadMs = median(wall);
  row.loadCpuMs = median(cpu);
}

// The cloud as `format`: LAS or LAZ by the library's writer, E57 (its
// coordinates alone, double cartesian: the case the row is to time) by
// tools/e57_writer.
LoadRow writeRow(const PointCloud& cloud, const fs::path& dir, const std::string& format) {
  LoadRow row;
  row.format = format;
  row.path = (dir / ("cloud." + format)).string();
  const auto t0 = app::Clock::now();
  if (format == "e57") {
    test::writeE57Cartesian(row.path, cloud.size(), [&](std::uint64_t i) {
      return cloud.world(static_cast<std::size_t>(i));
    });
  } else {
    writePointCloudLas(row.path, cloud);
  }
  row.writeMs = app::msSince(t0);
  row.bytes = fs::file_size(row.path);
  std::cerr << kProgram << ": wrote " << row.path << " (" << row.bytes / 1000000 << " MB) in "
            << fixed(row.writeMs / 1000.0, 1) << " s\n";
  return row;
}

}  // namespace

double LoadComparison::firstFrameRatio() const {
  if (rows.size() < 2 || !rows[0].firstFrame || !rows[1].firstFrame) return 0.0;
  const double las = rows[0].firstFrame->firstFrameMs;
  return las > 0.0 ? rows[1].firstFrame->firstFrameMs / las : 0.0;
}

void addLoadOptions(CLI::App& program, LoadArgs& load) {
  app::addOption(program, "--load-input", load.input,
                 "Load rows: INPUT (e.g. builtin:dense:20M) written once as LAS, as LAZ and as "
                 "E57 (double cartesian), each loaded (M points/s) and its first frame drawn in a "
                 "child process");
  app::addOption(program, "--load-runs", load.runs, "Loads of each file for the load rows (median)")
      ->check(CLI::Range(1, 100));
  program.add_flag("--load-keep", load.keep,
                   "Keep the load rows' LAS, LAZ and E57 files (in --scratch-dir) after the run");
}

std::optional<LoadComparison> measureLoad(const LoadArgs& load, const Args& args) {
  if (load.input.empty()) return std::nullopt;
  LoadComparison report;
  report.input = load.input;
  report.threads = std::max(1u, std::thread::hardware_concurrency());
  const fs::path dir = fs::path(args.scratchDir) / ("load-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::cerr << kProgram << ": load rows: making " << load.input << "\n";
    LoadOptions options;
    options.computeSamplingInterval = false;
    const PointCloud cloud = loadInputs({load.input}, options);
    report.pointFormat = cloud.hasColor() ? 3 : 1;
    report.rows.push_back(writeRow(cloud, dir, "las"));
    report.rows.push_back(writeRow(cloud, dir, "laz"));
    report.rows.push_back(writeRow(cloud, dir, "e57"));
  }  // the cloud is gone before the files are timed
  for (LoadRow& row : report.rows) {
    timeLoads(row.path, load.runs, row);
    std::cerr << kProgram << ": loaded " << row.path << ": " << fixed(row.mpps(), 1)
              << " M points/s\n";
  }
  for (LoadRow& row : report.rows) {
    const ChildSpec spec{row.path, "load " + row.format + " first frame", PointPath::Auto, false,
                         ""};
    ChildResult c = runChild(spec, args.frame);
    if (c.ok) {
      row.firstFrame = c;
    } else {
      report.errors.push_back(spec.label + ": " + c.error);
    }
  }
  if (!load.keep) {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  return report;
}

nlohmann::json loadJson(const std::optional<LoadComparison>& report) {
  if (!report) return nullptr;
  nlohmann::json rows = nlohmann::json::array();
  for (const LoadRow& r : report->rows) {
    nlohmann::json j = {{"format", r.format},  {"points", r.points},
                        {"bytes", r.bytes},    {"write_ms", r.writeMs},
                        {"load_ms", r.loadMs}, {"load_cpu_ms", r.loadCpuMs},
                        {"mpps", r.mpps()}};
    if (r.firstFrame) j["first_frame_ms"] = r.firstFrame->firstFrameMs;
    rows.push_back(j);
  }
  return {{"input", report->input},
          {"point_format", report->pointFormat},
          {"threads", report->threads},
          {"rows", rows},
          {"laz_over_las_first_frame", report->firstFrameRatio()},
          {"errors", report->errors}};
}

void printLoad(const std::optional<LoadComparison>& report, std::ostream& out) {
  if (!report) return;
  out << "\nLoad: " << report->input << ", point format " << report->pointFormat << ", "
      << report->threads << " cores\n";
  out << "  format      MB   write s   load ms   CPU ms   M points/s   first frame ms\n";
  for (const LoadRow& r : report->rows) {
    out << "  " << r.format << "    " << std::setw(8) << r.bytes / 1000000 << std::setw(10)
        << fixed(r.writeMs / 1000.0, 1) << std::setw(10) << fixed(r.loadMs, 0) << std::setw(9)
        << fixed(r.loadCpuMs, 0) << std::setw(13) << fixed(r.mpps(), 1) << std::setw(17)
        << (r.firstFrame ? fixed(r.firstFrame->firstFrameMs, 0) : std::string("-")) << "\n";
  }
  if (report->firstFrameRatio() > 0.0)
    out << "  first frame LAZ / LAS: " << fixed(report->firstFrameRatio(), 2) << "\n";
  for (const std::string& e : report->errors) out << "  failed: " << e << "\n";
}

}  // namespace pbpr::bench
