// An open E57 file (e57_file.h): the paged layer, the XML section's facts,
// and each scan's records on request.
#include "io/formats/e57/e57_file.h"

#include <pbpr/error.h>

#include "io/formats/e57/e57_pages.h"
#include "io/formats/e57/e57_sections.h"

namespace pbpr::io::e57 {

int Field::bits() const {
  if (type == FieldType::Float) return doublePrecision ? 64 : 32;
  const std::uint64_t range =
      static_cast<std::uint64_t>(maximum) - static_cast<std::uint64_t>(minimum);
  int bits = 0;
  for (std::uint64_t r = range; r != 0; r >>= 1) ++bits;
  return bits;
}

const Field* Scan::field(const std::string& fieldName) const {
  const int k = fieldIndex(fieldName);
  return k < 0 ? nullptr : &prototype[static_cast<std::size_t>(k)];
}

int Scan::fieldIndex(const std::string& fieldName) const {
  for (std::size_t k = 0; k < prototype.size(); ++k)
    if (prototype[k].name == fieldName) return static_cast<int>(k);
  return -1;
}

struct File::Impl {
  explicit Impl(const std::string& path) : pages(path) {
    const Header& h = pages.header();
    const std::uint64_t begin = logicalOffset(path, h.xmlPhysicalOffset, "the XML section");
    if (begin > pages.logicalLength() || h.xmlLogicalLength > pages.logicalLength() - begin)
      throw Error(path + ": its header puts the XML section (" +
                  std::to_string(h.xmlLogicalLength) + " bytes at byte " +
                  std::to_string(h.xmlPhysicalOffset) + ") past the file's end");
    std::string text(static_cast<std::size_t>(h.xmlLogicalLength), '\0');
    pages.readLogicalRange(begin, text.data(), text.size(), "the XML section");
    facts = parseXmlSection(path, text);
  }

  PagedFile pages;
  XmlFacts facts;
};

File::File(const std::string& path) : impl_(std::make_unique<Impl>(path)) {}
File::~File() = default;

const std::string& File::path() const {
  return impl_->pages.path();
}
const Header& File::header() const {
  return impl_->pages.header();
}
const std::vector<Scan>& File::scans() const {
  return impl_->facts.scans;
}
const std::string& File::guid() const {
  return impl_->facts.guid;
}
const std::string& File::formatName() const {
  return impl_->facts.formatName;
}
const std::string& File::libraryVersion() const {
  return impl_->facts.libraryVersion;
}
const std::string& File::creationDateTime() const {
  return impl_->facts.creationDateTime;
}

void File::readLogical(std::uint64_t physicalOffset, void* out, std::size_t bytes) const {
  const std::uint64_t logical = logicalOffset(path(), physicalOffset, "the range asked for");
  impl_->pages.readLogicalRange(logical, out, bytes, "the range asked for");
}

void File::readRecords(std::size_t scanIndex,
                       const std::function<void(const RecordBlock&)>& onBlock) const {
  const std::vector<Scan>& all = scans();
  if (scanIndex >= all.size())
    throw Error(path() + ": no scan " + std::to_string(scanIndex) + " (the file has " +
                std::to_string(all.size()) + ")");
  decodeCompressedVector(impl_->pages, all[scanIndex], scanIndex, onBlock);
}

}  // namespace pbpr::io::e57
