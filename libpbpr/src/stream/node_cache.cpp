#include "stream/node_cache.h"

#include <pbpr/error.h>

#include <algorithm>
#include <exception>
#include <utility>

namespace pbpr::stream {

std::uint64_t pointBytes(const PointCloud& c) {
  const auto bytes = [](const auto& v) {
    return static_cast<std::uint64_t>(v.size()) *
           sizeof(typename std::decay_t<decltype(v)>::value_type);
  };
  return bytes(c.positions) + bytes(c.colors) + bytes(c.intensities) + bytes(c.normals) +
         bytes(c.classifications) + bytes(c.returnNumbers) + bytes(c.gpsTimes) + bytes(c.scanIds) +
         bytes(c.gridRows) + bytes(c.gridCols) + bytes(c.opacities) + bytes(c.splatScales) +
         bytes(c.splatRotations);
}

NodeCache::NodeCache(const NodeSource& source, std::uint64_t byteLimit, int threads)
    : source_(source), byteLimit_(byteLimit) {
  loading_.assign(source.nodes().size(), 0);
  wanted_.assign(source.nodes().size(), 0);
  for (int t = 0; t < std::max(1, threads); ++t) threads_.emplace_back([this] { work(); });
}

NodeCache::~NodeCache() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_.notify_all();
  arrived_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void NodeCache::want(const std::vector<std::uint32_t>& nodes) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::fill(wanted_.begin(), wanted_.end(), 0);
    wantedCount_ = 0;
    queue_.clear();
    ++tick_;
    for (std::uint32_t n : nodes) {
      if (n >= wanted_.size() || wanted_[n]) continue;
      wanted_[n] = 1;
      ++wantedCount_;
      const auto it = resident_.find(n);
      if (it != resident_.end())
        it->second.lastUsed = tick_;
      else if (!loading_[n])
        queue_.push_back(n);
    }
    std::reverse(queue_.begin(), queue_.end());
  }
  work_.notify_all();
}

std::vector<std::shared_ptr<const ResidentNode>> NodeCache::get(
    const std::vector<std::uint32_t>& nodes, bool wait) {
  std::vector<std::shared_ptr<const ResidentNode>> out(nodes.size());
  std::unique_lock<std::mutex> lock(mutex_);
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (nodes[k] >= wanted_.size())
      throw Error(source_.name() + ": no node " + std::to_string(nodes[k]) + " in the hierarchy");
    while (true) {
      throwIfFailedLocked();
      const auto it = resident_.find(nodes[k]);
      if (it != resident_.end()) {
        it->second.lastUsed = tick_;
        out[k] = it->second.node;
        break;
      }
      if (!wait || stop_) break;
      queueLocked(nodes[k]);
      arrived_.wait(lock);
    }
  }
  return out;
}

void NodeCache::setByteLimit(std::uint64_t bytes) {
  const std::lock_guard<std::mutex> lock(mutex_);
  byteLimit_ = bytes;
  evictLocked();
}

NodeCache::Counts NodeCache::counts() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  Counts c;
  c.resident = resident_.size();
  c.wanted = wantedCount_;
  for (const auto& [n, entry] : resident_)
    if (wanted_[n]) ++c.wantedResident;
  c.bytes = bytes_;
  c.peakBytes = peakBytes_;
  c.byteLimit = byteLimit_;
  c.loads = loads_;
  c.evictions = evictions_;
  return c;
}

void NodeCache::queueLocked(std::uint32_t n) {
  // A node waited for is wanted (kept from eviction once in) and, unless
  // it is on its way, queued as the most urgent.
  if (!wanted_[n]) {
    wanted_[n] = 1;
    ++wantedCount_;
  }
  if (loading_[n] || std::find(queue_.begin(), queue_.end(), n) != queue_.end()) return;
  queue_.push_back(n);
  work_.notify_one();
}

void NodeCache::throwIfFailedLocked() const {
  if (!error_.empty()) throw Error(error_);
}

void NodeCache::evictLocked(std::uint64_t incoming) {
  while (bytes_ + incoming > byteLimit_) {
    auto victim = resident_.end();
    for (auto it = resident_.begin(); it != resident_.end(); ++it) {
      if (wanted_[it->first]) continue;
      if (victim == resident_.end() || it->second.lastUsed < victim->second.lastUsed ||
          (it->second.lastUsed == victim->second.lastUsed && it->first < victim->first))
        victim = it;
    }
    if (victim == resident_.end()) return;  // every resident node is wanted
    bytes_ -= victim->second.node->bytes;
    resident_.erase(victim);
    ++evictions_;
  }
}

void NodeCache::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    work_.wait(lock, [this] { return stop_ || (!queue_.empty() && error_.empty()); });
    if (stop_) return;
    const std::uint32_t n = queue_.back();
    queue_.pop_back();
    loading_[n] = 1;
    lock.unlock();
    auto node = std::make_shared<ResidentNode>();
    std::string failure;
    try {
      node->points = source_.load(n);
      // What no frame draws (colour by attribute reads colours, intensities
      // and classes) is not held.
      node->points.returnNumbers = {};
      node->points.gpsTimes = {};
      node->points.normals = {};
      // What no frame draws (colour by attribute reads colours, intensities
      // and classes) is not held.
      node->points.returnNumbers = {};
      node->points.gpsTimes = {};
      node->points.normals = {};
      for (const glm::vec3& p : node->points.positions) node->box.extend(p);
      node->bytes = pointBytes(node->points);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    lock.lock();
    loading_[n] = 0;
    if (!failure.empty()) {
      if (error_.empty()) error_ = failure;
      queue_.clear();
    } else {
      // Room made before the node goes in: the cache holds no more than
      // its limit unless every node in it is wanted.
      evictLocked(node->bytes);
      bytes_ += node->bytes;
      peakBytes_ = std::max(peakBytes_, bytes_);
      resident_[n] = Entry{std::move(node), tick_};
      ++loads_;
    }
    arrived_.notify_all();
  }
}

}  // namespace pbpr::stream
