#include "e57_writer.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "e57_sections.h"

namespace pbpr::test {

using e57_detail::PagedWriter;
using e57_detail::RecordSource;
using e57_detail::ScanSummary;

std::size_t E57Field::recordCount() const {
  const bool isFloat = kind == E57FieldKind::FloatDouble || kind == E57FieldKind::FloatSingle;
  return isFloat ? floats.size() : integers.size();
}

int E57Field::bits() const {
  switch (kind) {
    case E57FieldKind::FloatDouble: return 64;
    case E57FieldKind::FloatSingle: return 32;
    case E57FieldKind::Integer:
    case E57FieldKind::ScaledInteger: break;
  }
  if (maximum < minimum) throw std::invalid_argument("e57_writer: " + name + ": maximum < minimum");
  // The values maximum - minimum + 1 need; the difference taken unsigned,
  // exact for any two int64.
  const std::uint64_t span =
      static_cast<std::uint64_t>(maximum) - static_cast<std::uint64_t>(minimum);
  int n = 0;
  while (n < 64 && (span >> n) != 0) ++n;
  return n;
}

double E57Field::value(std::size_t i) const {
  switch (kind) {
    case E57FieldKind::FloatDouble: return floats.at(i);
    case E57FieldKind::FloatSingle: return static_cast<float>(floats.at(i));
    case E57FieldKind::Integer: return static_cast<double>(integers.at(i));
    case E57FieldKind::ScaledInteger: return static_cast<double>(integers.at(i)) * scale + offset;
  }
  return 0.0;
}

E57Field e57Double(const std::string& name, std::vector<double> values) {
  E57Field f;
  f.name = name;
  f.kind = E57FieldKind::FloatDouble;
  f.floats = std::move(values);
  return f;
}

E57Field e57Single(const std::string& name, std::vector<double> values) {
  E57Field f = e57Double(name, std::move(values));
  f.kind = E57FieldKind::FloatSingle;
  return f;
}

E57Field e57Integer(const std::string& name, std::vector<std::int64_t> values, std::int64_t minimum,
                    std::int64_t maximum) {
  E57Field f;
  f.name = name;
  f.kind = E57FieldKind::Integer;
  f.minimum = minimum;
  f.maximum = maximum;
  f.integers = std::move(values);
  return f;
}

E57Field e57Scaled(const std::string& name, const std::vector<double>& values, double scale,
                   double offset, std::int64_t minimum, std::int64_t maximum) {
  E57Field f = e57Integer(name, {}, minimum, maximum);
  f.kind = E57FieldKind::ScaledInteger;
  f.scale = scale;
  f.offset = offset;
  f.integers.reserve(values.size());
  for (const double v : values) {
    const auto raw = static_cast<std::int64_t>(std::llround((v - offset) / scale));
    if (raw < minimum || raw > maximum) {
      throw std::invalid_argument("e57_writer: " + name + " value " + std::to_string(v) +
                                  " outside its raw range");
    }
    f.integers.push_back(raw);
  }
  return f;
}

std::vector<E57Field> e57CartesianFields(const std::vector<glm::dvec3>& points) {
  std::vector<double> x, y, z;
  for (const glm::dvec3& p : points) {
    x.push_back(p.x);
    y.push_back(p.y);
    z.push_back(p.z);
  }
  return {e57Double("cartesianX", std::move(x)), e57Double("cartesianY", std::move(y)),
          e57Double("cartesianZ", std::move(z))};
}

std::size_t E57Scan::recordCount() const {
  if (fields.empty()) throw std::invalid_argument("e57_writer: a scan with no fields");
  const std::size_t n = fields.front().recordCount();
  for (const E57Field& f : fields) {
    if (f.recordCount() != n) {
      throw std::invalid_argument("e57_writer: field " + f.name + " has " +
                                  std::to_string(f.recordCount()) + " values, " +
                                  fields.front().name + " " + std::to_string(n));
    }
  }
  return n;
}

namespace {

// The records of a spec's scan, from its fields' vectors.
class FieldSource : public RecordSource {
 public:
  explicit FieldSource(const E57Scan& scan) : scan_(scan) {}
  void load(std::uint64_t first, std::size_t) override { first_ = static_cast<std::size_t>(first); }
  double floatAt(std::size_t field, std::size_t i) const override {
    return scan_.fields[field].floats[first_ + i];
  }
  std::int64_t rawAt(std::size_t field, std::size_t i) const override {
    return scan_.fields[field].integers[first_ + i];
  }

