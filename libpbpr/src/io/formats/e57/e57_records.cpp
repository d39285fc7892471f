// A scan's compressed-vector section decoded into record blocks
// (e57_sections.h). The section: a 32-byte header (section id 1, its
// logical length, the physical offsets of its first data packet and of
// its index packet), then packets of at most 64 KiB (their length minus
// one in bytes 2-3): data packets (type 1: one byte stream per prototype
// field, their lengths in the packet's header), index packets (type 0)
// and empty ones (type 2), which are skipped. A field's byte stream runs
// on across the data packets: doubles or floats as little-endian IEEE
// values, integers as (value - minimum) in bits() bits each, least
// significant bit first. The packets are decoded straight from a window
// of CRC-checked pages, one tight loop per field and packet.
#include <pbpr/error.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include "io/formats/e57/e57_sections.h"

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the E57 decoder copies little-endian IEEE values as they are: a little-endian host only"
#endif

namespace pbpr::io::e57 {
namespace {

__extension__ typedef unsigned __int128 Wide;

constexpr std::size_t kWindowPages = 1088;  // 1 MiB and a largest packet
constexpr std::size_t kBlockRecords = std::size_t{1} << 16;
// How many records a field's stream may run ahead of the slowest one: a
// writer interleaves its streams packet by packet, so even a 1-bit field
// is at most a packet's 524288 values ahead. The decoded values held for
// all the fields together are bounded too (256 MiB of doubles), so that a
// file of many fields whose streams do not keep pace cannot take the
// memory.
constexpr std::size_t kMaxAhead = std::size_t{1} << 21;
constexpr std::size_t kMaxHeld = std::size_t{1} << 25;
constexpr std::size_t kSectionHeaderBytes = 32;

std::uint64_t readU64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::size_t readU16(const std::uint8_t* p) {
  return std::size_t{p[0]} | (std::size_t{p[1]} << 8);
}

// The logical bytes of a section through a window of whole pages, read
// (and CRC-checked) as the offsets asked for move forward.
class SectionWindow {
 public:
  SectionWindow(const PagedFile& file, std::uint64_t logicalBegin, std::uint64_t logicalEnd)
      : file_(file),
        nextPage_(logicalBegin / kPagePayload),
        endPage_((logicalEnd + kPagePayload - 1) / kPagePayload),
        capacityPages_(std::min<std::uint64_t>(kWindowPages, endPage_ - nextPage_)),
        buffer_(new std::uint8_t[capacityPages_ * kPageBytes]),
        bufferLogical_(nextPage_ * kPagePayload) {}

  /// `bytes` (at most 64 KiB) at logical offset `logical`, which never
  /// goes back before an earlier call's.
  const std::uint8_t* at(std::uint64_t logical, std::size_t bytes) {
    if (logical >= bufferLogical_ && logical + bytes <= bufferLogical_ + filled_)
      return buffer_.get() + (logical - bufferLogical_);
    const std::size_t drop =
        static_cast<std::size_t>(std::min<std::uint64_t>(logical - bufferLogical_, filled_));
    std::memmove(buffer_.get(), buffer_.get() + drop, filled_ - drop);
    filled_ -= drop;
    bufferLogical_ += drop;
    if (filled_ == 0 && logical > bufferLogical_) {  // skip the pages before `logical`
      nextPage_ = logical / kPagePayload;
      bufferLogical_ = nextPage_ * kPagePayload;
    }
    while (bufferLogical_ + filled_ < logical + bytes) {
      if (nextPage_ >= endPage_)
        throw Error(file_.path() + ": logical bytes " + std::to_string(logical) + ".." +
                    std::to_string(logical + bytes - 1) + " are past the section's last page");
      const std::uint64_t room = (capacityPages_ * kPageBytes - filled_) / kPageBytes;
      const std::uint64_t pages = std::min(room, endPage_ - nextPage_);
      file_.readPages(nextPage_, pages, buffer_.get() + filled_);
      filled_ += static_cast<std::size_t>(pages * kPagePayload);
      nextPage_ += pages;
    }
    return buffer_.get() + (logical - bufferLogical_);
  }

