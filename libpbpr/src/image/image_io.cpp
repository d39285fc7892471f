#include <pbpr/error.h>
#include <pbpr/image_io.h>

#include <unistd.h>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <vector>

#include "io/format_table.h"
#include "modules/codecs_module.h"

namespace pbpr {

namespace fs = std::filesystem;

namespace {

// The formats every OpenCV build writes in 8 bits (its own PNG, JPEG and
// TIFF codecs): not probed. `e` in lower case.
bool alwaysWritten(const std::string& e) {
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".tif" || e == ".tiff";
}

// A name beside `path` no other process sharing the folder uses (shards on
// other hosts, containers that all run as PID 1): the pid and a random
// token, ending in `ext` (the codecs go by the extension).
fs::path temporaryBeside(const fs::path& path, const std::string& ext) {
  std::random_device entropy;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  return dir / ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                std::to_string(entropy()) + ext);
}

}  // namespace

void checkImageOutputPath(const std::string& path) {
  const fs::path p(path);
  const std::string ext = p.extension().string();
  if (ext.empty()) throw UsageError(path + ": the file name needs an extension (.png, .tiff, ...)");
  // Loaded here, so that an installation without it fails before the rendering.
  const modules::CodecsModule& codecs = modules::codecs();
  if (!alwaysWritten(io::lowerExtension(path))) {
    if (!codecs.haveImageWriter(path))
      throw UsageError(path + ": OpenCV cannot write '" + ext + "' files");
    // A writer may exist and still refuse what is written here (8-bit
    // colour; OpenEXR takes floats only): probed on one pixel, so -o x.exr
    // fails before the rendering rather than after it.
    bool encodes = false;
    try {
      std::vector<unsigned char> probe;
      encodes = codecs.encode(ext, cv::Mat(1, 1, CV_8UC3, cv::Scalar::all(0)), probe, {});
    } catch (const cv::Exception&) {
    }
    if (!encodes)
      throw UsageError(path + ": OpenCV cannot write 8-bit images as '" + ext +
                       "' (use .png or .tiff)");
  }
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(path + ": folder " + dir.string() + " does not exist");
  if (fs::is_directory(p, ec)) throw Error(path + ": is a folder");
  if (::access(dir.c_str(), W_OK) != 0) {
    throw Error(path + ": folder " + dir.string() + " is not writable: " + std::strerror(errno));
  }
}

void writeImage(const std::string& path, const cv::Mat& image) {
  if (image.empty()) throw Error(path + ": refusing to write an empty image");
  checkImageOutputPath(path);
  const fs::path p(path);
  const std::string ext = p.extension().string();

  // OpenCV stores a 3-channel float TIFF as SGILOG (LogLuv, about 1% off)
  // unless a compression is named: LZW, its choice for every other TIFF,
  // keeps the floats exact.
  std::vector<int> params;
  const std::string lower = io::lowerExtension(path);
  if (image.type() == CV_32FC3 && (lower == ".tif" || lower == ".tiff"))
    params = {cv::IMWRITE_TIFF_COMPRESSION, 5};  // COMPRESSION_LZW
  std::vector<unsigned char> bytes;
  try {
    if (!modules::codecs().encode(ext, image, bytes, params))
      throw UsageError(path + ": OpenCV cannot encode " + ext);
  } catch (const cv::Exception& e) {
    throw UsageError(path + ": cannot encode this image as " + ext + " (" + e.err + ")");
  }

  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;

  // Write beside the target, then rename: readers see the whole file or none.
  const fs::path tmp = temporaryBeside(p, ext);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write in " + dir.string() + ": " + std::strerror(errno));
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      const std::string why = std::strerror(errno);
      out.close();
      fs::remove(tmp, ec);
      throw Error(path + ": writing failed: " + why);
    }
  }
  fs::rename(tmp, p, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot move the finished file into place: " + ec.message());
  }
}

namespace {

std::uint32_t crc32(const unsigned char* p, std::size_t n) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::uint32_t bigEndian32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         std::uint32_t(p[3]);
}

const unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

