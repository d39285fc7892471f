// pbpr_fuzz_seeds DIR: writes the seed corpus of every fuzz target into
// DIR/TARGET/ and its libFuzzer dictionary into DIR/TARGET.dict, all made
// here (seed_formats.cpp; the styles from the library's own built-ins and
// keys). Run by the build (the pbpr_fuzz_corpora target); `make fuzz`
// copies the seeds into its corpora, the fuzz_* ctest cases replay them.
#include <pbpr/style.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "copc_seeds.h"
#include "e57_seeds.h"
#include "laz_seeds.h"
#include "seed_formats.h"

namespace fs = std::filesystem;
using pbpr::fuzz::SeedFile;
using Json = nlohmann::json;

namespace {

void write(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// A dictionary line: "token" with quotes, backslashes and bytes outside
// printable ASCII as \xNN.
std::string dictEntry(const std::string& token) {
  std::string out = "\"";
  for (unsigned char c : token) {
    if (c == '"' || c == '\\' || c < 0x20 || c >= 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"\n";
}

void writeTarget(const fs::path& dir, const std::string& target, const std::vector<SeedFile>& seeds,
                 const std::set<std::string>& tokens) {
  const fs::path folder = dir / target;
  fs::remove_all(folder);
  fs::create_directories(folder);
  for (const SeedFile& s : seeds) write(folder / s.name, s.bytes);
  std::string dict = "# libFuzzer dictionary of the " + target + " target (pbpr_fuzz_seeds)\n";
  for (const std::string& t : tokens) dict += dictEntry(t);
  write(dir / (target + ".dict"), dict);
}

// Tokens of each format for libFuzzer's -dict (keywords, type names,
// property names): `target` is ply, pcd, xyz, las, ptx, obj or conf.
std::vector<std::string> formatTokens(const std::string& target) {
  if (target == "ply") {
    return {"ply",
            "format",
            "ascii",
            "binary_little_endian",
            "binary_big_endian",
            "1.0",
            "element",
            "vertex",
            "face",
            "range_grid",
            "property",
            "list",
            "comment",
            "obj_info",
            "num_cols",
            "num_rows",
            "end_header",
            "char",
            "uchar",
            "short",
            "ushort",
            "int",
            "uint",
            "float",
            "double",
            "int8",
            "uint8",
            "int16",
            "uint16",
            "int32",
            "uint32",
            "float32",
            "float64",
            "x",
            "y",
            "z",
            "nx",
            "ny",
            "nz",
            "red",
            "green",
            "blue",
            "alpha",
            "intensity",
            "vertex_indices",
            "nan",
            "inf",
            "\r\n"};
  }
  if (target == "pcd") {
    return {"# .PCD v0.7", "VERSION",    "FIELDS",    "COLUMNS",  "SIZE",
            "TYPE",        "COUNT",      "WIDTH",     "HEIGHT",   "VIEWPOINT",
            "POINTS",      "DATA",       "ascii",     "binary",   "binary_compressed",
            "rgb",         "rgba",       "intensity", "normal_x", "normal_y",
            "normal_z",    "label",      "F",         "I",        "U",
            "nan",         "4294967295", "\r\n"};
  }
  if (target == "xyz")
    return {"nan", "inf", "-inf", "1e308", "1e-320", "0x1p3", "255", "#", "\r\n"};
  if (target == "ptx") return {"0 0 0 0", "1 0 0 0", "0 0 0 1", "nan", "inf", "1e308", "\r\n"};
  if (target == "obj") {
    return {"v ", "vn ",     "vt ",     "vp ", "f ", "o ",  "g ",  "s ",
            "l ", "mtllib ", "usemtl ", "#",   "//", "nan", "\r\n"};
  }
  if (target == "conf") {
    return {"bmesh", "camera", "mesh",       "a.xyz", "b.ply", "c.pcd", "d.ptx",
            "e.las", "f.obj",  "input.conf", "nan",   "1e308", "\r\n"};
  }
  if (target == "las") return {"LASF", "LASF_Projection", "LASF_Spec", "ZNLAS", "\xff\xff\xff\xff"};
  if (target == "laz") return pbpr::fuzz::lazTokens();
  return {};
}

// key=value lines for every leaf of a style's JSON ("painterly.post.saturation=1.3").
void flatten(const Json& j, const std::string& prefix, std::vector<std::string>& lines,
             std::set<std::string>& tokens) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    tokens.insert(key);
    tokens.insert("\"" + it.key() + "\"");
    if (it->is_object()) {
      flatten(*it, key, lines, tokens);
      continue;
    }
    if (it->is_string()) tokens.insert(it->get<std::string>());
    lines.push_back(key + "=" + (it->is_string() ? it->get<std::string>() : it->dump()));
  }
}

void writeStyles(const fs::path& dir) {
  std::vector<SeedFile> styleSeeds = {
      {"empty.json", "{}"},
      {"few_keys.json",
       R"({"name": "few", "painterly": {"stroke_size": 20, "post": {"saturation": 1.3}}})"},
      {"camera.json",
       R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_degrees": 40}})"}};
  std::set<std::string> tokens = {"{",    "}",     "[",    "]",     ":",  ",",
                                  "true", "false", "null", "1e308", "-0", "\"\\u0000\""};
  std::vector<std::string> lines;
  std::set<std::string> setTokens = {"=", ",", "[", "]", "true", "false", "1e308", "nan"};
  const std::string defaults = pbpr::toJson(pbpr::Style{});
  styleSeeds.push_back({"default_written.json", defaults});
  flatten(Json::parse(defaults), "", lines, setTokens);
  for (const std::string& name : pbpr::builtinStyleNames()) {
    const std::string text = pbpr::toJson(pbpr::loadStyle(name));
    styleSeeds.push_back({"builtin_" + name + ".json", text});
    flatten(Json::parse(text), "", lines, setTokens);
  }
  tokens.insert(setTokens.begin(), setTokens.end());
  writeTarget(dir, "style", styleSeeds, tokens);

  // --set: the default style's keys in groups of 8 lines, and a few by hand.
  std::vector<SeedFile> setSeeds = {
      {"flags.txt", "painterly.stroke_size=20\neibpr.normals=average\n"},
      {"vectors.txt", "eibpr.background=1,1,1\ncamera.eye=0,0,3\ncamera.target=[0,0,0]\n"},
      {"group.txt", "painterly.post={\"saturation\": 1.3}\n"}};
  std::set<std::string> unique(lines.begin(), lines.end());
  std::string group;
  int inGroup = 0, groups = 0;
  for (const std::string& line : unique) {
    group += line + "\n";
    if (++inGroup == 8) {
      setSeeds.push_back({"keys_" + std::to_string(groups++) + ".txt", group});
      group.clear();
      inGroup = 0;
    }
  }
  if (!group.empty()) setSeeds.push_back({"keys_" + std::to_string(groups) + ".txt", group});
  writeTarget(dir, "set", setSeeds, setTokens);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: pbpr_fuzz_seeds DIR\n");
    return 2;
  }
  try {
    const fs::path dir(argv[1]);
    fs::create_directories(dir);
    auto tokens = [](const std::string& target) {
      const std::vector<std::string> t = formatTokens(target);
      return std::set<std::string>(t.begin(), t.end());
    };
    writeTarget(dir, "ply", pbpr::fuzz::plySeeds(), tokens("ply"));
    writeTarget(dir, "pcd", pbpr::fuzz::pcdSeeds(), tokens("pcd"));
    writeTarget(dir, "xyz", pbpr::fuzz::xyzSeeds(), tokens("xyz"));
    writeTarget(dir, "las", pbpr::fuzz::lasSeeds(), tokens("las"));
    writeTarget(dir, "laz", pbpr::fuzz::lazSeeds(), tokens("laz"));
    writeTarget(dir, "copc", pbpr::fuzz::copcSeeds(), {"copc", "laszip encoded", "LASF"});
    const std::vector<std::string> e57 = pbpr::fuzz::e57Tokens();
    writeTarget(dir, "e57", pbpr::fuzz::e57Seeds(), {e57.begin(), e57.end()});
    writeTarget(dir, "ptx", pbpr::fuzz::ptxSeeds(), tokens("ptx"));
    writeTarget(dir, "obj", pbpr::fuzz::objSeeds(), tokens("obj"));
    writeTarget(dir, "conf", pbpr::fuzz::confSeeds(), tokens("conf"));
    writeStyles(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pbpr_fuzz_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
