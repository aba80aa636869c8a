// SPDX-License-Identifier: MIT
// The memory of one exact solve (exact_solver.cpp): the queue, the windows and the per-vertex and
// per-halfedge records, kept in a pool between solves.
#pragma once

#include "exact_windows.h"

#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

namespace gics::detail {

/// A queue entry: a stored window (id ≥ 0), or the pseudo-source event of vertex −1 − id, by
/// its smallest distance: 16 bytes in the queue, not a window.
struct Entry {
  double key = 0.0;
  int id = 0;
};

/// The queue of windows and pseudo-source events: buckets of keys `width` wide, popped lowest
/// bucket first and, inside a bucket, newest first. Exactness does not depend on the order (every
/// pruning step compares real path lengths), only the work does, and the window counts of strict
/// smallest-first order and of buckets a fraction of an edge wide are within a few percent,
/// while a binary heap's sifting cost an eighth of the solve. Keys never fall below the bucket
/// being popped by more than rounding (a child's distances are at least its parent's), so a key
/// is put in that bucket at the lowest.
class BucketQueue {
 public:
  void reset(double width) {
    inverse_width_ = 1.0 / width;
    base_ = 0;
    size_ = 0;
    buckets_.clear();
  }
  bool empty() const { return size_ == 0; }
  /// The bucket popped last: every entry with a key below bucket() × width has been popped.
  std::size_t bucket() const { return base_; }
  double width() const { return 1.0 / inverse_width_; }
  void push(const Entry& entry) {
    const double at = entry.key * inverse_width_;
    const std::size_t index =
        at < static_cast<double>(base_) ? base_ : static_cast<std::size_t>(at);
    if (index - base_ >= buckets_.size()) buckets_.resize(index - base_ + 1);
    buckets_[index - base_].push_back(entry);
    ++size_;
  }
  /// Renumbers the window entries (id >= 0) to f(id), dropping those f maps to -1.
  template <class F>
  void remap(F&& f) {
    for (std::vector<Entry>& bucket : buckets_) {
      std::size_t kept = 0;
      for (const Entry& e : bucket) {
        const int id = e.id < 0 ? e.id : f(e.id);
        if (e.id >= 0 && id < 0) continue;
        bucket[kept++] = {e.key, id};
      }
      size_ -= bucket.size() - kept;
      bucket.resize(kept);
    }
  }
  /// The newest entry of the lowest non-empty bucket; the queue must not be empty.
  Entry pop() {
    while (buckets_.front().empty()) {
      buckets_.pop_front();
      ++base_;
    }
    std::vector<Entry>& bucket = buckets_.front();
    const Entry entry = bucket.back();
    bucket.pop_back();
    --size_;
    return entry;
  }

 private:
  double inverse_width_ = 1.0;
  std::size_t base_ = 0, size_ = 0;
  std::deque<std::vector<Entry>> buckets_;
};

/// A growing array in blocks that never move: indexing is a shift and a mask, and growing never
/// copies what is stored (nor holds two copies at its peak).
template <class T>
class BlockStore {
 public:
  T& operator[](int i) { return blocks_[static_cast<std::size_t>(i >> kShift)][i & kMask]; }
  const T& operator[](int i) const {
    return blocks_[static_cast<std::size_t>(i >> kShift)][i & kMask];
  }
  /// Slots filled so far, in use or released.
  int size() const { return size_; }
  /// Slots in use: size() less the released ones.
  int live() const { return size_ - released_; }
  int released() const { return released_; }
  /// Empties the store and keeps its blocks for reuse.
  void clear() {
    size_ = 0;
    released_ = 0;
  }
  /// Appends x; returns its slot.
  int push_back(const T& x) {
    if ((size_ & kMask) == 0 && static_cast<std::size_t>(size_ >> kShift) == blocks_.size())
      blocks_.push_back(std::make_unique<T[]>(kBlock));
    blocks_[static_cast<std::size_t>(size_ >> kShift)][size_ & kMask] = x;
    return size_++;
  }
  /// Keeps the first n slots, all in use (after the owner moved the live ones there).
  void truncate(int n) {
    size_ = n;
    released_ = 0;
  }
  /// Counts slot i as no longer in use (its memory comes back when the owner compacts).
  void release(int) { ++released_; }

