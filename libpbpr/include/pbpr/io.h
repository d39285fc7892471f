#pragma once
// Reading point sets. An INPUT string is a file path or builtin:NAME.
//
// Files: PLY (ASCII or binary; Stanford range scans keep their grid rows and
// columns), PCD (ascii, binary, binary_compressed; packed rgb/rgba), LAS 1.0
// to 1.4 and LAZ (point formats 0 to 10; LASzip's chunks decoded in
// parallel), PTX (one or more registered scans, each with its grid), plain text
// XYZ[RGB] (.xyz .txt .pts .csv), the vertices of OBJ files, and Stanford
// .conf alignment files (`bmesh FILE tx ty tz qx qy qz qw` lines, world =
// R(q)^T p + t, paths relative to the .conf). Several inputs are merged,
// each file a scan (a PTX file's scans stay scans). A file's format comes
// from one table (formats()): its extension, checked against a probe of its
// first bytes, which wins when the extension lies. Binary PLY, vertex-only
// ASCII PLY, binary PCD and LAS are read by libpbpr's own readers, in blocks
// straight into the cloud, text, OBJ and PTX by its line parsers; the rest
// through PCL (docs/input.md).

#include <pbpr/denoise.h>
#include <pbpr/point_cloud.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <map>
#include <string>
#include <vector>

