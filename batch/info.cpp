// pbpr-batch info (what INPUT... holds) and formats (the format table).
#include "info.h"

#include <pbpr/io.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/main.h"

namespace pbpr::cli {
namespace {

nlohmann::json vec3Json(const glm::dvec3& v) {
  return nlohmann::json::array({v.x, v.y, v.z});
}

// The LAS facts of an input's metadata ("las.*", io.h), as the reader wrote them.
struct LasFacts {
  const std::map<std::string, std::string>& metadata;

  bool present() const { return metadata.count("las.version") != 0; }
  const std::string& text(const char* key) const { return metadata.at(std::string("las.") + key); }
  long long integer(const char* key) const { return std::stoll(text(key)); }
  glm::dvec3 vec3(const char* key) const {
    std::istringstream in(text(key));
    glm::dvec3 v(0.0);
    in >> v.x >> v.y >> v.z;
    return v;
  }
};

nlohmann::json lasJson(const LasFacts& las) {
  return {{"version", las.text("version")},
          {"point_format", las.integer("point_format")},
          {"record_length", las.integer("record_length")},
          {"extra_bytes", las.integer("extra_bytes")},
          {"header_points", std::stoull(las.text("header_points"))},
          {"vlrs", las.integer("vlrs")},
          {"evlrs", las.integer("evlrs")},
          {"scale", vec3Json(las.vec3("scale"))},
          {"offset", vec3Json(las.vec3("offset"))},
          {"header_bounds",
           {{"min", vec3Json(las.vec3("header_bounds_min"))},
            {"max", vec3Json(las.vec3("header_bounds_max"))}}},
          {"waveform", las.text("waveform") == "true"}};
}

// One line per LAS input: what its header says.
void printLas(const std::string& input, const LasFacts& las) {
  const glm::dvec3 scale = las.vec3("scale"), offset = las.vec3("offset");
  std::cout << "LAS " << las.text("version") << " " << input << ": point format "
            << las.integer("point_format") << ", " << las.integer("record_length")
            << "-byte records (" << las.integer("extra_bytes") << " extra bytes), "
            << las.text("header_points") << " points in the header, " << las.integer("vlrs")
            << " VLRs, " << las.integer("evlrs") << " EVLRs, scale " << scale.x << " " << scale.y
            << " " << scale.z << ", offset " << offset.x << " " << offset.y << " " << offset.z
            << (las.text("waveform") == "true" ? ", waveform packets (not read)" : "") << "\n";
}

// The LAZ container's facts of an input's metadata ("laz.*"), beside its LAS ones.
bool hasLaz(const std::map<std::string, std::string>& metadata) {
  return metadata.count("laz.compressor") != 0;
}

nlohmann::json lazJson(const std::map<std::string, std::string>& m) {
  const std::string& size = m.at("laz.chunk_size");
  nlohmann::json chunkSize = size;
  if (size != "variable" && size != "none") chunkSize = std::stoull(size);
  return {{"compressor", m.at("laz.compressor")},
          {"laszip_version", m.at("laz.version")},
          {"chunk_size", chunkSize},
          {"chunks", std::stoull(m.at("laz.chunks"))},
          {"items", m.at("laz.items")}};
}

// One line per LAZ input: how its points are compressed.
void printLaz(const std::string& input, const std::map<std::string, std::string>& m) {
  const std::string& size = m.at("laz.chunk_size");
  std::cout << "LAZ " << input << ": LASzip " << m.at("laz.version") << ", "
            << m.at("laz.compressor") << ", " << m.at("laz.chunks")
            << (m.at("laz.chunks") == "1" ? " chunk (" : " chunks (")
            << (size == "variable" ? "of variable size"
                : size == "none"   ? "one stream, no chunk table"
                                   : "of " + size + " points")
            << "), items " << m.at("laz.items") << "\n";
}

// What a cloud's Gaussians (3D Gaussian splat captures) span: those with
// a known shape (scales above 0; a merged scan without Gaussians has none).
struct SplatStats {
  std::size_t count = 0;
  float opacityMin = 0, opacityMax = 0, opacityMedian = 0;
  float scaleMin = 0, scaleMax = 0;
  float largestMedian = 0;  ///< the median of each Gaussian's largest scale
};

float median(std::vector<float>& v) {
  if (v.empty()) return 0.0f;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

SplatStats splatStats(const PointCloud& cloud) {
  SplatStats s;
  std::vector<float> opacities, largest;
  for (std::size_t i = 0; i < cloud.splatScales.size(); ++i) {
    const glm::vec3& g = cloud.splatScales[i];
    if (!(g.x > 0.0f)) continue;
    const float lo = std::min({g.x, g.y, g.z}), hi = std::max({g.x, g.y, g.z});
    const float o = cloud.hasOpacity() ? cloud.opacities[i] : 1.0f;
    s.scaleMin = s.count == 0 ? lo : std::min(s.scaleMin, lo);
    s.scaleMax = s.count == 0 ? hi : std::max(s.scaleMax, hi);
    s.opacityMin = s.count == 0 ? o : std::min(s.opacityMin, o);
    s.opacityMax = s.count == 0 ? o : std::max(s.opacityMax, o);
    opacities.push_back(o);
    largest.push_back(hi);
    ++s.count;
  }
  s.opacityMedian = median(opacities);
  s.largestMedian = median(largest);
  return s;
}

nlohmann::json splatJson(const SplatStats& s) {
  return {
      {"count", s.count},
      {"opacity", {{"min", s.opacityMin}, {"max", s.opacityMax}, {"median", s.opacityMedian}}},
      {"scale", {{"min", s.scaleMin}, {"max", s.scaleMax}, {"median_largest", s.largestMedian}}}};
}

void printSplats(const SplatStats& s) {
  std::cout << "Gaussian splats: " << s.count << ", opacity " << s.opacityMin << " to "
            << s.opacityMax << " (median " << s.opacityMedian << "), scale " << s.scaleMin << " to "
            << s.scaleMax << " (median of the largest axes " << s.largestMedian << ")\n";
}

// A splat input's facts ("splat.*"): its format and spherical-harmonic degree.
void printSplatInput(const std::string& input, const std::map<std::string, std::string>& m) {
  if (m.count("splat.format") == 0) return;
  std::cout << m.at("splat.format") << " " << input << ": spherical harmonics of degree "
            << m.at("splat.sh_degree");
  if (m.count("splat.sh_rest") != 0 && m.at("splat.sh_rest") != "0")
    std::cout << " (" << m.at("splat.sh_rest") << " f_rest_* coefficients, not read)";
  std::cout << ", colours from degree 0\n";
}

nlohmann::json splatInputJson(const std::map<std::string, std::string>& m) {
  nlohmann::json j = {{"format", m.at("splat.format")}};
  const std::string& degree = m.at("splat.sh_degree");
  j["sh_degree"] = degree == "unknown" ? nlohmann::json() : nlohmann::json(std::stoi(degree));
  if (m.count("splat.sh_rest") != 0 && m.at("splat.sh_rest") != "0")
    j["sh_rest"] = std::stoi(m.at("splat.sh_rest"));
  return j;
}

// The E57 facts of an input's metadata ("e57.*", written by the E57
// reader): the file's, then one entry per data3D scan.
struct E57Facts {
  const std::map<std::string, std::string>& metadata;

  bool present() const { return metadata.count("e57.version") != 0; }
  std::string text(const std::string& key) const {
    const auto it = metadata.find("e57." + key);
    return it == metadata.end() ? std::string() : it->second;
  }
  std::size_t scans() const { return std::stoul(text("scans")); }
  std::string scan(std::size_t k, const char* key) const {
    return text("scan." + std::to_string(k) + "." + key);
  }
  std::vector<double> numbers(std::size_t k, const char* key) const {
    std::istringstream in(scan(k, key));
    std::vector<double> v;
    for (double x = 0.0; in >> x;) v.push_back(x);
    return v;
  }
};

nlohmann::json e57ScanJson(const E57Facts& e57, std::size_t k) {
  nlohmann::json s = {{"index", k},
                      {"name", e57.scan(k, "name")},
                      {"guid", e57.scan(k, "guid")},
                      {"coordinates", e57.scan(k, "coordinates")},
                      {"records", std::stoull(e57.scan(k, "records"))},
                      {"points", std::stoull(e57.scan(k, "points"))},
                      {"invalid", std::stoull(e57.scan(k, "invalid"))},
                      {"fields", e57.scan(k, "fields")}};
  if (!e57.scan(k, "rotation").empty()) {
    s["rotation"] = e57.numbers(k, "rotation");
    s["translation"] = e57.numbers(k, "translation");
  }
  for (const char* key : {"description", "sensor_vendor", "sensor_model", "sensor_serial"}) {
    if (!e57.scan(k, key).empty()) s[key] = e57.scan(k, key);
  }
  if (!e57.scan(k, "bounds_min").empty()) {
    s["bounds"] = {{"min", e57.numbers(k, "bounds_min")}, {"max", e57.numbers(k, "bounds_max")}};
  }
  if (!e57.scan(k, "grid").empty()) s["grid"] = e57.numbers(k, "grid");
  return s;
}

nlohmann::json e57Json(const E57Facts& e57) {
  nlohmann::json j = {{"version", e57.text("version")},
                      {"guid", e57.text("guid")},
                      {"library", e57.text("library")},
                      {"scans", nlohmann::json::array()}};
  for (std::size_t k = 0; k < e57.scans(); ++k) {
    // A scan the reader did not reach (an error stopped it) has no counts.
    if (e57.scan(k, "points").empty()) continue;
    j["scans"].push_back(e57ScanJson(e57, k));
  }
  return j;
}

// What an E57 input holds: a line for the file, two per scan.
void printE57(const std::string& input, const E57Facts& e57) {
  const std::size_t n = e57.scans();
  std::cout << "E57 " << e57.text("version") << " " << input << ": " << n
            << (n == 1 ? " scan" : " scans");
  if (!e57.text("library").empty()) std::cout << ", written by " << e57.text("library");
  std::cout << "\n";
  for (std::size_t k = 0; k < n; ++k) {
    std::cout << "  scan " << k;
    if (!e57.scan(k, "name").empty()) std::cout << " '" << e57.scan(k, "name") << "'";
    std::cout << ": " << e57.scan(k, "records") << " records, " << e57.scan(k, "points")
              << " points (" << e57.scan(k, "invalid") << " invalid), "
              << e57.scan(k, "coordinates");
    if (!e57.scan(k, "grid").empty()) {
      const std::vector<double> g = e57.numbers(k, "grid");
      std::cout << ", grid " << g.at(0) << " x " << g.at(1);
    }
    if (e57.scan(k, "rotation").empty()) {
      std::cout << ", no pose";
    } else {
      std::cout << ", rotation (w x y z) " << e57.scan(k, "rotation") << ", translation "
                << e57.scan(k, "translation");
    }
    std::string sensor;
    for (const char* key : {"sensor_vendor", "sensor_model", "sensor_serial"}) {
      if (!e57.scan(k, key).empty()) sensor += (sensor.empty() ? "" : " ") + e57.scan(k, key);
    }
    if (!sensor.empty()) std::cout << ", sensor " << sensor;
    std::cout << "\n    fields: " << e57.scan(k, "fields") << "\n";
  }
}

// The other formats' facts (a PTX file's scanner poses), one line each.
void printMetadata(const std::string& input, const std::map<std::string, std::string>& metadata) {
  for (const auto& [key, value] : metadata) {
    if (key.rfind("las.", 0) != 0 && key.rfind("laz.", 0) != 0 && key.rfind("e57.", 0) != 0 &&
        key.rfind("splat.", 0) != 0)
      std::cout << "  " << input << " " << key << ": " << value << "\n";
  }
}

void printInfoJson(const PointCloud& cloud, const LoadReport& report, const glm::dvec3& lo,
                   const glm::dvec3& hi) {
  nlohmann::json j;
  j["points"] = cloud.size();
  j["scans"] = cloud.scanCount();
  j["bounds"] = {{"min", vec3Json(lo)}, {"max", vec3Json(hi)}};
  j["sampling_interval"] = cloud.samplingInterval;
  j["has_color"] = cloud.hasColor();
  j["has_intensity"] = cloud.hasIntensity();
  j["has_normals"] = cloud.hasNormals();
  j["has_grid"] = cloud.hasGrid();
  j["has_classification"] = cloud.hasClassification();
  j["has_return_number"] = cloud.hasReturnNumber();
  j["has_gps_time"] = cloud.hasGpsTime();
  if (cloud.hasSplats()) {
    j["has_splats"] = true;
    j["splats"] = splatJson(splatStats(cloud));
  }
  j["origin"] = vec3Json(cloud.origin);
  j["load_ms"] = report.totalMilliseconds;
  j["sampling_ms"] = report.samplingMilliseconds;
  j["inputs"] = nlohmann::json::array();
  for (const LoadReport::Input& in : report.inputs) {
    j["inputs"].push_back({{"input", in.input},
                           {"points", in.points},
                           {"scans", in.scans},
                           {"dropped_non_finite", in.droppedNonFinite},
                           {"reader", in.reader},
                           {"ms", in.milliseconds}});
    if (!in.metadata.empty()) j["inputs"].back()["metadata"] = in.metadata;
    if (LasFacts las{in.metadata}; las.present()) j["inputs"].back()["las"] = lasJson(las);
    if (hasLaz(in.metadata)) j["inputs"].back()["laz"] = lazJson(in.metadata);
    if (in.metadata.count("splat.format") != 0)
      j["inputs"].back()["splat"] = splatInputJson(in.metadata);
    if (E57Facts e57{in.metadata}; e57.present()) j["inputs"].back()["e57"] = e57Json(e57);
  }
  j["scan_details"] = nlohmann::json::array();
  for (const ScanInfo& s : cloud.scans) {
    j["scan_details"].push_back({{"source", s.source},
                                 {"points", s.points},
                                 {"grid", {s.gridWidth, s.gridHeight}},
                                 {"sampling_interval", s.samplingInterval}});
  }
  j["denoise"] = nlohmann::json::array();
  for (const DenoiseStepReport& d : report.denoise) {
    j["denoise"].push_back({{"step", d.step},
                            {"parameters", d.parameters},
                            {"points_before", d.pointsBefore},
                            {"points_after", d.pointsAfter},
                            {"removed", d.pointsBefore - d.pointsAfter},
                            {"moved", d.moved},
                            {"mean_displacement", d.meanDisplacement},
                            {"ms", d.milliseconds}});
  }
  j["warnings"] = report.warnings;
  std::cout << j.dump(2) << "\n";
}

void printInfoText(const PointCloud& cloud, const LoadReport& report, const glm::dvec3& lo,
                   const glm::dvec3& hi) {
  std::cout << "points: " << cloud.size() << "\n"
            << "scans: " << cloud.scanCount() << "\n";
  // A cloud stored relative to an origin (geo-referenced: millions of
  // metres) shows its bounds to the millimetre; others to 6 digits.
  if (cloud.origin != glm::dvec3(0.0)) {
    std::cout << std::fixed << std::setprecision(3);
  } else {
    std::cout << std::setprecision(6);
  }
  std::cout << "bounds: min " << lo.x << " " << lo.y << " " << lo.z << ", max " << hi.x << " "
            << hi.y << " " << hi.z << "\n";
  std::cout.unsetf(std::ios::fixed);
  std::cout << std::setprecision(6) << "sampling interval: " << cloud.samplingInterval << "\n"
            << "colour: " << (cloud.hasColor() ? "yes" : "no")
            << ", intensity: " << (cloud.hasIntensity() ? "yes" : "no")
            << ", normals: " << (cloud.hasNormals() ? "yes" : "no")
            << ", range grid: " << (cloud.hasGrid() ? "yes" : "no") << "\n"
            << "classification: " << (cloud.hasClassification() ? "yes" : "no")
            << ", return number: " << (cloud.hasReturnNumber() ? "yes" : "no")
            << ", GPS time: " << (cloud.hasGpsTime() ? "yes" : "no") << "\n"
            << "load time: " << std::fixed << std::setprecision(1) << report.totalMilliseconds
            << " ms (sampling interval " << report.samplingMilliseconds << " ms)\n";
  std::cout.unsetf(std::ios::fixed);
  std::cout << std::setprecision(6);
  if (cloud.hasSplats()) printSplats(splatStats(cloud));
  if (cloud.scans.size() > 1) {
    for (const ScanInfo& s : cloud.scans) {
      std::cout << "  scan " << s.source << ": " << s.points << " points";
      if (s.gridWidth > 0) std::cout << ", grid " << s.gridWidth << " x " << s.gridHeight;
      std::cout << ", sampling interval " << s.samplingInterval << "\n";
    }
  }
  for (const LoadReport::Input& in : report.inputs) {
    if (LasFacts las{in.metadata}; las.present()) printLas(in.input, las);
    if (hasLaz(in.metadata)) printLaz(in.input, in.metadata);
    printSplatInput(in.input, in.metadata);
    if (E57Facts e57{in.metadata}; e57.present()) printE57(in.input, e57);
    printMetadata(in.input, in.metadata);
  }
  if (report.denoise.empty()) {
    std::cout << "denoise: none\n";
  }
  for (const DenoiseStepReport& d : report.denoise) {
    std::cout << "denoise " << d.step << " (" << d.parameters << "): removed "
              << (d.pointsBefore - d.pointsAfter) << " of " << d.pointsBefore << ", moved "
              << d.moved << "\n";
  }
}

}  // namespace

int runInfo(const InfoArgs& args) {
  LoadReport report;
  // --json carries the warnings itself; progress still goes to stderr.
  const PointCloud cloud = cli::loadFromArgs(args.input, &report, args.json, true);
  const Bounds b = cloud.bounds();
  const glm::dvec3 lo = cloud.origin + glm::dvec3(b.min);
  const glm::dvec3 hi = cloud.origin + glm::dvec3(b.max);
  if (args.json) {
    printInfoJson(cloud, report, lo, hi);
  } else {
    printInfoText(cloud, report, lo, hi);
  }
  return app::kExitOk;
}

std::string joined(const std::vector<std::string>& words, const char* separator) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : separator) + w;
  return out;
}

int runFormats(const FormatsArgs& args) {
  const std::vector<FormatInfo> table = formats();
  if (args.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const FormatInfo& f : table) {
      j.push_back({{"name", f.name},
                   {"description", f.description},
                   {"extensions", f.extensions},
                   {"signature", f.signature},
                   {"yields", f.yields},
                   {"readers", f.readers},
                   {"reads", f.reads},
                   {"writes", f.writes}});
    }
    std::cout << j.dump(2) << "\n";
    return app::kExitOk;
  }
  std::cout << std::left << std::setw(6) << "name" << std::setw(22) << "extensions" << std::setw(11)
            << "readers" << std::setw(7) << "writes"
            << "yields\n";
  for (const FormatInfo& f : table) {
    std::cout << std::setw(6) << f.name << std::setw(22) << joined(f.extensions, " ")
              << std::setw(11) << (f.reads ? joined(f.readers, ", ") : "(refused)") << std::setw(7)
              << (f.writes ? "yes" : "no") << joined(f.yields, ", ") << "\n"
              << "      " << f.description << "; probe: " << f.signature << "\n";
  }
  return app::kExitOk;
}

}  // namespace pbpr::cli