 private:
  static constexpr int kShift = 12, kBlock = 1 << kShift, kMask = kBlock - 1;
  std::vector<std::unique_ptr<T[]>> blocks_;
  int size_ = 0, released_ = 0;
};

/// Edges waiting to be released, by the queue bucket from which on no window can reach them
/// more cheaply than the windows they hold (ExactSolver::solve, which keeps only distances).
class ReleaseQueue {
 public:
  void reset() {
    base_ = 0;
    buckets_.clear();
  }
  void push(std::size_t bucket, int edge) {
    if (bucket < base_) bucket = base_;
    if (bucket - base_ >= buckets_.size()) buckets_.resize(bucket - base_ + 1);
    buckets_[bucket - base_].push_back(edge);
  }
  /// Calls f(edge) for every edge due at or before `bucket`, in bucket order.
  template <class F>
  void pop_until(std::size_t bucket, F&& f) {
    while (!buckets_.empty() && base_ <= bucket) {
      std::vector<int> due = std::move(buckets_.front());
      buckets_.pop_front();
      ++base_;
      for (const int edge : due) f(edge);
    }
  }

 private:
  std::size_t base_ = 0;
  std::deque<std::vector<int>> buckets_;
};

/// Every window ever queued, per edge (newest first), in the frame of the edge's even halfedge:
/// real paths, so each may trim the windows that come after it.
struct Stored {  // 48 bytes
  EdgeWindow geometry;
  int next = -1;
  int halfedge = -1;  ///< the halfedge (face) it propagates into
  /// Wholly replaced by a newer window (and unlinked): marked by an empty interval.
  bool dead() const { return !(geometry.b0 <= geometry.b1); }
  void kill() {
    geometry.b0 = std::numeric_limits<double>::infinity(),
    geometry.b1 = -std::numeric_limits<double>::infinity();
  }
};

/// The memory of one solve, kept for the next: a solve on a 7k-vertex mesh fills several MB of
/// windows, and handing them back to the system and faulting them in again cost a tenth of the
/// time.
struct Workspace {
  std::vector<double> d, emitted, incoming, best_apex, best_x;
  std::vector<int> head;
  BucketQueue queue;
  BlockStore<Stored> store;
  std::vector<Interval> pieces, popped;
  /// Per edge, when windows are released: the largest distance any window stored on it had,
  /// and the release bucket it is queued for.
  std::vector<double> edge_max;
  std::vector<std::size_t> edge_due;
  ReleaseQueue release;

  void reset(std::size_t n_vertices, std::size_t n_halfedges, double bucket_width, bool releasing) {
    queue.reset(bucket_width);
    release.reset();
    edge_max.assign(releasing ? n_halfedges / 2 : 0, -std::numeric_limits<double>::infinity());
    edge_due.assign(releasing ? n_halfedges / 2 : 0, 0);
    d.assign(n_vertices, std::numeric_limits<double>::infinity());
    emitted.assign(n_vertices, std::numeric_limits<double>::infinity());
    incoming.assign(n_vertices, 0.0);
    best_apex.assign(n_halfedges, std::numeric_limits<double>::infinity());
    best_x.assign(n_halfedges, 0.0);
    head.assign(n_halfedges / 2, -1);
    store.clear();
  }
};

/// The workspaces of finished solves, for the next ones: as many as solves ran at once. They are
/// freed with the solver.
class WorkspacePool {
 public:
  std::unique_ptr<Workspace> take() {
    const std::lock_guard lock(mutex_);
    if (spare_.empty()) return std::make_unique<Workspace>();
    std::unique_ptr<Workspace> workspace = std::move(spare_.back());
    spare_.pop_back();
    return workspace;
  }
  void give_back(std::unique_ptr<Workspace> workspace) {
    const std::lock_guard lock(mutex_);
    spare_.push_back(std::move(workspace));
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<Workspace>> spare_;
};

/// A workspace of the pool for the length of one solve.
class Lease {
 public:
  explicit Lease(WorkspacePool& pool) : pool_(pool), workspace_(pool.take()) {}
  ~Lease() { pool_.give_back(std::move(workspace_)); }
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;
  Workspace& operator*() { return *workspace_; }

 private:
  WorkspacePool& pool_;
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace gics::detail