 private:
  const PagedFile& file_;
  std::uint64_t nextPage_;
  std::uint64_t endPage_;
  std::uint64_t capacityPages_;  // the section's pages, up to kWindowPages
  std::unique_ptr<std::uint8_t[]> buffer_;
  std::uint64_t bufferLogical_;  // the logical offset of buffer_[0]
  std::size_t filled_ = 0;
};

// Decoded values of one field not yet handed out.
class Values {
 public:
  std::size_t size() const { return size_; }
  const double* data() const { return data_.get(); }
  /// Room for `more` values after the held ones.
  double* extend(std::size_t more) {
    if (size_ + more > capacity_) {
      const std::size_t capacity = std::max(size_ + more, capacity_ * 2);
      std::unique_ptr<double[]> grown(new double[capacity]);
      if (size_ > 0) std::memcpy(grown.get(), data_.get(), size_ * sizeof(double));
      data_ = std::move(grown);
      capacity_ = capacity;
    }
    return data_.get() + size_;
  }
  void grow(std::size_t added) { size_ += added; }
  void fill(std::size_t count, double value) {
    double* out = extend(count > size_ ? count - size_ : 0);
    for (std::size_t i = size_; i < count; ++i) out[i - size_] = value;
    size_ = std::max(size_, count);
  }
  void consume(std::size_t count) {
    std::memmove(data_.get(), data_.get() + count, (size_ - count) * sizeof(double));
    size_ -= count;
  }

