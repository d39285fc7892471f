#pragma once
// Looking into an E57 file's bytes and breaking them on purpose: the pages'
// CRCs, the logical bytes (pages without their CRCs), the XML section, and
// the damaged files a reader must refuse, each made from a good file with
// one thing wrong (every other page's CRC still right, unless the damage
// is the CRC).

#include <cstdint>
#include <string>
#include <vector>

namespace pbpr::test {

/// The pages (0-based) whose stored CRC-32C does not match their bytes;
/// throws std::invalid_argument when the size is not a whole number of
/// 1024-byte pages.
std::vector<std::uint64_t> e57BadCrcPages(const std::string& file);

/// The file's logical bytes: each page's first 1020.
std::string e57Logical(const std::string& file);
/// Pages made from logical bytes, each sealed with its CRC (the last page
/// zero-filled).
std::string e57FromLogical(const std::string& logical);

/// The 48-byte header's numbers.
struct E57HeaderFacts {
  std::uint32_t major = 0, minor = 0;
  std::uint64_t physicalLength = 0, xmlPhysicalOffset = 0, xmlLogicalLength = 0, pageSize = 0;
};
E57HeaderFacts e57Header(const std::string& file);

/// The XML section's text.
std::string e57Xml(const std::string& file);
/// The file with its XML section replaced by `xml` (the header's offset and
/// length and the pages' CRCs made right).
std::string e57WithXml(const std::string& file, const std::string& xml);

/// The physical offsets of the data3D scans' compressed-vector sections
/// (their `fileOffset`), in XML order.
std::vector<std::uint64_t> e57SectionOffsets(const std::string& file);

/// One packet of a compressed-vector section, as the file lays it out.
struct E57Packet {
  int type = 0;                      ///< 0 index, 1 data, 2 empty
  std::uint64_t logical = 0;         ///< logical offset of its first byte
  std::size_t length = 0;            ///< its logical length
  std::vector<std::size_t> streams;  ///< data packets: each byte stream's length
};
/// The packets of the section at `sectionPhysical`, in file order, from its
/// data offset to its end. Throws std::runtime_error where the section is
/// not laid out as the writer lays it out.
std::vector<E57Packet> e57Packets(const std::string& file, std::uint64_t sectionPhysical);

/// One entry of an index packet: a data packet's first record and its
/// physical offset.
struct E57IndexEntry {
  std::uint64_t record = 0;
  std::uint64_t physical = 0;
};
/// The entries of the index packet at logical offset `logical`.
std::vector<E57IndexEntry> e57IndexEntries(const std::string& file, std::uint64_t logical);

enum class E57Damage {
  BadPageCrc,             ///< a byte of the first scan's data changed, its page's CRC not
  XmlUnparseable,         ///< the XML's closing </e57Root> tag cut short
  UnknownFieldType,       ///< the first prototype field's type "Float" is "Complex"
  RecordCountHuge,        ///< the first scan's recordCount 10^12, its section unchanged
  SectionIdWrong,         ///< the first section header's sectionId 7 (compressed vector: 1)
  SectionLengthPastEnd,   ///< the first section's logical length past the file's end
  DataOffsetPastSection,  ///< the first section's dataPhysicalOffset past the section's end
  PacketPastSectionEnd,   ///< the first section's last data packet longer than what is left
  UnknownPacketType,      ///< the first data packet's type 9
  StreamsPastPacket,      ///< the first data packet's first byte stream longer than the packet
};
inline constexpr E57Damage kAllE57Damages[] = {E57Damage::BadPageCrc,
                                               E57Damage::XmlUnparseable,
                                               E57Damage::UnknownFieldType,
                                               E57Damage::RecordCountHuge,
                                               E57Damage::SectionIdWrong,
                                               E57Damage::SectionLengthPastEnd,
                                               E57Damage::DataOffsetPastSection,
                                               E57Damage::PacketPastSectionEnd,
                                               E57Damage::UnknownPacketType,
                                               E57Damage::StreamsPastPacket};

const char* e57DamageName(E57Damage damage);

/// `file` (a good file with at least one scan whose first field is a Float)
/// with `damage` done to it.
std::string e57Damaged(const std::string& file, E57Damage damage);

}  // namespace pbpr::test
