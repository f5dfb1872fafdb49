#pragma once

// The sim node's outbox for transitions: the control loop pushes (never blocks), a sender
// thread publishes, and an entry is released only once its delivery is confirmed. Nothing is
// dropped: when the queue holds `capacity_bytes`, push() refuses and the caller pauses.
//
// Each entry carries a sequence number (1, 2, ... in push order) and is in one of two states:
//   queued     not sent, or to be sent again;
//   in flight  sent, awaiting confirmation.
// release_through(seq) frees confirmed entries; requeue_in_flight() turns every unconfirmed
// entry back into queued (a consumer went away before confirming), requeue_from(seq) those
// from seq on (a consumer missed seq). Today the confirmation is
// the DDS acknowledgement of every matched reader; an application-level acknowledgement (the
// learner confirms what its checkpoint holds, and after a learner restart requeue_in_flight()
// re-sends the rest) plugs into the same two calls.
#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <utility>
#include <vector>

namespace qavatar_sim {

template <typename Item>
class TransitionQueue {
 public:
  // `size_of` estimates the memory one item holds (bytes), counted against the capacity.
  TransitionQueue(size_t capacity_bytes, size_t (*size_of)(const Item&))
      : capacity_bytes_(capacity_bytes), size_of_(size_of) {}

  // Appends `item` unless the queue already holds capacity_bytes (returns 0 then; the item is
  // moved from). Returns the item's sequence number. Never blocks beyond the mutex.
  uint64_t push(Item&& item) {
    std::lock_guard<std::mutex> lock(mutex_);
    const size_t bytes = size_of_(item) + kEntryOverhead;
    if (bytes_ + bytes > capacity_bytes_ && !entries_.empty()) return 0;
    entries_.push_back({++last_seq_, bytes, std::move(item)});
    bytes_ += bytes;
    peak_bytes_ = std::max(peak_bytes_, bytes_);
    wake_.notify_all();
    return last_seq_;
  }

  // Up to `max` queued entries (oldest first), marked in flight; waits up to `timeout` for one.
  template <typename Duration>
  std::vector<std::pair<uint64_t, Item>> take_for_sending(size_t max, Duration timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait_for(lock, timeout, [this] { return in_flight_ < entries_.size(); });
    std::vector<std::pair<uint64_t, Item>> out;
    while (in_flight_ < entries_.size() && out.size() < max) {
      const Entry& e = entries_[in_flight_++];
      sent_through_ = std::max(sent_through_, e.seq);
      out.emplace_back(e.seq, e.item);
    }
    return out;
  }

  // Confirmed delivery of every entry up to `seq`: frees them (only entries sent at least
  // once; one queued again for re-sending is released as well).
  void release_through(uint64_t seq) {
    std::lock_guard<std::mutex> lock(mutex_);
    while (!entries_.empty() && entries_.front().seq <= std::min(seq, sent_through_)) {
      bytes_ -= entries_.front().bytes;
      entries_.pop_front();
      if (in_flight_ > 0) --in_flight_;
    }
  }

  // Every in-flight entry becomes queued again (it will be re-sent). Returns how many.
  size_t requeue_in_flight() {
    std::lock_guard<std::mutex> lock(mutex_);
    const size_t n = in_flight_;
    in_flight_ = 0;
    if (n > 0) wake_.notify_all();
    return n;
  }

  // The in-flight entries from `seq` on become queued again (a consumer reported a hole at
  // `seq`): they are re-sent, those before stay in flight. Returns how many.
  size_t requeue_from(uint64_t seq) {
    std::lock_guard<std::mutex> lock(mutex_);
    // Entries hold consecutive seqs, so the position of `seq` is its distance from the front.
    const uint64_t front = entries_.empty() ? seq : entries_.front().seq;
    const size_t first =
        static_cast<size_t>(std::min<uint64_t>(in_flight_, seq > front ? seq - front : 0));
    const size_t n = in_flight_ - first;
    in_flight_ = first;
    if (n > 0) wake_.notify_all();
    return n;
  }

  size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return entries_.size();
  }
  // Entries not sent since they were queued (or queued again).
  size_t unsent() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return entries_.size() - in_flight_;
  }
  size_t bytes() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return bytes_;
  }
  size_t peak_bytes() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return peak_bytes_;
  }
  size_t capacity_bytes() const { return capacity_bytes_; }
  // Whether an item of `bytes` would be refused now (the caller pauses before producing it).
  bool full_for(size_t bytes) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return !entries_.empty() && bytes_ + bytes + kEntryOverhead > capacity_bytes_;
  }

  // Bookkeeping per entry besides the item (deque slot, sequence number, size).
  static constexpr size_t kEntryOverhead = 32;

 private:
  struct Entry {
    uint64_t seq;
    size_t bytes;
    Item item;
  };
  const size_t capacity_bytes_;
  size_t (*size_of_)(const Item&);
  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable wake_;
  std::deque<Entry> entries_;  // oldest first; the first in_flight_ are in flight
  size_t in_flight_ = 0;
  size_t bytes_ = 0;
  size_t peak_bytes_ = 0;
  uint64_t last_seq_ = 0;
  uint64_t sent_through_ = 0;  // the highest seq ever taken for sending
};

}  // namespace qavatar_sim