namespace pbpr {

/// True for "builtin:..." strings.
bool isBuiltinInput(const std::string& input);

/// How far the reading of one file has got (see LoadOptions::progress).
struct LoadProgress {
  std::string input;            ///< the file being read (a .conf's scans one by one)
  std::string stage;            ///< "reading"; "re-reading" (a second pass); "done" once at the end
  double fraction = 0.0;        ///< of this stage, 0..1
  std::size_t bytesDone = 0;    ///< of bytesTotal
  std::size_t bytesTotal = 0;   ///< the bytes the load reads: header and the data it needs
  double elapsedSeconds = 0.0;  ///< since the reading of this file began
};

struct LoadOptions {
  DenoiseOptions denoise;  ///< off unless asked for
  bool computeSamplingInterval = true;
  /// Called while each file is read: by libpbpr's block readers (binary and
  /// vertex-only ASCII PLY, binary PCD, LAS, PTX) after every block of about
  /// 32 MB, by the others when they start; always once with stage "done".
  /// On the loading thread; keep it cheap.
  std::function<void(const LoadProgress&)> progress;
  /// Which of a format's readers reads it (formats() lists each format's):
  /// "auto" tries them in the table's order; "pbpr" only libpbpr's own
  /// (an error names the file when it does not take it); "pcl" PCL's,
  /// for PLY and PCD. A format without the reader named is read as "auto".
  std::string reader = "auto";
  /// Warnings are errors: what a load would warn about (LoadReport::warnings:
  /// a LAS header that its records contradict, an extension that lies
  /// about the content, NaN intensities, ...) throws pbpr::Error with the
  /// warning's text instead.
  bool strict = false;
};

/// One row of the format table (pbpr-batch formats, docs/input.md).
struct FormatInfo {
  std::string name;  ///< "ply", "pcd", "las", "laz", "e57", "ptx", ...
  std::string description;
  std::vector<std::string> extensions;  ///< lower case, with the dot
  std::string signature;                ///< what the probe of the first bytes looks for
  std::vector<std::string> yields;      ///< points, colour, intensity, classes, normals, ...
  std::vector<std::string> readers;     ///< in the order "auto" tries them
  bool reads = false;                   ///< false: recognised and refused with the reason
  bool writes = false;
};

/// The formats libpbpr knows, in the order their probes are tried.
std::vector<FormatInfo> formats();

/// The name of the format table's row that reads `path`, from its extension
/// and its first bytes. Throws pbpr::Error naming the file when none does.
std::string formatOf(const std::string& path);

struct LoadReport {
  struct Input {
    std::string input;
    std::size_t points = 0;  ///< finite points read
    std::size_t scans = 0;
    std::size_t droppedNonFinite = 0;
    double milliseconds = 0.0;
    std::string reader;  ///< which reader read it, e.g. "fast binary PLY", "PCL PLYReader"
    /// The format's own facts, by key: a LAS header's ("las.version",
    /// "las.point_format", "las.scale": "x y z", ...), a PTX file's scanner
    /// poses ("ptx.scan.0.scanner_position", ...); a .conf's: its scans'.
    std::map<std::string, std::string> metadata;
  };
  std::vector<Input> inputs;
  /// Each names its file: e.g. skipped .conf lines, a LAS header's fields
  /// that its records contradict, NaN intensities (LoadOptions::strict
  /// makes them errors).
  std::vector<std::string> warnings;
  std::vector<DenoiseStepReport> denoise;
  double samplingMilliseconds = 0.0;
  double totalMilliseconds = 0.0;
};

/// Loads and merges the inputs, then (optionally) denoises and measures the
/// sampling interval. Throws pbpr::Error naming the file (and the line, for a
/// .conf) and the problem; UsageError for an unknown builtin name. A file
/// whose points would not fit in the memory available (its header's count,
/// against MemAvailable and any cgroup limit) is refused before anything is
/// allocated, with the sizes in the message.
PointCloud loadInputs(const std::vector<std::string>& inputs, const LoadOptions& options = {},
                      LoadReport* report = nullptr);

/// A triangle mesh (a reference surface such as Stanford's reconstruction).
struct TriangleMesh {
  std::vector<glm::vec3> vertices;
  std::vector<glm::uvec3> triangles;
  std::string name;
};

/// Reads the triangles of a mesh file (PLY or OBJ) through PCL; throws
/// pbpr::Error naming the file when it has none or cannot be read.
TriangleMesh loadMesh(const std::string& path);

/// One input, no denoising.
PointCloud loadInput(const std::string& input);

/// Writes the cloud as a binary (little-endian) PLY file that loadInput()
/// reads back: per point x y z in world coordinates (origin + position;
/// float, or double when the origin is not zero, so geo-referenced clouds
/// keep their precision), then uchar red green blue when the cloud has
/// colour, float intensity when it has intensity and float nx ny nz when it
/// has normals. One element, so one scan: scan ids, grid cells and the
/// sampling interval are not written.
/// The bytes go to a temporary file in the same folder that is renamed into
/// place. Throws pbpr::Error naming the file when it cannot be written.
void writePointCloudPly(const std::string& path, const PointCloud& cloud);

/// How writePointCloudLas writes.
struct LasWriteOptions {
  /// The point data record format: 1 or 3 (LAS 1.2), 6 or 7 (LAS 1.4); 0
  /// chooses 3 for a cloud with colour and 1 without, or 7 and 6 when a
  /// class is above 31 or a return number above 7 (what 1 and 3 hold).
  int pointFormat = 0;
  /// A scale and offset to keep (a LAS input's own, so that its records'
  /// integers come back unchanged): used when the cloud's float positions
  /// are finer than half the scale and its extent fits in int32 steps;
  /// otherwise, and when false, they are chosen from the cloud (the
  /// smallest power of ten not below the positions' float resolution, the
  /// minimum rounded down to a whole unit; docs/input.md).
  bool keepQuantization = false;
  glm::dvec3 scale{0.001};
  glm::dvec3 offset{0.0};
  /// Threads that encode LAZ chunks (0: every core).
  unsigned threads = 0;
};

/// Writes the cloud as LAS, or as LAZ (LASzip-compressed, chunks of 50,000
/// points) when `path` ends in .laz: per point X Y Z (world coordinates,
/// quantized), intensity (LAS's whole values as they are, other ranges
/// mapped onto 0..65535), classification, return number, GPS time and RGB
/// (16 bits a channel) where the format has them; 0 for what the cloud
/// does not hold. A .copc.laz is refused (UsageError): COPC is its own
/// layout. The bytes go to a temporary file in the same folder that is
/// renamed into place. Throws pbpr::Error naming the file when it cannot be
/// written or the cloud does not fit the format asked for.
void writePointCloudLas(const std::string& path, const PointCloud& cloud,
                        const LasWriteOptions& options = {});

}  // namespace pbpr
