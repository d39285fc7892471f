#pragma once
// A LAZ file's chunks decoded in parallel and handed out in file order: a
// few threads each take the next chunk, read its bytes (pread, so they
// share one descriptor) and decode it into a record buffer of its own
// slot; the reader asks for chunk 0, 1, 2... and gets its records as soon
// as that chunk is decoded, while the threads decode the chunks after it.
// At most `slots` chunks are in memory at once. A chunk that fails to read
// or decode throws its error (naming the file and the chunk) when the
// reader asks for it, so the first bad chunk in file order is the one
// reported, whatever the threads' timing.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "io/formats/laz/laz_file.h"

namespace pbpr::io::laz {

class ChunkReader {
 public:
  /// Decodes `file`'s chunks on `threads` threads (0: the hardware's
  /// count); with one thread, or one chunk, the asking thread decodes them
  /// itself. Throws pbpr::Error naming the file when it cannot be opened.
  ChunkReader(const LazFile& file, const LayerSkip& skip, unsigned threads = 0);
  /// Stops the threads (the chunks not yet asked for are dropped).
  ~ChunkReader();
  ChunkReader(const ChunkReader&) = delete;
  ChunkReader& operator=(const ChunkReader&) = delete;

  /// The records of chunk `index` (file.chunks[index].points of them),
  /// valid until the next call. Chunks are asked for in order, each once.
  /// Throws pbpr::Error naming the file and the chunk.
  const std::uint8_t* records(std::size_t index);

  /// The bytes the slots' buffers take at most (for the memory check).
  static std::uint64_t bytesFor(const LazFile& file, unsigned threads = 0);

  /// The threads a reader of `file` starts for `threads` (0: the hardware's count).
  static unsigned threadsFor(const LazFile& file, unsigned threads);

 private:
  // A buffer that is not zeroed: a chunk's records are written by its
  // decoding, page by page, so a chunk that claims more points than its
  // bytes hold fails before it has touched the memory it claimed.
  struct Buffer {
    std::unique_ptr<std::uint8_t[]> data;
    std::size_t capacity = 0;
    std::uint8_t* reserve(std::size_t bytes);
  };
  struct Slot {
    std::size_t chunk = 0;  ///< the chunk it holds or is decoding
    bool ready = false;     ///< decoded (or failed: `error` says why)
    std::string error;
    Buffer bytes;
    Buffer records;
  };

  void work();
  // Stops and joins the threads, closes the file.
  void shutdown();
  // Reads and decodes chunk `index` into `slot`; an error goes into slot.error.
  void decodeInto(std::size_t index, Slot& slot);

  const LazFile& file_;
  LayerSkip skip_;
  int fd_ = -1;
  std::vector<Slot> slots_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable chunkDone_;  ///< a slot became ready
  std::condition_variable slotFreed_;  ///< the reader moved on: a slot is free
  std::size_t next_ = 0;               ///< the next chunk a thread takes
  std::size_t released_ = 0;           ///< chunks the reader is done with
  bool stop_ = false;
};

}  // namespace pbpr::io::laz
