// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/exact_solver.h"

#include "exact_layout.h"
#include "exact_windows.h"
#include "exact_workspace.h"
#include "gics/core/support/error.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

namespace gics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// A vertex is a pseudo-source when its total angle exceeds 2π (π on the boundary) by this many
/// radians. Below it the shadow a vertex casts is so thin that the paths around it are longer by
/// less than ~1e-18 of their length.
constexpr double kAngleSlack = 1e-9;
/// Windows narrower than this fraction of their edge are rounding debris and are dropped.
constexpr double kMinWidth = 1e-14;
/// head_ of an edge whose windows were released: every window reaching it later is longer.
constexpr int kReleased = -2;
/// Relative margin between an edge's largest stored distance and the keys still to come when
/// it is released (keys only fall below the bucket being popped by rounding).
constexpr double kReleaseMargin = 1e-8;
/// Buckets an edge waits past its largest distance before it is looked at: by then the windows
/// still arriving have mostly stopped raising that distance, so most edges are looked at once.
constexpr std::size_t kReleaseDelay = 3;
/// The store is compacted when twice as many slots are released as are in use, and at least this
/// many.
constexpr int kCompactAt = 1 << 16;
/// Queue pops between two calls of a solve's progress (~1 ms on a 44k-vertex mesh, ~2 ms on a
/// 178k one), for a test and a decrement a pop.
constexpr unsigned kPollPeriod = 1u << 12;
/// The most a solve's progress reports before the solve is done.
constexpr double kBeforeDone = 0.999;

/// |(x, y)| (std::hypot guards against overflow we cannot have, at several times the cost).
double norm(double x, double y) {
  return std::sqrt(x * x + y * y);
}

using detail::BlockStore;
using detail::BucketQueue;
using detail::Entry;
using detail::ExactLayout;
using detail::Halfedge;
using detail::Lease;
using detail::Stored;
using detail::Workspace;
using detail::WorkspacePool;

/// A window on halfedge `halfedge` that propagates into that halfedge's face: the interval
/// [b0, b1] of the edge (measured from its from-vertex) where the distance is
/// sigma + |(sx, sy) − (p, 0)|, with the pseudo-source (sx, sy) below the edge (sy < 0); or, for
/// a line window (a segment source's band of parallel rays), sigma + sx·x + sy·y at (x, y) with
/// (sx, sy) the unit ray direction, into the face (sy > 0).
struct Window {
  double key = 0.0;  ///< smallest distance on the interval: the queue order
  double b0 = 0.0, b1 = 0.0, sx = 0.0, sy = 0.0, sigma = 0.0;
  int halfedge = -1;
  int stored = -1;  ///< its entry in the per-edge store
  bool line = false;

  double at(double p) const { return line ? sigma + sx * p : sigma + norm(p - sx, sy); }
};

double cross(double ax, double ay, double bx, double by) {
  return ax * by - ay * bx;
}

/// Whether every point p of the window's interval is reached at least as cheaply along its edge
/// from one of the edge's ends (d0 + p or d1 + length − p, lengths of real paths). Then no
/// shortest path crosses the interval into the face (it would have to bend there), so the
/// window can go. σ + |S − p| − p falls and σ + |S − p| + p rises with p, so checking the
/// point where the two end bounds meet suffices.
bool dominated(const Window& w, double length, double d0, double d1) {
  if (d0 == kInf && d1 == kInf) return false;
  double split = 0.0;
  if (d0 == kInf)
    split = w.b0;
  else if (d1 == kInf)
    split = w.b1;
  else
    split = std::clamp(0.5 * (d1 + length - d0), w.b0, w.b1);
  const double value = w.at(split);
  if (split > w.b0 && value < d0 + split) return false;
  if (split < w.b1 && value < d1 + (length - split)) return false;
  return true;
}

/// The per-solve state: distances, the queue and the "one angle, one split" records.
class Propagation {
 public:
  /// `release`: free the windows of edges no later window can improve (only the vertex
  /// distances are wanted, not windows()), which bounds the memory by the wavefront's.
  /// `progress` (may be empty; must outlive the propagation) is polled by run() and report().
  Propagation(const Mesh& mesh, const ExactLayout& impl, Workspace& workspace, bool release,
              const Progress& progress)
      : mesh_(mesh),
        impl_(impl),
        radius_(impl.options.max_radius),
        d_(workspace.d),
        emitted_(workspace.emitted),
        incoming_(workspace.incoming),
        best_apex_(workspace.best_apex),
        best_x_(workspace.best_x),
        head_(workspace.head),
        queue_(workspace.queue),
        store_(workspace.store),
        pieces_(workspace.pieces),
        popped_(workspace.popped),
        edge_max_(workspace.edge_max),
        edge_due_(workspace.edge_due),
        release_(workspace.release),
        releasing_(release),
        progress_(progress ? &progress : nullptr) {
    workspace.reset(static_cast<std::size_t>(mesh.n_vertices()), impl.halfedges.size(),
                    impl.bucket_width, release);
  }

  /// Windows in the store at the end of run() (released slots not counted), and the most the
  /// store held at once.
  int stored_windows() const { return store_.live(); }
  int peak_windows() const { return std::max(peak_, store_.size()); }

