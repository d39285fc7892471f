#include "e57_damage.h"

#include <cstring>
#include <stdexcept>

#include "e57_paged.h"
#include "e57_writer.h"

namespace pbpr::test {

using e57_detail::kPagePayload;
using e57_detail::kPageSize;
using e57_detail::logicalOffset;
using e57_detail::physicalOffset;

namespace {

template <typename T>
T getLe(const std::string& bytes, std::uint64_t at) {
  if (at + sizeof(T) > bytes.size()) throw std::runtime_error("e57 bytes: read past the end");
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

template <typename T>
void setLe(std::string& bytes, std::uint64_t at, T v) {
  if (at + sizeof(T) > bytes.size()) throw std::runtime_error("e57 bytes: write past the end");
  std::memcpy(&bytes[at], &v, sizeof v);
}

// Replaces the first `from` at or after `start` in `text`.
std::string replaceFirst(const std::string& text, const std::string& from, const std::string& to,
                         std::size_t start = 0) {
  const std::size_t at = text.find(from, start);
  if (at == std::string::npos) throw std::runtime_error("e57 damage: no '" + from + "' in the XML");
  return text.substr(0, at) + to + text.substr(at + from.size());
}

struct SectionFacts {
  std::uint64_t logical;  // of the section header
  std::uint64_t length;
  std::uint64_t dataPhysical;
  std::uint64_t indexPhysical;
};

SectionFacts firstSection(const std::string& file, const std::string& logical) {
  const std::vector<std::uint64_t> offsets = e57SectionOffsets(file);
  if (offsets.empty()) throw std::runtime_error("e57 damage: the file has no scan");
  const std::uint64_t at = logicalOffset(offsets.front());
  return {at, getLe<std::uint64_t>(logical, at + 8), getLe<std::uint64_t>(logical, at + 16),
          getLe<std::uint64_t>(logical, at + 24)};
}

std::string damageXml(const std::string& file, E57Damage damage) {
  const std::string xml = e57Xml(file);
  switch (damage) {
    case E57Damage::XmlUnparseable:
      return e57WithXml(file, replaceFirst(xml, "</e57Root>", "</e57Ro"));
    case E57Damage::UnknownFieldType: {
      const std::size_t prototype = xml.find("<prototype ");
      const std::size_t type = xml.find(" type=\"", xml.find('<', prototype + 1));
      const std::size_t end = xml.find('"', type + 7);
      if (prototype == std::string::npos || type == std::string::npos || end == std::string::npos) {
        throw std::runtime_error("e57 damage: no prototype field in the XML");
      }
      return e57WithXml(file, xml.substr(0, type + 7) + "Complex" + xml.substr(end));
    }
    case E57Damage::RecordCountHuge: {
      const std::size_t at = xml.find("recordCount=\"");
      const std::size_t end = xml.find('"', at + 13);
      if (at == std::string::npos || end == std::string::npos) {
        throw std::runtime_error("e57 damage: no recordCount in the XML");
      }
      return e57WithXml(file, xml.substr(0, at + 13) + "1000000000000" + xml.substr(end));
    }
    default: break;
  }
  throw std::logic_error("e57 damage: not an XML damage");
}

// A data packet's damages and the section header's: the logical bytes
// changed, every page sealed again.
std::string damageSection(const std::string& file, E57Damage damage) {
  std::string logical = e57Logical(file);
  const SectionFacts s = firstSection(file, logical);
  const std::vector<E57Packet> packets = e57Packets(file, physicalOffset(s.logical));
  const E57Packet& first = packets.front();
  switch (damage) {
    case E57Damage::SectionIdWrong: logical[s.logical] = 7; break;
    case E57Damage::SectionLengthPastEnd:
      setLe<std::uint64_t>(logical, s.logical + 8, 2 * file.size());
      break;
    case E57Damage::DataOffsetPastSection:
      setLe<std::uint64_t>(logical, s.logical + 16, physicalOffset(s.logical + s.length + 64));
      break;
    case E57Damage::PacketPastSectionEnd: {
      const E57Packet* last = nullptr;
      for (const E57Packet& p : packets) {
        if (p.type == 1) last = &p;
      }
      // The section now ends halfway through its last data packet.
      const std::uint64_t end = (last->logical + last->length / 2) / 4 * 4;
      setLe<std::uint64_t>(logical, s.logical + 8, end - s.logical);
      setLe<std::uint64_t>(logical, s.logical + 24, 0);  // its index packet left outside
      break;
    }
    case E57Damage::UnknownPacketType: logical[first.logical] = 9; break;
    case E57Damage::StreamsPastPacket:
      setLe<std::uint16_t>(logical, first.logical + 6, 0xffff);
      break;
    default: throw std::logic_error("e57 damage: not a section damage");
  }
  return e57FromLogical(logical);
}

}  // namespace

std::vector<std::uint64_t> e57BadCrcPages(const std::string& file) {
  if (file.empty() || file.size() % kPageSize != 0) {
    throw std::invalid_argument("e57 bytes: " + std::to_string(file.size()) +
                                " bytes is not a whole number of 1024-byte pages");
  }
  std::vector<std::uint64_t> bad;
  for (std::uint64_t page = 0; page < file.size() / kPageSize; ++page) {
    const char* p = file.data() + page * kPageSize;
    const std::uint32_t crc = e57Crc32c(p, kPagePayload);
    std::uint32_t stored = 0;
    for (int i = 0; i < 4; ++i)
      stored = (stored << 8) | static_cast<unsigned char>(p[kPagePayload + i]);
    if (crc != stored) bad.push_back(page);
  }
  return bad;
}

std::string e57Logical(const std::string& file) {
  std::string logical;
  logical.reserve(file.size() / kPageSize * kPagePayload);
  for (std::uint64_t at = 0; at < file.size(); at += kPageSize) {
    logical.append(file, at, std::min<std::uint64_t>(kPagePayload, file.size() - at));
  }
  return logical;
}

std::string e57FromLogical(const std::string& logical) {
  const std::uint64_t pages = (logical.size() + kPagePayload - 1) / kPagePayload;
  std::string file(pages * kPageSize, '\0');
  for (std::uint64_t page = 0; page < pages; ++page) {
    const std::uint64_t at = page * kPagePayload;
    std::memcpy(&file[page * kPageSize], logical.data() + at,
                std::min<std::uint64_t>(kPagePayload, logical.size() - at));
    e57_detail::sealPage(&file[page * kPageSize]);
  }
  return file;
}

E57HeaderFacts e57Header(const std::string& file) {
  if (file.size() < 48 || file.compare(0, 8, "ASTM-E57") != 0) {
    throw std::runtime_error("e57 bytes: no ASTM-E57 header");
  }
  E57HeaderFacts h;
  h.major = getLe<std::uint32_t>(file, 8);
  h.minor = getLe<std::uint32_t>(file, 12);
  h.physicalLength = getLe<std::uint64_t>(file, 16);
  h.xmlPhysicalOffset = getLe<std::uint64_t>(file, 24);
  h.xmlLogicalLength = getLe<std::uint64_t>(file, 32);
  h.pageSize = getLe<std::uint64_t>(file, 40);
  return h;
}

std::string e57Xml(const std::string& file) {
  const E57HeaderFacts h = e57Header(file);
  const std::string logical = e57Logical(file);
  const std::uint64_t at = logicalOffset(h.xmlPhysicalOffset);
  if (at + h.xmlLogicalLength > logical.size())
    throw std::runtime_error("e57 bytes: XML past the end");
  return logical.substr(at, h.xmlLogicalLength);
}

std::string e57WithXml(const std::string& file, const std::string& xml) {
  const E57HeaderFacts h = e57Header(file);
  std::string logical = e57Logical(file);
  logical.resize(logicalOffset(h.xmlPhysicalOffset));
  logical += xml;
  const std::uint64_t pages = (logical.size() + kPagePayload - 1) / kPagePayload;
  setLe<std::uint64_t>(logical, 16, pages * kPageSize);
  setLe<std::uint64_t>(logical, 32, xml.size());
  return e57FromLogical(logical);
}

std::vector<std::uint64_t> e57SectionOffsets(const std::string& file) {
  const std::string xml = e57Xml(file);
  std::vector<std::uint64_t> offsets;
  const std::string key = "fileOffset=\"";
  for (std::size_t at = xml.find(key); at != std::string::npos; at = xml.find(key, at + 1)) {
    offsets.push_back(std::stoull(xml.substr(at + key.size())));
  }
  return offsets;
}

std::vector<E57Packet> e57Packets(const std::string& file, std::uint64_t sectionPhysical) {
  const std::string logical = e57Logical(file);
  const std::uint64_t start = logicalOffset(sectionPhysical);
  if (getLe<std::uint8_t>(logical, start) != 1)
    throw std::runtime_error("e57 bytes: sectionId is not 1");
  const std::uint64_t end = start + getLe<std::uint64_t>(logical, start + 8);
  if (end > logical.size()) throw std::runtime_error("e57 bytes: section past the end");
  std::vector<E57Packet> packets;
  for (std::uint64_t at = logicalOffset(getLe<std::uint64_t>(logical, start + 16)); at < end;) {
    E57Packet p;
    p.type = getLe<std::uint8_t>(logical, at);
    p.logical = at;
    p.length = getLe<std::uint16_t>(logical, at + 2) + std::size_t{1};
    if (p.type == 1) {
      const std::uint16_t count = getLe<std::uint16_t>(logical, at + 4);
      for (std::uint16_t k = 0; k < count; ++k)
        p.streams.push_back(getLe<std::uint16_t>(logical, at + 6 + 2 * k));
    }
    if (at + p.length > end) throw std::runtime_error("e57 bytes: a packet past its section's end");
    packets.push_back(p);
    at += p.length;
  }
  return packets;
}

std::vector<E57IndexEntry> e57IndexEntries(const std::string& file, std::uint64_t logical) {
  const std::string bytes = e57Logical(file);
  if (getLe<std::uint8_t>(bytes, logical) != 0)
    throw std::runtime_error("e57 bytes: not an index packet");
  const std::uint16_t count = getLe<std::uint16_t>(bytes, logical + 4);
  std::vector<E57IndexEntry> entries;
  for (std::uint16_t k = 0; k < count; ++k) {
    const std::uint64_t at = logical + 16 + 16 * std::uint64_t{k};
    entries.push_back({getLe<std::uint64_t>(bytes, at), getLe<std::uint64_t>(bytes, at + 8)});
  }
  return entries;
}

const char* e57DamageName(E57Damage damage) {
  switch (damage) {
    case E57Damage::BadPageCrc: return "bad page CRC";
    case E57Damage::XmlUnparseable: return "XML that does not parse";
    case E57Damage::UnknownFieldType: return "prototype field of an unknown type";
    case E57Damage::RecordCountHuge: return "recordCount of 10^12";
    case E57Damage::SectionIdWrong: return "section id not 1";
    case E57Damage::SectionLengthPastEnd: return "section length past the file's end";
    case E57Damage::DataOffsetPastSection: return "data offset past the section";
    case E57Damage::PacketPastSectionEnd: return "packet past its section's end";
    case E57Damage::UnknownPacketType: return "packet of an unknown type";
    case E57Damage::StreamsPastPacket: return "byte stream longer than its packet";
  }
  return "?";
}

std::string e57Damaged(const std::string& file, E57Damage damage) {
  switch (damage) {
    case E57Damage::BadPageCrc: {
      std::string bad = file;
      const std::string logical = e57Logical(file);
      const SectionFacts s = firstSection(file, logical);
      bad[physicalOffset(logicalOffset(s.dataPhysical) + 20)] ^= 0x5a;
      return bad;
    }
    case E57Damage::XmlUnparseable:
    case E57Damage::UnknownFieldType:
    case E57Damage::RecordCountHuge: return damageXml(file, damage);
    default: return damageSection(file, damage);
  }
}

}  // namespace pbpr::test
