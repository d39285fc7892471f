#pragma once
// The nodes of a streamed cloud held in memory, and the threads that read
// them: a frame says which nodes it wants (want()), coarse nodes first;
// loader threads read and decode the missing ones from the NodeSource, and
// nodes no frame wants are evicted, least recently used first, once the
// cache holds more than its byte limit. One mutex guards all of it; the
// source is read outside it.

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "stream/node_source.h"

namespace pbpr::stream {

/// A node's points as the source decoded them, with their box.
struct ResidentNode {
  PointCloud points;
  Bounds box;  ///< around its points (local frame)
  std::uint64_t bytes = 0;
};

/// Bytes of a cloud's per-point arrays.
std::uint64_t pointBytes(const PointCloud& cloud);

class NodeCache {
 public:
  /// `threads` loader threads (at least one), started here.
  NodeCache(const NodeSource& source, std::uint64_t byteLimit, int threads);
  /// Stops the loaders (a load under way finishes first) and joins them.
  ~NodeCache();
  NodeCache(const NodeCache&) = delete;
  NodeCache& operator=(const NodeCache&) = delete;

  /// The nodes wanted now, the most urgent first: the missing ones are
  /// queued in that order (replacing what was queued before), the
  /// resident ones are kept from eviction until the next want().
  void want(const std::vector<std::uint32_t>& nodes);
  /// The resident nodes of `nodes` (null where one is not in); `wait`
  /// blocks until each is in (they must have been wanted). Throws
  /// pbpr::Error with the source's message once a load failed.
  std::vector<std::shared_ptr<const ResidentNode>> get(const std::vector<std::uint32_t>& nodes,
                                                       bool wait);
  /// The bytes the cache may hold; lowering it evicts.
  void setByteLimit(std::uint64_t bytes);

  struct Counts {
    std::size_t resident = 0;
    std::size_t wanted = 0;
    std::size_t wantedResident = 0;
    std::uint64_t bytes = 0;
    std::uint64_t peakBytes = 0;
    std::uint64_t byteLimit = 0;
    std::size_t loads = 0;
    std::size_t evictions = 0;
  };
  Counts counts() const;

 private:
  struct Entry {
    std::shared_ptr<const ResidentNode> node;
    std::uint64_t lastUsed = 0;
  };
  void work();
  /// Evicts unwanted nodes, least recently used first, until `incoming`
  /// more bytes fit under the limit (or every node left is wanted).
  void evictLocked(std::uint64_t incoming = 0);
  void queueLocked(std::uint32_t node);
  void throwIfFailedLocked() const;

  const NodeSource& source_;
  mutable std::mutex mutex_;
  std::condition_variable work_;      // loaders: a node queued, or stop
  std::condition_variable arrived_;   // get(wait): a node in, or a failure
  std::vector<std::uint32_t> queue_;  // the most urgent last
  std::unordered_map<std::uint32_t, Entry> resident_;
  std::vector<char> loading_;  // by node index
  std::vector<char> wanted_;   // by node index
  std::size_t wantedCount_ = 0;
  std::uint64_t bytes_ = 0;
  std::uint64_t peakBytes_ = 0;
  std::uint64_t byteLimit_ = 0;
  std::uint64_t tick_ = 0;
  std::size_t loads_ = 0;
  std::size_t evictions_ = 0;
  std::string error_;  // the first failed load's message
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace pbpr::stream