  /// Calls the progress, if any, with `fraction`; throws Cancelled when it returns false.
  void report(double fraction) const {
    if (progress_ != nullptr && !(*progress_)(fraction)) throw Cancelled();
  }

  void seed_vertex(int v) {
    relax(v, 0.0, [] { return 0.0; });
    if (0.0 < emitted_[static_cast<std::size_t>(v)]) {
      emitted_[static_cast<std::size_t>(v)] = 0.0;
      emit(v, 0.0, true);
    }
  }

  /// A point with barycentrics b (Mesh::F() order) on face f, not at a vertex.
  void seed_point(int f, const Eigen::Vector3d& b) {
    const auto bary_of = [&](int face, int v) {
      for (int k = 0; k < 3; ++k)
        if (mesh_.F()(face, k) == v) return b[k];
      return 0.0;
    };
    seed_face(impl_.face_halfedge[static_cast<std::size_t>(f)],
              [&](int v) { return bary_of(f, v); });
    // On an edge: the face across it holds the point too.
    for (int g = impl_.face_halfedge[static_cast<std::size_t>(f)], k = 0; k < 3;
         ++k, g = he(g).next) {
      if (bary_of(f, he(g).apex) != 0.0 || he(he(g).opposite).apex < 0) continue;
      const int from = he(g).from, to = he(g).to;
      seed_face(he(g).opposite, [&](int v) {
        return v == from ? bary_of(f, from) : v == to ? bary_of(f, to) : 0.0;
      });
    }
  }

  /// A segment from a to b (barycentrics of face f, a ≠ b): its ends as point sources, and in
  /// each face holding it the band of rays leaving it perpendicularly, as line windows on the
  /// face's edges, with the exact point–segment distances at the face's corners.
  void seed_segment(int f, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    seed_end(f, a);
    seed_end(f, b);
    for (const detail::FacePiece& piece : detail::faces_holding(impl_, {f, a, b})) {
      const int g0 = impl_.face_halfedge[static_cast<std::size_t>(piece.face)];
      for (int g = g0, k = 0; k < 3; ++k, g = he(g).next) {
        const Halfedge& e = he(g);
        const Eigen::Vector2d pa = detail::in_frame(e, k, piece.a),
                              pb = detail::in_frame(e, k, piece.b), t = pb - pa;
        // The corner `from` = (0, 0) and its nearest point on the segment.
        const double s = std::clamp(-pa.dot(t) / t.squaredNorm(), 0.0, 1.0);
        const Eigen::Vector2d foot = pa + s * t;
        relax(e.from, foot.norm(), [&] { return position(g) + std::atan2(foot.y(), foot.x()); });
        // The band's normal towards this edge (y falling), and where the band meets it.
        Eigen::Vector2d n = Eigen::Vector2d(-t.y(), t.x()).normalized();
        if (n.y() > 0.0) n = -n;
        if (!(n.y() < 0.0)) continue;  // parallel to the edge: the band never crosses it
        const double xa = pa.x() - pa.y() * n.x() / n.y(), xb = pb.x() - pb.y() * n.x() / n.y();
        const double lo = std::max(std::min(xa, xb), 0.0),
                     hi = std::min(std::max(xa, xb), e.length);
        if (!(hi > lo)) continue;
        // Distance n·(X − pa) in this frame; in the opposite halfedge's (x' = L − x, y' = −y)
        // the direction is −n and the value at its origin n.x·L − n·pa.
        push_line(e.opposite, e.length - hi, e.length - lo, -n.x(), -n.y(),
                  n.x() * e.length - n.dot(pa));
      }
    }
  }

  /// One end of a segment (or a point source): a vertex, or a point on or inside face f.
  void seed_end(int f, const Eigen::Vector3d& b) {
    for (int k = 0; k < 3; ++k)
      if (b[k] == 1.0) return seed_vertex(mesh_.F()(f, k));
    seed_point(f, b);
  }

  /// After run(): the stored windows that no single newer one replaced (with the corners, they
  /// give the distance inside every face), grouped by the halfedge they propagate into.
  void windows(std::vector<int>& offsets, std::vector<detail::FieldWindow>& out) const {
    offsets.assign(impl_.halfedges.size() + 1, 0);
    for (int i = 0; i < store_.size(); ++i)
      if (!store_[i].dead()) ++offsets[static_cast<std::size_t>(store_[i].halfedge) + 1];
    for (std::size_t h = 0; h + 1 < offsets.size(); ++h) offsets[h + 1] += offsets[h];
    out.resize(static_cast<std::size_t>(offsets.back()));
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (int i = 0; i < store_.size(); ++i) {
      const Stored& w = store_[i];
      if (w.dead()) continue;
      const detail::EdgeWindow& g = w.geometry;
      const double L = he(w.halfedge).length;
      const bool odd = w.halfedge % 2 != 0;
      detail::FieldWindow f;
      f.line = g.line();
      f.sigma = g.sigma;
      f.b0 = odd ? L - g.b1 : g.b0;
      f.b1 = odd ? L - g.b0 : g.b1;
      if (g.line()) {
        f.sx = odd ? -g.sx : g.sx;
        f.sigma = odd ? g.sigma + g.sx * L : g.sigma;
        f.sy = -g.sy;
      } else {
        f.sx = odd ? L - g.sx : g.sx;
        f.sy = -g.sy;
      }
      out[static_cast<std::size_t>(fill[static_cast<std::size_t>(w.halfedge)]++)] = f;
    }
  }