 private:
  std::unique_ptr<double[]> data_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

enum class Coding { Double, Single, Packed, Constant };

// One field's byte stream: how it is coded and what a packet leaves over.
struct FieldStream {
  Coding coding = Coding::Double;
  int bits = 0;
  std::uint64_t mask = 0;
  std::uint64_t minimum = 0;  // the raw range's minimum, two's complement
  double scale = 1.0;
  double offset = 0.0;
  Wide acc = 0;  // Packed: bits carried to the next packet
  int held = 0;
  std::uint8_t partial[8] = {};  // Float: a value's first bytes, the rest in the next packet
  int partialBytes = 0;
  Values pending;
  std::uint64_t produced = 0;  // values decoded over the scan
};

FieldStream streamOf(const Field& f) {
  FieldStream s;
  s.bits = f.bits();
  s.minimum = static_cast<std::uint64_t>(f.minimum);
  if (f.type == FieldType::ScaledInteger) {
    s.scale = f.scale;
    s.offset = f.offset;
  }
  if (f.type == FieldType::Float)
    s.coding = f.doublePrecision ? Coding::Double : Coding::Single;
  else
    s.coding = s.bits == 0 ? Coding::Constant : Coding::Packed;
  s.mask = s.bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << s.bits) - 1;
  return s;
}

// Bit-unpacks up to `limit` values from `n` bytes; returns how many. The
// bits of a value the packet's end cuts wait in the accumulator for the
// next packet; once `limit` values are out (the scan's last record) the
// rest is padding.
template <class Acc>
std::size_t unpack(FieldStream& s, const std::uint8_t* p, std::size_t n, double* out,
                   std::size_t limit) {
  Acc acc = static_cast<Acc>(s.acc);
  int held = s.held;
  const int bits = s.bits;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n && k < limit; ++i) {
    acc |= static_cast<Acc>(p[i]) << held;
    held += 8;
    while (held >= bits && k < limit) {
      const std::uint64_t raw = static_cast<std::uint64_t>(acc) & s.mask;
      acc >>= bits;
      held -= bits;
      out[k++] =
          static_cast<double>(static_cast<std::int64_t>(raw + s.minimum)) * s.scale + s.offset;
    }
  }
  s.acc = acc;
  s.held = held;
  return k;
}

// Copies up to `limit` little-endian IEEE values of `Bytes` bytes each.
template <class Real>
std::size_t copyFloats(FieldStream& s, const std::uint8_t* p, std::size_t n, double* out,
                       std::size_t limit) {
  constexpr int kBytes = sizeof(Real);
  std::size_t k = 0, i = 0;
  if (s.partialBytes > 0) {
    const std::size_t take = std::min<std::size_t>(kBytes - s.partialBytes, n);
    std::memcpy(s.partial + s.partialBytes, p, take);
    s.partialBytes += static_cast<int>(take);
    i = take;
    if (s.partialBytes < kBytes) return 0;
    Real v;
    std::memcpy(&v, s.partial, kBytes);
    out[k++] = static_cast<double>(v);
    s.partialBytes = 0;
  }
  const std::size_t whole = std::min((n - i) / kBytes, limit - k);
  if constexpr (kBytes == 8) {
    // memcpy wants valid pointers even for 0 bytes, and `out` is null
    // for a field that holds no values yet.
    if (whole > 0) std::memcpy(out + k, p + i, whole * kBytes);
  } else {
    for (std::size_t j = 0; j < whole; ++j) {
      Real v;
      std::memcpy(&v, p + i + j * kBytes, kBytes);
      out[k + j] = static_cast<double>(v);
    }
  }
  k += whole;
  i += whole * kBytes;
  if (k < limit && i < n) {
    s.partialBytes = static_cast<int>(n - i);
    std::memcpy(s.partial, p + i, n - i);
  }
  return k;
}

// Decodes one packet's byte stream of a field, at most `limit` values (the
// records the scan still needs): bytes past the last of those are padding.
void decodeStream(FieldStream& s, const std::uint8_t* p, std::size_t n, std::size_t limit) {
  if (n == 0 || limit == 0 || s.coding == Coding::Constant) return;
  // The values these bytes and those carried from the last packet hold.
  const std::size_t most = s.coding == Coding::Double ? (s.partialBytes + n) / 8
                           : s.coding == Coding::Single
                               ? (s.partialBytes + n) / 4
                               : (s.held + n * 8) / static_cast<std::size_t>(s.bits);
  double* out = s.pending.extend(std::min(most, limit));
  std::size_t got = 0;
  if (s.coding == Coding::Double)
    got = copyFloats<double>(s, p, n, out, limit);
  else if (s.coding == Coding::Single)
    got = copyFloats<float>(s, p, n, out, limit);
  else if (s.bits <= 56)
    got = unpack<std::uint64_t>(s, p, n, out, limit);
  else
    got = unpack<Wide>(s, p, n, out, limit);
  s.pending.grow(got);
  s.produced += got;
}

}  // namespace