 private:
  const E57Scan& scan_;
  std::size_t first_ = 0;
};

// Records made on demand, a packet's worth at a time.
class FilledSource : public RecordSource {
 public:
  FilledSource(const E57Scan& layout, const E57RecordFill& fill)
      : fields_(layout.fields), fill_(fill) {}
  void load(std::uint64_t first, std::size_t count) override {
    fill_(first, count, fields_);
    for (const E57Field& f : fields_) {
      if (f.recordCount() != count) {
        throw std::invalid_argument("e57_writer: the fill gave " + f.name + " " +
                                    std::to_string(f.recordCount()) + " values for " +
                                    std::to_string(count) + " records");
      }
    }
  }
  double floatAt(std::size_t field, std::size_t i) const override {
    return fields_[field].floats[i];
  }
  std::int64_t rawAt(std::size_t field, std::size_t i) const override {
    return fields_[field].integers[i];
  }

 private:
  std::vector<E57Field> fields_;
  const E57RecordFill& fill_;
};

struct SectionJob {
  const E57Scan* layout;
  std::uint64_t recordCount;
  RecordSource* source;
};

// The whole file: header (patched at the end), the scans' sections, the XML.
std::uint64_t writeFile(std::iostream& io, const E57Spec& spec,
                        const std::vector<SectionJob>& jobs) {
  PagedWriter out(io);
  out.zeros(48);
  std::vector<const E57Scan*> layouts;
  std::vector<ScanSummary> summaries;
  for (const SectionJob& job : jobs) {
    summaries.push_back(e57_detail::writeSection(out, *job.layout, job.recordCount, *job.source));
    layouts.push_back(job.layout);
  }
  out.alignTo(8);
  const std::uint64_t xmlLogical = out.logicalPosition();
  const std::string xml = e57_detail::xmlDocument(spec, layouts, summaries);
  out.write(xml);
  const std::uint64_t pages =
      (out.logicalPosition() + e57_detail::kPagePayload - 1) / e57_detail::kPagePayload;
  std::string header = "ASTM-E57";
  e57_detail::putLe<std::uint32_t>(header, 1);  // major version
  e57_detail::putLe<std::uint32_t>(header, 0);  // minor version
  e57_detail::putLe<std::uint64_t>(header, pages * e57_detail::kPageSize);
  e57_detail::putLe<std::uint64_t>(header, e57_detail::physicalOffset(xmlLogical));
  e57_detail::putLe<std::uint64_t>(header, xml.size());
  e57_detail::putLe<std::uint64_t>(header, e57_detail::kPageSize);
  out.patch(0, header.data(), header.size());
  return out.finish();
}

std::uint64_t writeSpec(std::iostream& io, const E57Spec& spec) {
  std::vector<std::unique_ptr<FieldSource>> sources;
  std::vector<SectionJob> jobs;
  for (const E57Scan& scan : spec.scans) {
    sources.push_back(std::make_unique<FieldSource>(scan));
    jobs.push_back({&scan, scan.recordCount(), sources.back().get()});
  }
  return writeFile(io, spec, jobs);
}

// Writes a file through `write(io)`; a file it could not finish is removed.
std::uint64_t writeToFile(const std::string& path,
                          const std::function<std::uint64_t(std::iostream&)>& write) {
  std::fstream io(path, std::ios::in | std::ios::out | std::ios::binary | std::ios::trunc);
  if (!io) throw std::runtime_error("e57_writer: cannot open " + path + " for writing");
  try {
    return write(io);
  } catch (...) {
    io.close();
    std::error_code ec;
    std::filesystem::remove(path, ec);
    throw;
  }
}

}  // namespace

std::string e57Bytes(const E57Spec& spec) {
  std::stringstream io(std::ios::in | std::ios::out | std::ios::binary);
  writeSpec(io, spec);
  return io.str();
}

std::uint64_t writeE57(const std::string& path, const E57Spec& spec) {
  return writeToFile(path, [&](std::iostream& io) { return writeSpec(io, spec); });
}

std::uint64_t writeE57Streamed(const std::string& path, const E57Scan& layout, std::uint64_t count,
                               const E57RecordFill& fill) {
  E57Spec spec;
  FilledSource source(layout, fill);
  return writeToFile(path, [&](std::iostream& io) {
    return writeFile(io, spec, {{&layout, count, &source}});
  });
}

std::uint64_t writeE57Cartesian(const std::string& path, std::uint64_t count,
                                const std::function<glm::dvec3(std::uint64_t)>& point) {
  E57Scan layout;
  layout.name = "generated";
  layout.fields = e57CartesianFields({});
  return writeE57Streamed(path, layout, count,
                          [&](std::uint64_t first, std::size_t n, std::vector<E57Field>& fields) {
                            for (E57Field& f : fields) f.floats.resize(n);
                            for (std::size_t i = 0; i < n; ++i) {
                              const glm::dvec3 p = point(first + i);
                              fields[0].floats[i] = p.x;
                              fields[1].floats[i] = p.y;
                              fields[2].floats[i] = p.z;
                            }
                          });
}

}  // namespace pbpr::test