  /// The distances at the vertices (+infinity beyond the radius), valid until the next solve.
  const std::vector<double>& run() {
    std::size_t bucket = 0;
    while (!queue_.empty()) {
      if (progress_ != nullptr && --countdown_ == 0) poll();
      if (releasing_ && store_.released() > std::max(2 * store_.live(), kCompactAt)) compact();
      const Entry top = queue_.pop();
      if (releasing_ && queue_.bucket() > bucket) {
        bucket = queue_.bucket();
        release_.pop_until(bucket, [&](int edge) { try_release(edge, bucket); });
      }
      if (top.id < 0) {
        const auto v = static_cast<std::size_t>(-1 - top.id);
        if (top.key == d_[v] && top.key < emitted_[v]) {
          emitted_[v] = top.key;
          emit(static_cast<int>(v), top.key, false);
        }
        continue;
      }
      if (store_[top.id].dead()) continue;
      // The stored interval: it may have shrunk where newer windows are at most as long.
      const Window w = stored_window(top.id);
      const Halfedge& e = he(w.halfedge);
      // Windows queued on this edge after w may be shorter on part of it.
      trim(w, head_[static_cast<std::size_t>(w.halfedge / 2)], w.stored);
      std::swap(pieces_, popped_);
      for (const detail::Interval& piece : popped_) {
        Window part = w;
        part.b0 = piece.lo;
        part.b1 = piece.hi;
        if (!dominated(part, e.length, d(e.from), d(e.to))) propagate(part);
      }
    }
    for (double& x : d_)
      if (x > radius_) x = kInf;
    return d_;
  }

 private:
  const Halfedge& he(int h) const { return impl_.halfedges[static_cast<std::size_t>(h)]; }
  double d(int v) const { return d_[static_cast<std::size_t>(v)]; }

  double position(int h) const { return impl_.position[static_cast<std::size_t>(h)]; }

  /// Every kPollPeriod pops: the fraction of the vertices reached so far, below 1.
  void poll() {
    countdown_ = kPollPeriod;
    const double n = std::max(1.0, static_cast<double>(d_.size()));
    report(std::min(kBeforeDone, static_cast<double>(reached_) / n));
  }

  /// d(v) = min(d(v), value) for a path whose last piece arrives from the direction at angular
  /// position direction() around v (ExactLayout::position), recorded for pseudo-sources.
  template <class Direction>
  void relax(int v, double value, const Direction& direction) {
    double& current = d_[static_cast<std::size_t>(v)];
    if (!(value < current)) return;
    if (current == kInf) ++reached_;
    current = value;
    if (impl_.pseudo[static_cast<std::size_t>(v)] && value <= radius_) {
      incoming_[static_cast<std::size_t>(v)] = direction();
      queue_.push({value, -1 - v});
    }
  }

  /// Queues the window (sx, sy, sigma, line as in Window) on [b0, b1] of halfedge h, less the
  /// parts where windows stored on the edge are at most as long.
  void push(int h, double b0, double b1, double sx, double sy, double sigma, bool line = false) {
    const Halfedge& e = he(h);
    if (e.apex < 0 || !(line ? sy > 0.0 : sy < 0.0) || !(b1 - b0 > kMinWidth * e.length)) return;
    if (head_[static_cast<std::size_t>(h / 2)] == kReleased) return;  // would be wholly trimmed
    Window w;
    w.b0 = b0;
    w.b1 = b1;
    w.sx = sx;
    w.sy = sy;
    w.sigma = sigma;
    w.halfedge = h;
    w.line = line;
    // One pass over the edge's stored windows, one root finding per pair: w gives way where an
    // older window is at most as long (MMP's trimming; the newer one yields, so that two equal
    // windows never erase each other), and an older one gives way where w is shorter: it shrinks
    // at an end, or goes entirely (a queued one is then skipped when popped). Where w is shorter
    // but itself gives way to a third window, or is not queued (beyond the radius, or its edge's
    // ends reach it more cheaply), that is shorter still, so the lower envelope is kept.
    const detail::EdgeWindow g = even_frame(w);
    pieces_.assign(1, {g.b0, g.b1});
    detail::Order order;
    for (int* link = &head_[static_cast<std::size_t>(h / 2)]; *link >= 0 && !pieces_.empty();) {
      Stored& old = store_[*link];
      detail::EdgeWindow& o = old.geometry;
      if (!(std::min(o.b1, g.b1) > std::max(o.b0, g.b0))) {  // most of the list: apart
        link = &old.next;
        continue;
      }
      detail::compare(g, o, g.b0, g.b1, order);
      for (int k = 0; k < order.n_covered; ++k)
        detail::subtract(pieces_, order.covered[static_cast<std::size_t>(k)]);
      const auto& shorter = order.shorter;
      if (order.n_shorter == 1 && shorter[0].lo <= o.b0 && shorter[0].hi >= o.b1) {
        old.kill();
        *link = old.next;
        continue;
      }
      for (int k = 0; k < order.n_shorter; ++k) {
        const detail::Interval& c = shorter[static_cast<std::size_t>(k)];
        if (c.lo <= o.b0)
          o.b0 = std::max(o.b0, c.hi);
        else if (c.hi >= o.b1)
          o.b1 = std::min(o.b1, c.lo);
      }
      link = &old.next;
    }
    const double L = e.length;
    for (const detail::Interval& piece : pieces_) {  // queue() leaves pieces_ alone
      if (!(piece.hi - piece.lo > kMinWidth * L)) continue;
      Window part = w;
      part.b0 = h % 2 == 0 ? piece.lo : L - piece.hi;
      part.b1 = h % 2 == 0 ? piece.hi : L - piece.lo;
      if (pieces_.size() == 1 && piece.lo == g.b0 && piece.hi == g.b1) part.b0 = b0, part.b1 = b1;
      queue(part);
    }
  }