// Why `b` is not a whole PNG file, or "": the signature, then chunks
// (length, type, data, CRC) from IHDR to IEND, each inside the file and
// with its CRC right. What libpng would otherwise report on stderr.
std::string pngProblem(const std::vector<unsigned char>& b) {
  std::size_t at = sizeof kPngSignature;
  bool first = true;
  while (at < b.size()) {
    if (b.size() - at < 12)
      return "truncated: a chunk at byte " + std::to_string(at) + " is cut off";
    const std::uint32_t length = bigEndian32(&b[at]);
    const std::string type(reinterpret_cast<const char*>(&b[at + 4]), 4);
    if (length > b.size() - at - 12) {
      return "truncated: chunk " + type + " at byte " + std::to_string(at) + " needs " +
             std::to_string(length) + " bytes, the file ends " +
             std::to_string(b.size() - at - 12) + " bytes after its header";
    }
    if (first && type != "IHDR") return "the first chunk is not IHDR";
    first = false;
    if (crc32(&b[at + 4], length + 4) != bigEndian32(&b[at + 8 + length]))
      return "chunk " + type + " at byte " + std::to_string(at) + " is damaged (its CRC is wrong)";
    at += 12 + std::size_t(length);
    if (type == "IEND") return {};
  }
  return "truncated: no IEND chunk (the file ends at byte " + std::to_string(b.size()) + ")";
}

// A JPEG file ends with the EOI marker (FF D9); a few bytes of padding
// after it are allowed. libjpeg would say "Premature end of JPEG file".
std::string jpegProblem(const std::vector<unsigned char>& b) {
  std::size_t end = b.size();
  while (end > 2 && b.size() - end < 64 &&
         (b[end - 1] == 0x00 || b[end - 1] == '\n' || b[end - 1] == '\r' || b[end - 1] == ' '))
    --end;
  if (end < 4 || b[end - 2] != 0xFF || b[end - 1] != 0xD9)
    return "truncated: no end-of-image marker (FF D9) at the end";
  return {};
}

// The image at `path`, or an empty one with `why` set. Reads the file
// itself and decodes it with cv::imdecode after the checks above, so that
// no codec writes to stderr.
cv::Mat decodeFile(const std::string& path, int flags, std::string& why) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    why = "is a folder, not an image";
    return {};
  }
  if (!fs::is_regular_file(path, ec)) {
    why = "no such file";
    return {};
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes;
  if (in) {
    const auto size = fs::file_size(path, ec);
    bytes.resize(ec ? 0 : static_cast<std::size_t>(size));
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  if (!in) {
    why = std::string("cannot read: ") + std::strerror(errno);
    return {};
  }
  if (bytes.empty()) {
    why = "the file is empty (0 bytes)";
    return {};
  }
  std::string problem;
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPngSignature, 8) == 0) {
    problem = pngProblem(bytes);
    if (!problem.empty()) problem = "not a complete PNG image: " + problem;
  } else if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) {
    problem = jpegProblem(bytes);
    if (!problem.empty()) problem = "not a complete JPEG image: " + problem;
  }
  if (!problem.empty()) {
    why = problem;
    return {};
  }
  cv::Mat m;
  try {
    m = modules::codecs().decode(cv::Mat(bytes), flags);
  } catch (const cv::Exception& e) {
    why = "not an image OpenCV can read (" + e.err + ")";
    return {};
  }
  if (m.empty()) why = "not an image OpenCV can read";
  return m;
}

}  // namespace

cv::Mat readImage(const std::string& path) {
  std::string why;
  cv::Mat m = decodeFile(path, cv::IMREAD_UNCHANGED, why);
  if (m.empty()) throw Error(path + ": " + why);
  return m;
}

cv::Mat tryReadImage(const std::string& path, int flags) {
  std::string why;
  return decodeFile(path, flags, why);
}

void writeVideo(const std::vector<std::string>& frames, const std::string& path, double fps) {
  if (frames.empty()) throw Error(path + ": no frames for the video");
  const cv::Mat first = tryReadImage(frames.front(), cv::IMREAD_COLOR);
  if (first.empty()) throw Error(frames.front() + ": cannot read this frame for the video");
  const std::string ext = io::lowerExtension(path);
  const fs::path tmp = temporaryBeside(path, ext);
  std::unique_ptr<modules::VideoEncoder> video =
      modules::codecs().openVideo(tmp.string(), ext == ".avi", fps, first.size());
  if (!video) {
    throw Error(
        path + ": OpenCV's VideoWriter could not open an encoder for " + ext +
        " (this OpenCV build may lack FFmpeg; use --contact-sheet or encode the PNGs yourself)");
  }
  std::error_code ec;
  for (const std::string& f : frames) {
    const cv::Mat img = tryReadImage(f, cv::IMREAD_COLOR);
    if (img.empty() || img.size() != first.size()) {
      video->release();
      fs::remove(tmp, ec);
      throw Error(f + ": cannot add this frame to the video");
    }
    video->write(img);
  }
  video->release();
  fs::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    throw Error(path + ": cannot move the finished video into place: " + why);
  }
}

namespace modules {

const CodecsModule& codecs() {
  return sys::module<CodecsModule>("codecs", kCodecsModuleEntry,
                                   "OpenCV codecs (images read or written, videos)");
}

}  // namespace modules

}  // namespace pbpr
