// Unbounded multi-producer / single-consumer hand-over queue between subscriber callbacks and
// the recorder's writer thread. Producers never block and nothing is ever dropped: the
// consumer takes the whole backlog at once (one lock per batch, not per message). The peak
// backlog is kept so the recorder can show that it kept up. Standard library only.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <utility>

namespace hexa_bringup {

template <class T>
class WriteQueue {
 public:
  // Returns the backlog after the push (items waiting for the consumer).
  std::size_t push(T item) {
    std::size_t backlog;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      items_.push_back(std::move(item));
      backlog = items_.size();
      if (backlog > peak_) peak_ = backlog;
    }
    ready_.notify_one();
    return backlog;
  }

  // Blocks until items are waiting or close() was called; moves every waiting item into
  // `batch` (which is cleared first). Returns false once closed and drained.
  bool popAll(std::deque<T>& batch) {
    batch.clear();
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [this] { return !items_.empty() || closed_; });
    if (items_.empty()) return false;  // closed and nothing left
    batch.swap(items_);
    return true;
  }

  // Wakes the consumer; items pushed before close() are still handed out by popAll().
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    ready_.notify_all();
  }

  std::size_t backlog() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return items_.size();
  }
  std::size_t peakBacklog() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return peak_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<T> items_;
  std::size_t peak_ = 0;
  bool closed_ = false;
};

}  // namespace hexa_bringup