  /// Queues w unless it lies beyond the radius or its edge's ends reach all of it more cheaply,
  /// and stores it as a witness for later windows on its edge (push() has trimmed both).
  void queue(Window w) {
    const Halfedge& e = he(w.halfedge);
    w.key = w.line ? std::min(w.at(w.b0), w.at(w.b1))
                   : w.sigma + norm(std::clamp(w.sx, w.b0, w.b1) - w.sx, w.sy);
    if (w.key > radius_ || dominated(w, e.length, d(e.from), d(e.to))) return;
    const auto edge = static_cast<std::size_t>(w.halfedge / 2);
    const detail::EdgeWindow g = even_frame(w);
    w.stored = store_.push_back({g, head_[edge], w.halfedge});
    head_[edge] = w.stored;
    queue_.push({w.key, w.stored});
    if (releasing_) {
      // Distances along an edge are convex in the position: the largest is at an end.
      const double highest = std::max(w.at(w.b0), w.at(w.b1));
      if (highest > edge_max_[edge]) {
        edge_max_[edge] = highest;
        schedule_release(static_cast<int>(edge), highest);
      }
    }
  }

  /// Packs the windows in use at the front of the store in their order of creation, renumbering the
  /// edge lists and the queue (queued windows that were replaced are dropped: they would be
  /// skipped). Reusing released slots in place would scatter each edge's list over the store;
  /// this keeps windows created together side by side, as without releasing.
  void compact() {
    peak_ = std::max(peak_, store_.size());
    renumbered_.assign(static_cast<std::size_t>(store_.size()), -1);
    for (const int first : head_)
      for (int i = first; i >= 0; i = store_[i].next) renumbered_[static_cast<std::size_t>(i)] = 0;
    // In place: slot k <= i, so nothing is overwritten before it is moved; the blocks stay.
    int kept = 0;
    for (int i = 0; i < store_.size(); ++i)
      if (renumbered_[static_cast<std::size_t>(i)] == 0) {
        if (kept != i) store_[kept] = store_[i];
        renumbered_[static_cast<std::size_t>(i)] = kept++;
      }
    store_.truncate(kept);
    const auto to = [&](int i) { return i < 0 ? i : renumbered_[static_cast<std::size_t>(i)]; };
    for (int i = 0; i < kept; ++i) store_[i].next = to(store_[i].next);
    for (int& first : head_) first = to(first);
    queue_.remap(to);
  }

  /// Queues edge e to be looked at once every key still to come exceeds `value`.
  void schedule_release(int e, double value) {
    const double at = value * (1.0 + kReleaseMargin) / queue_.width();
    if (!(at < 1e15)) return;  // beyond any bucket: never released
    const auto bucket = static_cast<std::size_t>(at) + kReleaseDelay;
    std::size_t& due = edge_due_[static_cast<std::size_t>(e)];
    if (bucket == due) return;  // already queued for that bucket
    due = bucket;
    release_.push(bucket, e);
  }

