#include "io/formats/laz/laz_chunk_reader.h"

#include <fcntl.h>
#include <pbpr/error.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <new>

namespace pbpr::io::laz {
namespace {

// Chunks in flight per thread: one being decoded, one waiting to be handed out.
constexpr unsigned kSlotsPerThread = 2;

// Reads exactly `n` bytes at `offset` of `fd`; a message naming what is
// missing otherwise ("" when all came).
std::string readExactlyAt(int fd, std::uint64_t offset, std::uint8_t* dst, std::size_t n) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::pread(fd, dst + got, n - got, static_cast<off_t>(offset + got));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0)
      return "read error at byte " + std::to_string(offset + got) + ": " + std::strerror(errno);
    if (r == 0) {
      return "truncated: its bytes should reach byte " + std::to_string(offset + n) +
             ", the file ends at byte " + std::to_string(offset + got);
    }
    got += static_cast<std::size_t>(r);
  }
  return "";
}

}  // namespace

unsigned ChunkReader::threadsFor(const LazFile& file, unsigned threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t chunks = file.chunks.size();
  return static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(chunks, 1)));
}

std::uint64_t ChunkReader::bytesFor(const LazFile& file, unsigned threads) {
  std::uint64_t largestBytes = 0;
  for (const Chunk& c : file.chunks) largestBytes = std::max(largestBytes, c.bytes);
  const std::uint64_t perSlot =
      largestBytes +
      file.largestChunkPoints * static_cast<std::uint64_t>(file.las.info.recordLength);
  const unsigned n = threadsFor(file, threads);
  return perSlot * (n == 1 ? 1 : n * kSlotsPerThread);
}

ChunkReader::ChunkReader(const LazFile& file, const LayerSkip& skip, unsigned threads)
    : file_(file), skip_(skip) {
  fd_ = ::open(file.path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw Error(file.path + ": cannot open for reading: " + std::strerror(errno));
  const unsigned n = threadsFor(file, threads);
  if (n == 1) {
    slots_.resize(1);
    return;
  }
  slots_.resize(n * kSlotsPerThread);
  try {
    for (unsigned k = 0; k < n; ++k) threads_.emplace_back([this] { work(); });
  } catch (...) {
    shutdown();
    throw;
  }
}

ChunkReader::~ChunkReader() {
  shutdown();
}

void ChunkReader::shutdown() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  slotFreed_.notify_all();
  for (std::thread& t : threads_) t.join();
  threads_.clear();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::uint8_t* ChunkReader::Buffer::reserve(std::size_t bytes) {
  if (bytes > capacity) {
    data.reset();
    data.reset(new std::uint8_t[bytes]);
    capacity = bytes;
  }
  return data.get();
}

void ChunkReader::decodeInto(std::size_t index, Slot& slot) {
  const Chunk& c = file_.chunks[index];
  try {
    std::uint8_t* bytes = slot.bytes.reserve(static_cast<std::size_t>(c.bytes));
    const std::string missing =
        readExactlyAt(fd_, c.offset, bytes, static_cast<std::size_t>(c.bytes));
    if (!missing.empty()) {
      slot.error = file_.path + ": " + chunkName(file_, index) + ": " + missing;
      return;
    }
    // The bytes of the layers a decode skips are left as they are: the
    // record decoder does not read them.
    std::uint8_t* records = slot.records.reserve(
        static_cast<std::size_t>(c.points) * static_cast<std::size_t>(file_.las.info.recordLength));
    decodeFileChunk(file_, index, bytes, records, skip_);
  } catch (const std::bad_alloc&) {
    slot.error = file_.path + ": " + chunkName(file_, index) + ": out of memory for its records";
  } catch (const std::exception& e) {
    slot.error = e.what();
  }
}

void ChunkReader::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::size_t chunks = file_.chunks.size();
  for (;;) {
    slotFreed_.wait(lock,
                    [&] { return stop_ || next_ >= chunks || next_ < released_ + slots_.size(); });
    if (stop_ || next_ >= chunks) return;
    const std::size_t index = next_++;
    Slot& slot = slots_[index % slots_.size()];
    slot.chunk = index;
    slot.ready = false;
    slot.error.clear();
    lock.unlock();
    decodeInto(index, slot);
    lock.lock();
    slot.ready = true;
    chunkDone_.notify_all();
  }
}

const std::uint8_t* ChunkReader::records(std::size_t index) {
  if (threads_.empty()) {
    Slot& slot = slots_[0];
    slot.error.clear();
    decodeInto(index, slot);
    if (!slot.error.empty()) throw Error(slot.error);
    return slot.records.data.get();
  }
  Slot& slot = slots_[index % slots_.size()];
  {
    std::unique_lock<std::mutex> lock(mutex_);
    released_ = index;  // the chunks before it are done with: their slots are free
    slotFreed_.notify_all();
    chunkDone_.wait(lock, [&] { return slot.chunk == index && slot.ready; });
  }
  if (!slot.error.empty()) throw Error(slot.error);
  return slot.records.data.get();
}

}  // namespace pbpr::io::laz