namespace {

// The section's extent, checked against the file and the XML.
struct Section {
  std::uint64_t begin = 0;  // logical offsets
  std::uint64_t end = 0;
  std::uint64_t data = 0;
};

Section readSection(const PagedFile& file, const Scan& scan, const std::string& where) {
  const std::string at =
      "its compressed-vector section (at byte " + std::to_string(scan.fileOffset) + ")";
  Section s;
  s.begin = logicalOffset(where, scan.fileOffset, "the compressed-vector section");
  if (s.begin + kSectionHeaderBytes > file.logicalLength())
    throw Error(where + ": " + at + " is past the file's end");
  std::uint8_t h[kSectionHeaderBytes];
  file.readLogicalRange(s.begin, h, sizeof h, "the compressed-vector section header");
  if (h[0] != 1)
    throw Error(where + ": " + at + " has section id " + std::to_string(h[0]) +
                ", not 1 (a compressed vector): the section header is damaged");
  const std::uint64_t length = readU64(h + 8);
  if (length < kSectionHeaderBytes || length > file.logicalLength() - s.begin)
    throw Error(where + ": " + at + " claims " + std::to_string(length) +
                " logical bytes; the file holds " + std::to_string(file.logicalLength() - s.begin) +
                " from there: the section header is damaged");
  s.end = s.begin + length;
  const auto inside = [&](std::uint64_t physical, const char* what) {
    const std::uint64_t logical = logicalOffset(where, physical, what);
    if (logical < s.begin + kSectionHeaderBytes || logical >= s.end)
      throw Error(where + ": " + at + " puts " + what + " at byte " + std::to_string(physical) +
                  ", outside the section: the section header is damaged");
    return logical;
  };
  if (scan.recordCount > 0) s.data = inside(readU64(h + 16), "its first data packet");
  if (readU64(h + 24) != 0) inside(readU64(h + 24), "its index packet");
  return s;
}

// The bits a record takes in all the byte streams together.
std::uint64_t bitsPerRecord(const Scan& scan) {
  std::uint64_t bits = 0;
  for (const Field& f : scan.prototype) bits += static_cast<std::uint64_t>(f.bits());
  return bits;
}

// Refuses a record count the section cannot hold, before anything is read.
void checkRecordCount(const Scan& scan, const Section& section, const std::string& where) {
  if (scan.recordCount == 0) return;
  const std::uint64_t bits = bitsPerRecord(scan);
  if (bits == 0)
    throw Error(where + ": its " + std::to_string(scan.recordCount) +
                " records have no field that takes any bits (" +
                (scan.prototype.empty() ? "an empty prototype" : "every field constant") +
                "): nothing to read them from");
  const std::uint64_t streamBytes = section.end - section.data;
  if (scan.recordCount > streamBytes * 8 / bits)
    throw Error(where + ": its XML claims " + std::to_string(scan.recordCount) + " records of " +
                std::to_string(bits) + " bits, more than the " + std::to_string(streamBytes) +
                " bytes of its compressed-vector section hold");
}

class RecordDecoder {
 public:
  RecordDecoder(const PagedFile& file, const Scan& scan, std::string where)
      : file_(file), scan_(scan), where_(std::move(where)) {
    for (const Field& f : scan.prototype) streams_.push_back(streamOf(f));
  }

  void run(const Section& section, const std::function<void(const RecordBlock&)>& onBlock) {
    SectionWindow window(file_, section.begin, section.end);
    std::uint64_t pos = section.data;
    std::uint64_t packet = 0;
    while (emitted_ < scan_.recordCount) {
      if (section.end - pos < 4) throw shortStreams(packet);
      const std::uint8_t* head = window.at(pos, 4);
      const std::uint8_t type = head[0];
      const std::size_t length = readU16(head + 2) + 1;
      if (length > section.end - pos)
        throw Error(where_ + ": packet " + std::to_string(packet) + " (at logical byte " +
                    std::to_string(pos) + ", " + std::to_string(length) +
                    " bytes) runs past its section's end at logical byte " +
                    std::to_string(section.end));
      if (type == 1) {
        decodeDataPacket(window.at(pos, length), length, packet);
        handOut(onBlock);
      } else if (type != 0 && type != 2) {
        throw Error(where_ + ": packet " + std::to_string(packet) + " (at logical byte " +
                    std::to_string(pos) + ") has type " + std::to_string(type) +
                    ", neither data (1), index (0) nor empty (2)");
      }
      pos += length;
      ++packet;
    }
  }

 private:
  Error shortStreams(std::uint64_t packets) const {
    std::string shortest;
    for (std::size_t k = 0; k < streams_.size(); ++k)
      if (streams_[k].coding != Coding::Constant && streams_[k].produced < scan_.recordCount) {
        shortest = scan_.prototype[k].name;
        break;
      }
    return Error(where_ + ": its compressed-vector section ends after " + std::to_string(packets) +
                 " packets with " + std::to_string(emitted_ + available()) + " of its " +
                 std::to_string(scan_.recordCount) + " records: the byte stream of '" + shortest +
                 "' is shorter than the record count needs");
  }