  /// Releases edge e's windows if no window can reach any point of it more cheaply any more:
  /// every key still to come is at least `threshold`, above every stored window on the edge;
  /// where the stored windows leave a gap, the paths along the edge from its ends must be at
  /// most `threshold` (then queue() would drop the part of a later window there as dominated).
  /// A later window would thus be trimmed to nothing, as push() now does at once.
  void try_release(int e, std::size_t bucket) {
    const auto edge = static_cast<std::size_t>(e);
    if (head_[edge] == kReleased || edge_due_[edge] > bucket) return;  // done, or rescheduled
    edge_due_[edge] = 0;  // not queued any more: a reschedule below queues it again
    const double threshold = static_cast<double>(bucket) * queue_.width() * (1.0 - kReleaseMargin);
    if (!(edge_max_[edge] < threshold)) return schedule_release(e, edge_max_[edge]);
    const Halfedge& even = he(2 * e);
    const double L = even.length, d0 = d(even.from), d1 = d(even.to);
    covered_.clear();
    for (int i = head_[edge]; i >= 0; i = store_[i].next)
      covered_.push_back({store_[i].geometry.b0, store_[i].geometry.b1});
    std::sort(covered_.begin(), covered_.end(),
              [](const detail::Interval& a, const detail::Interval& b) { return a.lo < b.lo; });
    // The largest end-path bound min(d0 + x, d1 + L − x) over the gaps.
    const auto bound = [&](double lo, double hi) {
      const double meet = 0.5 * (d1 + L - d0);
      if (meet <= lo) return d1 + (L - lo);
      if (meet >= hi) return d0 + hi;
      return d0 + meet;
    };
    double needed = -kInf, at = 0.0;
    for (const detail::Interval& c : covered_) {
      if (c.lo > at) needed = std::max(needed, bound(at, c.lo));
      at = std::max(at, c.hi);
    }
    if (at < L) needed = std::max(needed, bound(at, L));
    if (!(needed <= threshold)) {
      if (std::isfinite(needed)) schedule_release(e, needed);
      return;
    }
    for (int i = head_[edge]; i >= 0;) {
      const int next = store_[i].next;
      store_.release(i);
      i = next;
    }
    head_[edge] = kReleased;
  }

  /// Stored window `id` in the frame of its own halfedge.
  Window stored_window(int id) const {
    const Stored& s = store_[id];
    const detail::EdgeWindow& g = s.geometry;
    Window w;
    w.halfedge = s.halfedge;
    w.stored = id;
    w.line = g.line();
    w.sy = -g.sy;  // a point window's source below the edge, or a line window's sine
    if (s.halfedge % 2 == 0) {
      w.b0 = g.b0;
      w.b1 = g.b1;
      w.sx = g.sx;
      w.sigma = g.sigma;
    } else {
      const double L = he(s.halfedge).length;
      w.b0 = L - g.b1;
      w.b1 = L - g.b0;
      w.sx = g.line() ? -g.sx : L - g.sx;
      w.sigma = g.line() ? g.sigma + g.sx * L : g.sigma;
    }
    return w;
  }

  /// w in the frame of the even halfedge of its edge.
  detail::EdgeWindow even_frame(const Window& w) const {
    const double L = he(w.halfedge).length;
    if (w.line) {
      if (w.halfedge % 2 == 0) return {w.b0, w.b1, w.sx, -w.sy, w.sigma};
      return {L - w.b1, L - w.b0, -w.sx, -w.sy, w.sigma + w.sx * L};
    }
    if (w.halfedge % 2 == 0) return {w.b0, w.b1, w.sx, -w.sy, w.sigma};
    return {L - w.b1, L - w.b0, L - w.sx, -w.sy, w.sigma};
  }

  /// pieces_ = the parts of w's interval (in w's frame) where no stored window from `first`
  /// up to (not including) `last` is at most as long.
  void trim(const Window& w, int first, int last) {
    const double L = he(w.halfedge).length;
    const bool odd = w.halfedge % 2 != 0;
    const detail::EdgeWindow g = even_frame(w);
    pieces_.assign(1, {g.b0, g.b1});
    std::array<detail::Interval, 2> covered;
    for (int i = first; i >= 0 && i != last && !pieces_.empty(); i = store_[i].next) {
      const detail::EdgeWindow& o = store_[i].geometry;
      if (!(std::min(o.b1, g.b1) > std::max(o.b0, g.b0))) continue;  // most of the list: apart
      const int n = detail::covered_parts(g, o, g.b0, g.b1, covered);
      for (int k = 0; k < n; ++k) detail::subtract(pieces_, covered[static_cast<std::size_t>(k)]);
    }
    if (odd)
      for (detail::Interval& p : pieces_) p = {L - p.hi, L - p.lo};
  }

  /// Whether a geodesic arriving at v from angular position `alpha` may leave through the corner
  /// [w0, w0 + corner]: only where it makes an angle of at least π on both sides (on the one side
  /// the surface has, at a boundary vertex). A slack keeps near-ties on the safe side.
  bool in_shadow(int v, double alpha, double w0, double corner) const {
    constexpr double slack = 1e-6;
    const double total = impl_.total_angle[static_cast<std::size_t>(v)], pi = std::numbers::pi;
    if (impl_.boundary[static_cast<std::size_t>(v)])
      return w0 <= alpha - pi + slack || w0 + corner >= alpha + pi - slack;
    const double start = alpha + pi - slack, length = total - 2.0 * pi + 2.0 * slack;
    double offset = std::fmod(w0 - start, total);
    if (offset < 0.0) offset += total;
    return offset <= length || offset + corner >= total;
  }

  /// Pseudo-source v at distance sigma: windows on the far side of the edges opposite v, all of
  /// them for a source vertex (`all`), else those in the shadow of the path that reached v.
  void emit(int v, double sigma, bool all) {
    const double alpha = incoming_[static_cast<std::size_t>(v)];
    const auto begin = static_cast<std::size_t>(impl_.out_offsets[static_cast<std::size_t>(v)]);
    const auto end = static_cast<std::size_t>(impl_.out_offsets[static_cast<std::size_t>(v) + 1]);
    for (std::size_t i = begin; i < end; ++i) {
      const Halfedge& h = he(impl_.out_halfedges[i]);
      const int out = impl_.out_halfedges[i];
      relax(h.to, sigma + h.length, [&] { return position(h.opposite); });
      if (h.apex < 0) continue;
      if (!all && !in_shadow(v, alpha, position(out), std::atan2(h.cy, h.cx))) continue;
      const Halfedge& g = he(h.next);  // opposite v in h's face; v is its apex
      push(g.opposite, 0.0, g.length, g.length - g.cx, -g.cy, sigma);
    }
  }

  /// A point source inside the face of halfedge g0, with barycentrics bary(vertex).
  template <class Bary>
  void seed_face(int g0, const Bary& bary) {
    for (int g = g0, k = 0; k < 3; ++k, g = he(g).next) {
      const Halfedge& e = he(g);
      const double by = bary(e.to), bz = bary(e.apex);
      const double px = by * e.length + bz * e.cx, py = bz * e.cy;
      relax(e.from, norm(px, py), [&] { return position(g) + std::atan2(py, px); });
      if (bz > 0.0) push(e.opposite, 0.0, e.length, e.length - px, -py, 0.0);
    }
  }

  /// Window w across its face: the apex it sees, and the child windows on the two far edges.
  /// A line window's rays are parallel, with direction (nx, ny) = (w.sx, w.sy).
  void propagate(const Window& w) {
    const Halfedge& e = he(w.halfedge);
    const double L = e.length, cx = e.cx, cy = e.cy, sx = w.sx, sy = w.sy;
    // The ray to C crosses the edge at xc; `straight` is the distance along it.
    const double xc = w.line ? cx - cy * sx / sy : sx + (cx - sx) * (-sy) / (cy - sy);
    const double straight = w.line ? w.sigma + sx * cx + sy * cy : w.sigma + norm(cx - sx, cy - sy);
    const bool visible = xc >= w.b0 && xc <= w.b1;
    // The direction C → (px, py) as an angular position around C, from C → A.
    const auto seen_from_apex = [&](double px, double py) {
      const double ax = -cx, ay = -cy, qx = px - cx, qy = py - cy;
      return position(e.prev) + std::atan2(std::abs(cross(ax, ay, qx, qy)), ax * qx + ay * qy);
    };
    if (visible) {
      relax(e.apex, straight,
            [&] { return w.line ? seen_from_apex(cx - sx, cy - sy) : seen_from_apex(sx, sy); });
    } else {
      const double p = xc < w.b0 ? w.b0 : w.b1;
      relax(e.apex, w.at(p) + norm(cx - p, cy), [&] { return seen_from_apex(p, 0.0); });
    }
    // One angle, one split: a window that reached the apex more cheaply through this edge along
    // the ray crossing at x1 blocks every ray of w that would cross that ray (the triangle
    // inequality at the crossing point makes w's path there longer; for a line window, the
    // distance to its line is 1-Lipschitz likewise).
    double lo = w.b0, hi = w.b1;  // the AC child takes rays in [lo, min(xc, ..)], CB in [.., hi]
    double ac_hi = std::min(xc, hi), cb_lo = std::max(xc, lo);
    double& best = best_apex_[static_cast<std::size_t>(w.halfedge)];
    if (visible && straight < best) {
      best = straight;
      best_x_[static_cast<std::size_t>(w.halfedge)] = xc;
    } else if (straight >= best) {
      const double x1 = best_x_[static_cast<std::size_t>(w.halfedge)];
      if (x1 < xc) ac_hi = std::min(ac_hi, x1);
      if (x1 > xc) cb_lo = std::max(cb_lo, x1);
    }
    if (ac_hi > lo) {  // child on edge A → C, frame origin A, axis along C
      const Halfedge& ca = he(e.prev);
      const double len = norm(cx, cy), ux = cx / len, uy = cy / len;
      // The fraction along A → C where the ray through (x, 0) meets it.
      const auto hit = [&](double x) {
        const double dx = w.line ? sx : x - sx, dy = w.line ? sy : -sy, den = cross(cx, cy, dx, dy);
        const double num = w.line ? x * dy : cross(sx, sy, dx, dy);
        return den > 0.0 ? std::clamp(num / den, 0.0, 1.0) : 1.0;
      };
      const double t0 = hit(lo), t1 = ac_hi == xc ? 1.0 : hit(ac_hi);
      if (w.line)
        push_line(ca.opposite, t0 * ca.length, t1 * ca.length, ux * sx + uy * sy,
                  cross(ux, uy, sx, sy), w.sigma);
      else
        push(ca.opposite, t0 * ca.length, t1 * ca.length, ux * sx + uy * sy, cross(ux, uy, sx, sy),
             w.sigma);
    }
    if (cb_lo < hi) {  // child on edge C → B, frame origin C, axis along B
      const Halfedge& bc = he(e.next);
      const double bx = L - cx, by = -cy, len = norm(bx, by), ux = bx / len, uy = by / len;
      const double qx = sx - cx, qy = sy - cy;  // S relative to C
      // The fraction along C → B where the ray through (x, 0) meets it.
      const auto hit = [&](double x) {
        const double dx = w.line ? sx : x - sx, dy = w.line ? sy : -sy, den = cross(bx, by, dx, dy);
        const double num = w.line ? cross(x - cx, -cy, dx, dy) : cross(qx, qy, dx, dy);
        return den > 0.0 ? std::clamp(num / den, 0.0, 1.0) : 0.0;
      };
      const double s0 = cb_lo == xc ? 0.0 : hit(cb_lo), s1 = hit(hi);
      if (w.line)
        push_line(bc.opposite, s0 * bc.length, s1 * bc.length, ux * sx + uy * sy,
                  cross(ux, uy, sx, sy), w.sigma + sx * cx + sy * cy);
      else
        push(bc.opposite, s0 * bc.length, s1 * bc.length, ux * qx + uy * qy, cross(ux, uy, qx, qy),
             w.sigma);
    }
  }