  void decodeDataPacket(const std::uint8_t* p, std::size_t length, std::uint64_t packet) {
    const std::string which = where_ + ": data packet " + std::to_string(packet);
    if (length < 6) throw Error(which + " is " + std::to_string(length) + " bytes, too short");
    const std::size_t count = readU16(p + 4);
    if (count != streams_.size())
      throw Error(which + " has " + std::to_string(count) + " byte streams; the prototype has " +
                  std::to_string(streams_.size()) + " fields");
    std::size_t offset = 6 + 2 * count;
    std::size_t total = offset;
    for (std::size_t k = 0; k < count; ++k) total += readU16(p + 6 + 2 * k);
    if (total > length)
      throw Error(which + "'s header and byte streams take " + std::to_string(total) +
                  " bytes, more than the packet's " + std::to_string(length));
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t n = readU16(p + 6 + 2 * k);
      FieldStream& s = streams_[k];
      decodeStream(s, p + offset, n, static_cast<std::size_t>(scan_.recordCount - s.produced));
      offset += n;
    }
    checkPace(which);
  }

  // Refuses streams that run too far ahead of the slowest (kMaxAhead).
  void checkPace(const std::string& which) const {
    const std::size_t slowest = available();
    std::size_t held = 0;
    for (std::size_t k = 0; k < streams_.size(); ++k) {
      const std::size_t ahead = streams_[k].pending.size() - slowest;
      held += streams_[k].pending.size();
      if (streams_[k].coding != Coding::Constant && ahead > kMaxAhead)
        throw Error(which + ": the byte stream of '" + scan_.prototype[k].name + "' runs " +
                    std::to_string(ahead) +
                    " records ahead of the slowest: the streams are not interleaved");
    }
    if (held > kMaxHeld)
      throw Error(which + ": its " + std::to_string(streams_.size()) + " byte streams hold " +
                  std::to_string(held) +
                  " values of records not yet complete: the streams are not interleaved");
  }

  // Records decoded in every stream and not yet handed out.
  std::size_t available() const {
    std::size_t least = static_cast<std::size_t>(scan_.recordCount - emitted_);
    for (const FieldStream& s : streams_)
      if (s.coding != Coding::Constant) least = std::min(least, s.pending.size());
    return least;
  }

  void handOut(const std::function<void(const RecordBlock&)>& onBlock) {
    const std::size_t count = available();
    if (count == 0 || (count < kBlockRecords && emitted_ + count < scan_.recordCount)) return;
    RecordBlock block;
    block.first = emitted_;
    block.count = count;
    for (std::size_t k = 0; k < streams_.size(); ++k) {
      FieldStream& s = streams_[k];
      if (s.coding == Coding::Constant)
        s.pending.fill(
            count, static_cast<double>(static_cast<std::int64_t>(s.minimum)) * s.scale + s.offset);
      block.values.push_back(s.pending.data());
    }
    onBlock(block);
    for (FieldStream& s : streams_) s.pending.consume(count);
    emitted_ += count;
  }

  const PagedFile& file_;
  const Scan& scan_;
  std::string where_;
  std::vector<FieldStream> streams_;
  std::uint64_t emitted_ = 0;
};

}  // namespace

void decodeCompressedVector(const PagedFile& file, const Scan& scan, std::size_t scanIndex,
                            const std::function<void(const RecordBlock&)>& onBlock) {
  const std::string where = file.path() + ": " + scanLabel(scan, scanIndex);
  const Section section = readSection(file, scan, where);
  checkRecordCount(scan, section, where);
  if (scan.recordCount == 0) return;
  RecordDecoder(file, scan, where).run(section, onBlock);
}

}  // namespace pbpr::io::e57