  /// A line window with ray direction (nx, ny), renormalized against drift over many faces.
  void push_line(int h, double b0, double b1, double nx, double ny, double sigma) {
    const double n = norm(nx, ny);
    push(h, b0, b1, nx / n, ny / n, sigma, true);
  }

  const Mesh& mesh_;
  const ExactLayout& impl_;
  double radius_;
  std::vector<double>&d_, &emitted_, &incoming_, &best_apex_, &best_x_;
  std::vector<int>& head_;
  BucketQueue& queue_;
  BlockStore<Stored>& store_;
  std::vector<detail::Interval>&pieces_, &popped_;
  std::vector<double>& edge_max_;
  std::vector<std::size_t>& edge_due_;
  detail::ReleaseQueue& release_;
  bool releasing_;
  std::vector<detail::Interval> covered_;
  std::vector<int> renumbered_;
  int peak_ = 0;
  const Progress* progress_;
  unsigned countdown_ = kPollPeriod;
  int reached_ = 0;  ///< vertices whose distance is finite
};

}  // namespace

struct ExactSolver::Impl {
  std::shared_ptr<const ExactLayout> layout;
  WorkspacePool workspaces;
};

ExactSolver::ExactSolver(const Mesh& mesh, ExactOptions options)
    : GeodesicSolver(mesh), impl_(std::make_shared<Impl>()) {
  if (!(options.max_radius > 0.0))
    throw InvalidArgument("exact: max_radius must be > 0, got " +
                          std::to_string(options.max_radius));
  auto shared = std::make_shared<ExactLayout>();
  ExactLayout& layout = *shared;
  layout.options = options;
  const TriMesh& m = mesh.halfedges();
  const auto n_he = static_cast<std::size_t>(m.n_halfedges());
  layout.halfedges.resize(n_he);
  std::vector<double> angle(static_cast<std::size_t>(mesh.n_vertices()), 0.0);
  const auto point = [&](int v) { return Eigen::Vector3d(mesh.V().row(v).transpose()); };
  for (const auto heh : m.halfedges()) {
    Halfedge& h = layout.halfedges[static_cast<std::size_t>(heh.idx())];
    h.from = m.from_vertex_handle(heh).idx();
    h.to = m.to_vertex_handle(heh).idx();
    h.next = m.next_halfedge_handle(heh).idx();
    h.prev = m.prev_halfedge_handle(heh).idx();
    h.opposite = m.opposite_halfedge_handle(heh).idx();
    const Eigen::Vector3d a = point(h.from), edge = point(h.to) - a;
    h.length = edge.norm();
    if (m.is_boundary(heh)) continue;
    h.apex = m.to_vertex_handle(m.next_halfedge_handle(heh)).idx();
    const Eigen::Vector3d u = edge / h.length, c = point(h.apex) - a;
    h.cx = c.dot(u);
    h.cy = c.cross(u).norm();
    // The corner angle at `from` between this edge and the edge to the apex.
    angle[static_cast<std::size_t>(h.from)] += std::atan2(edge.cross(c).norm(), edge.dot(c));
  }
  layout.pseudo.assign(angle.size(), 0);
  layout.boundary.assign(angle.size(), 0);
  layout.position.assign(n_he, 0.0);
  for (const auto vh : m.vertices()) {
    if (m.is_isolated(vh)) continue;
    layout.boundary[static_cast<std::size_t>(vh.idx())] = m.is_boundary(vh);
    // Counter-clockwise from the edge after the boundary gap (or any edge), adding corners.
    auto start = m.halfedge_handle(vh);
    if (m.is_boundary(vh)) {
      while (!m.is_boundary(start)) start = m.ccw_rotated_halfedge_handle(start);
      start = m.ccw_rotated_halfedge_handle(start);
    }
    double at = 0.0;
    for (auto heh = start;;) {
      layout.position[static_cast<std::size_t>(heh.idx())] = at;
      if (m.is_boundary(heh)) break;
      const Halfedge& h = layout.halfedges[static_cast<std::size_t>(heh.idx())];
      at += std::atan2(h.cy, h.cx);
      heh = m.ccw_rotated_halfedge_handle(heh);
      if (heh == start) break;
    }
  }
  layout.out_offsets.assign(angle.size() + 1, 0);
  for (const auto vh : m.vertices()) {
    const auto v = static_cast<std::size_t>(vh.idx());
    const double full = m.is_boundary(vh) ? std::numbers::pi : 2.0 * std::numbers::pi;
    layout.pseudo[v] = !m.is_isolated(vh) && angle[v] > full + kAngleSlack;
  }
  for (const Halfedge& h : layout.halfedges)
    ++layout.out_offsets[static_cast<std::size_t>(h.from) + 1];
  for (std::size_t v = 0; v < angle.size(); ++v) layout.out_offsets[v + 1] += layout.out_offsets[v];
  layout.out_halfedges.resize(n_he);
  std::vector<int> fill(layout.out_offsets.begin(), layout.out_offsets.end() - 1);
  for (std::size_t i = 0; i < n_he; ++i) {
    const auto from = static_cast<std::size_t>(layout.halfedges[i].from);
    layout.out_halfedges[static_cast<std::size_t>(fill[from]++)] = static_cast<int>(i);
  }
  layout.total_angle = std::move(angle);
  layout.face_halfedge.resize(static_cast<std::size_t>(mesh.n_faces()));
  layout.face_of.assign(n_he, -1);
  for (const auto fh : m.faces()) {
    // Start at the halfedge leaving corner 0 of F(), so corners and halfedges line up.
    auto heh = m.halfedge_handle(fh);
    while (m.from_vertex_handle(heh).idx() != mesh.F()(fh.idx(), 0))
      heh = m.next_halfedge_handle(heh);
    layout.face_halfedge[static_cast<std::size_t>(fh.idx())] = heh.idx();
    for (const auto g : m.fh_range(fh))
      layout.face_of[static_cast<std::size_t>(g.idx())] = fh.idx();
  }
  double total_length = 0.0;
  for (const Halfedge& h : layout.halfedges) total_length += h.length;
  const double mean = total_length / static_cast<double>(std::max<std::size_t>(n_he, 1));
  layout.bucket_width = mean > 0.0 ? 0.25 * mean : 1.0;
  impl_->layout = std::move(shared);
}

ExactSolver::~ExactSolver() = default;

const ExactOptions& ExactSolver::options() const {
  return impl_->layout->options;
}

namespace {

/// Seeds every piece of the source (vertices, points, segments inside faces) and runs.
const std::vector<double>& propagate(Propagation& propagation, const Mesh& mesh,
                                     const Source& source) {
  validate(source, mesh);
  propagation.report(0.0);
  for (const SourceSegment& piece : source_segments(mesh, source)) {
    if (piece.a_bary == piece.b_bary)
      propagation.seed_end(piece.face, piece.a_bary);
    else
      propagation.seed_segment(piece.face, piece.a_bary, piece.b_bary);
  }
  return propagation.run();
}

DistanceField to_field(const std::vector<double>& d) {
  DistanceField field;
  field.method = Method::exact;
  field.values = Eigen::Map<const Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size()));
  return field;
}

}  // namespace

DistanceField ExactSolver::solve(const Source& source) const {
  SolveStats stats;
  return solve(source, stats);
}

DistanceField ExactSolver::solve(const Source& source, const Progress& progress) const {
  SolveStats stats;
  return solve(source, stats, progress);
}

DistanceField ExactSolver::solve(const Source& source, SolveStats& stats,
                                 const Progress& progress) const {
  Lease workspace(impl_->workspaces);
  const bool release = mesh().n_vertices() >= impl_->layout->options.release_windows_from;
  Propagation propagation(mesh(), *impl_->layout, *workspace, release, progress);
  DistanceField field = to_field(propagate(propagation, mesh(), source));
  stats.peak_windows = propagation.peak_windows();
  stats.final_windows = propagation.stored_windows();
  propagation.report(1.0);
  return field;
}

double ExactSolver::estimated_field_bytes(int n_vertices) {
  const double n = std::max(n_vertices, 0);
  return 0.5 * n * std::sqrt(n) * static_cast<double>(sizeof(Stored));
}

ExactField ExactSolver::solve_field(const Source& source, const Progress& progress) const {
  Lease workspace(impl_->workspaces);
  Propagation propagation(mesh(), *impl_->layout, *workspace, false, progress);
  ExactField result;
  result.vertices_ = to_field(propagate(propagation, mesh(), source));
  auto data = std::make_shared<detail::ExactFieldData>();
  data->layout = impl_->layout;
  data->vertex_distance = result.vertices_.values;
  propagation.windows(data->window_offsets, data->windows);
  for (const SourceSegment& piece : source_segments(mesh(), source))
    for (const detail::FacePiece& p :
         detail::faces_holding(*impl_->layout, {piece.face, piece.a_bary, piece.b_bary}))
      data->pieces.push_back(p);
  std::sort(data->pieces.begin(), data->pieces.end(),
            [](const auto& x, const auto& y) { return x.face < y.face; });
  result.data_ = std::move(data);
  propagation.report(1.0);
  return result;
}

}  // namespace gics
