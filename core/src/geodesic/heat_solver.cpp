// SPDX-License-Identifier: MIT
// Heat method (Crane, Weischedel, Wardetzky 2013) on the intrinsic Delaunay triangulation.
//
// Linear algebra. The systems are factored once with CHOLMOD, sharing one symbolic analysis
// (AMD ordering, or METIS when it fills less; simplicial numeric factorization unless the fill
// is 3-D-like, see SparseCholesky::kSupernodalSwitch), and then solved by SparseCholesky's
// simplicial kernels. Measured with bench/heat_bench (BM_Backend*, one solve of man_6890's heat
// system per right-hand side, 2-core AMD EPYC 2.1 GHz, Release, shared machine): Eigen
// SimplicialLDLT 0.19 ms (1 column) and 0.23 ms/column (16); CHOLMOD supernodal cholmod_solve with
// Debian's netlib BLAS 0.28 and 0.23 ms; SparseCholesky 0.12 and 0.053 ms. It is also the only one
// of the three that treats every column of a block exactly like a lone column, which the
// bit-identity of solve_many() and solve() requires.
//
// Regularization. L is singular (constants per component). The Poisson system pins one vertex
// per connected component: its row and column become diagonal with φ = 0 there, which turns L
// into an SPD matrix without perturbing the other equations (the divergence sums to zero on a
// component, so the dropped equation holds anyway); the per-component shift then moves φ to 0
// on the source. Vertices no face uses get a unit diagonal in both systems and +infinity.
//
// Everything after the factorization runs in the factor's permuted vertex numbering, so no
// permutation is applied between the steps of a solve.
#include "gics/core/geodesic/heat_solver.h"

#include "support/parallel_batches.h"

#include "gics/core/geodesic/cholesky.h"
#include "gics/core/geodesic/intrinsic_delaunay.h"
#include "gics/core/geodesic/laplacian.h"
#include "gics/core/support/error.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace gics {
namespace {

constexpr int max_batch = 64;

/// A face's corners and the gradients of their hat functions, in the face's own plane layout.
struct FaceOperator {
  std::array<int, 3> v{};
  std::array<double, 3> gx{}, gy{};
  double area = 0.0;
};

FaceOperator face_operator(const Eigen::Vector3d& l, const std::array<int, 3>& v) {
  FaceOperator op;
  op.v = v;
  op.area = triangle_area(l[0], l[1], l[2]);
  // Corner 0 at the origin, corner 1 on the x axis, corner 2 above it.
  const std::array<Eigen::Vector2d, 3> p = {
      Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(l[2], 0.0),
      Eigen::Vector2d((l[1] * l[1] + l[2] * l[2] - l[0] * l[0]) / (2.0 * l[2]),
                      2.0 * op.area / l[2])};
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector2d e =
        p[static_cast<size_t>((c + 2) % 3)] - p[static_cast<size_t>((c + 1) % 3)];
    op.gx[static_cast<size_t>(c)] = -e.y() / (2.0 * op.area);
    op.gy[static_cast<size_t>(c)] = e.x() / (2.0 * op.area);
  }
  return op;
}

/// Connected components of the faces' corners; -1 for vertices no face uses.
std::vector<int> vertex_components(const EdgeLengthMesh& mesh, int& count) {
  std::vector<int> parent(static_cast<size_t>(mesh.n_vertices));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[static_cast<size_t>(x)] != x)
      x = parent[static_cast<size_t>(x)] =
          parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    return x;
  };
  std::vector<char> used(static_cast<size_t>(mesh.n_vertices), 0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      used[static_cast<size_t>(mesh.F(f, k))] = 1;
      const int a = find(mesh.F(f, k)), b = find(mesh.F(f, (k + 1) % 3));
      if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
    }
  std::vector<int> component(static_cast<size_t>(mesh.n_vertices), -1);
  std::vector<int> label(static_cast<size_t>(mesh.n_vertices), -1);
  count = 0;
  for (int v = 0; v < mesh.n_vertices; ++v) {
    if (!used[static_cast<size_t>(v)]) continue;
    int& l = label[static_cast<size_t>(find(v))];
    if (l < 0) l = count++;
    component[static_cast<size_t>(v)] = l;
  }
  return component;
}

/// Keeps the diagonal and drops every off-diagonal entry in the rows and columns of `fixed`,
/// setting the diagonal of those rows to `diagonal` (or keeping it when diagonal is NaN).
Eigen::SparseMatrix<double> fix_rows(Eigen::SparseMatrix<double> A, const std::vector<char>& fixed,
                                     double diagonal) {
  A.prune([&](Eigen::Index r, Eigen::Index c, double) {
    return r == c || !(fixed[static_cast<size_t>(r)] || fixed[static_cast<size_t>(c)]);
  });
  if (!std::isnan(diagonal))
    for (Eigen::Index v = 0; v < A.rows(); ++v)
      if (fixed[static_cast<size_t>(v)]) A.coeffRef(v, v) = diagonal;
  return A;
}

/// A source as the solver consumes it: heat masses on vertices, and the points where φ is
/// evaluated for the shift (both in permuted vertex ids).
struct Stencil {
  std::vector<std::pair<int, double>> mass;
  struct Sample {
    std::array<int, 3> v{};
    Eigen::Vector3d bary;
  };
  std::vector<Sample> samples;
};

/// Scratch blocks of one batch, reused across solves of one thread.
struct Workspace {
  std::vector<double> u, u_dirichlet, b, shift;
  void reserve(size_t n, size_t k, size_t components, bool dirichlet) {
    u.resize(n * k);
    b.resize(n * k);
    if (dirichlet) u_dirichlet.resize(n * k);
    shift.resize(components);
  }
};

}  // namespace

struct HeatSolver::Impl {
  HeatOptions options;
  int n = 0;
  double h = 0.0;
  long long flips = 0;
  std::vector<int> perm, inv_perm;  // perm[i]: original id of permuted vertex i
  std::vector<FaceOperator> faces;  // corners in permuted ids
  std::vector<int> component;       // per permuted vertex, -1 when unused
  int n_components = 0;
  std::vector<int> pinned;    // permuted vertex fixed to 0 in each component's Poisson system
  std::vector<int> boundary;  // permuted boundary vertices (averaged boundary only)
  std::unique_ptr<SparseCholesky> heat, heat_dirichlet, poisson;

  Stencil stencil(const Mesh& mesh, const Source& source) const;
  void solve_batch(const Stencil* stencils, int k, Workspace& ws, DistanceField* out) const;
};

Stencil HeatSolver::Impl::stencil(const Mesh& mesh, const Source& source) const {
  Stencil s;
  for (const SourceSegment& seg : source_segments(mesh, source)) {
    std::array<int, 3> v{};
    for (int c = 0; c < 3; ++c)
      v[static_cast<size_t>(c)] = inv_perm[static_cast<size_t>(mesh.F()(seg.face, c))];
    Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c) {
      pa += seg.a_bary[c] * mesh.V().row(mesh.F()(seg.face, c)).transpose();
      pb += seg.b_bary[c] * mesh.V().row(mesh.F()(seg.face, c)).transpose();
    }
    const double length = (pb - pa).norm();
    const Eigen::Vector3d w =
        length > 0.0 ? Eigen::Vector3d((length / h) * 0.5 * (seg.a_bary + seg.b_bary)) : seg.a_bary;
    for (int c = 0; c < 3; ++c)
      if (w[c] != 0.0) s.mass.emplace_back(v[static_cast<size_t>(c)], w[c]);
    s.samples.push_back({v, seg.a_bary});
    if (length > 0.0) s.samples.push_back({v, seg.b_bary});
  }
  return s;
}

void HeatSolver::Impl::solve_batch(const Stencil* stencils, int k, Workspace& ws,
                                   DistanceField* out) const {
  const auto nk = static_cast<size_t>(n) * static_cast<size_t>(k);
  const bool dirichlet = heat_dirichlet != nullptr;
  ws.reserve(static_cast<size_t>(n), static_cast<size_t>(k), static_cast<size_t>(n_components),
             dirichlet);
  double* u = ws.u.data();
  double* b = ws.b.data();
  std::fill_n(u, nk, 0.0);
  for (int r = 0; r < k; ++r)
    for (const auto& [v, w] : stencils[r].mass) u[static_cast<size_t>(v) * k + r] += w;

  // Heat step, optionally averaging Neumann and Dirichlet solutions.
  if (dirichlet) {
    double* ud = ws.u_dirichlet.data();
    std::copy_n(u, nk, ud);
    for (const int v : boundary) std::fill_n(ud + static_cast<size_t>(v) * k, k, 0.0);
    heat_dirichlet->solve_permuted(ud, k, k);
    heat->solve_permuted(u, k, k);
    for (size_t i = 0; i < nk; ++i) u[i] = 0.5 * (u[i] + ud[i]);
  } else {
    heat->solve_permuted(u, k, k);
  }

  // X = −∇u/|∇u| per face, and b = Gᵀ A X, the (negated) integrated divergence, in loops over
  // the batch's columns that GCC vectorizes (every column still gets a lone column's operations):
  // the square root is Eigen's, as std::sqrt may set errno, a call that kept the loop scalar;
  // the division runs on every lane and |∇u| = 0 then selects 0, as a guarded division (or a
  // guarded load) is not vectorized.
  std::fill_n(b, nk, 0.0);
  std::array<double, max_batch> gx{}, gy{}, norm{}, quotient{};
  Eigen::Map<Eigen::ArrayXd> norms(norm.data(), k), quotients(quotient.data(), k);
  constexpr double tiniest = std::numeric_limits<double>::denorm_min();
  for (const FaceOperator& f : faces) {
    const double* u0 = u + static_cast<size_t>(f.v[0]) * k;
    const double* u1 = u + static_cast<size_t>(f.v[1]) * k;
    const double* u2 = u + static_cast<size_t>(f.v[2]) * k;
    for (int r = 0; r < k; ++r) {
      gx[r] = u0[r] * f.gx[0] + u1[r] * f.gx[1] + u2[r] * f.gx[2];
      gy[r] = u0[r] * f.gy[0] + u1[r] * f.gy[1] + u2[r] * f.gy[2];
      norm[r] = gx[r] * gx[r] + gy[r] * gy[r];  // squared until the next line
    }
    norms = norms.sqrt();
    // Any positive norm is at least the tiniest double, so only the unused lanes change.
    quotients = -f.area / norms.max(tiniest);
    double* b0 = b + static_cast<size_t>(f.v[0]) * k;
    double* b1 = b + static_cast<size_t>(f.v[1]) * k;
    double* b2 = b + static_cast<size_t>(f.v[2]) * k;
    for (int r = 0; r < k; ++r) {
      const double length = norm[r], q = quotient[r];  // both loaded on every lane
      const double s = length > 0.0 ? q : 0.0;
      const double xx = s * gx[r], xy = s * gy[r];
      b0[r] += f.gx[0] * xx + f.gy[0] * xy;
      b1[r] += f.gx[1] * xx + f.gy[1] * xy;
      b2[r] += f.gx[2] * xx + f.gy[2] * xy;
    }
  }
  for (const int v : pinned) std::fill_n(b + static_cast<size_t>(v) * k, k, 0.0);
  poisson->solve_permuted(b, k, k);

  // Shift each component to 0 at its nearest source point; untouched components are unreachable.
  constexpr double infinity = std::numeric_limits<double>::infinity();
  double* shift = ws.shift.data();
  for (int r = 0; r < k; ++r) {
    std::fill_n(shift, n_components, infinity);
    for (const Stencil::Sample& p : stencils[r].samples) {
      const double phi = p.bary[0] * b[static_cast<size_t>(p.v[0]) * k + r] +
                         p.bary[1] * b[static_cast<size_t>(p.v[1]) * k + r] +
                         p.bary[2] * b[static_cast<size_t>(p.v[2]) * k + r];
      double& m = shift[component[static_cast<size_t>(p.v[0])]];
      m = std::min(m, phi);
    }
    DistanceField& field = out[r];
    field.method = Method::heat;
    field.values.resize(n);
    for (int i = 0; i < n; ++i) {
      const int c = component[static_cast<size_t>(i)];
      const double m = c >= 0 ? shift[c] : infinity;
      field.values[perm[static_cast<size_t>(i)]] =
          m == infinity ? infinity : std::max(b[static_cast<size_t>(i) * k + r] - m, 0.0);
    }
  }
}

HeatSolver::HeatSolver(const Mesh& mesh, HeatOptions options)
    : GeodesicSolver(mesh), impl_(std::make_unique<Impl>()) {
  if (!(options.t_factor > 0.0) || !std::isfinite(options.t_factor))
    throw InvalidArgument("heat method: t_factor must be a positive finite number");
  if (options.batch_size < 1 || options.batch_size > max_batch)
    throw InvalidArgument("heat method: batch_size must be in 1.." + std::to_string(max_batch));
  Impl& s = *impl_;
  s.options = options;
  s.n = mesh.n_vertices();
  s.h = mesh.mean_edge_length();
  const auto n = static_cast<size_t>(s.n);

  EdgeLengthMesh tri;
  if (options.intrinsic_delaunay) {
    IntrinsicTriangulation idt = intrinsic_delaunay(mesh);
    s.flips = idt.flips;
    s.h = idt.edge_lengths.mean();  // h of the triangulation the operators live on
    tri = std::move(idt.triangles);
  } else {
    tri = edge_length_mesh(mesh);
  }
  const Eigen::SparseMatrix<double> L = cotan_laplacian(tri);
  const Eigen::VectorXd mass = lumped_mass(tri);
  const std::vector<int> component = vertex_components(tri, s.n_components);

  // Unit diagonal for vertices no face uses; one pinned vertex per component.
  std::vector<char> pinned(n, 0), seen(static_cast<size_t>(s.n_components), 0);
  std::vector<Eigen::Triplet<double>> heat_diag, unused_diag;
  for (int v = 0; v < s.n; ++v) {
    const int c = component[static_cast<size_t>(v)];
    if (c < 0) {
      unused_diag.emplace_back(v, v, 1.0);
      heat_diag.emplace_back(v, v, 1.0);
      continue;
    }
    heat_diag.emplace_back(v, v, mass[v]);
    if (!seen[static_cast<size_t>(c)])
      seen[static_cast<size_t>(c)] = pinned[static_cast<size_t>(v)] = 1;
  }
  Eigen::SparseMatrix<double> D(s.n, s.n), U(s.n, s.n);
  D.setFromTriplets(heat_diag.begin(), heat_diag.end());
  U.setFromTriplets(unused_diag.begin(), unused_diag.end());
  const double t = options.t_factor * s.h * s.h;
  const Eigen::SparseMatrix<double> heat_matrix = t * L + D;

  // The Poisson system and the Dirichlet heat system have the heat system's pattern less the
  // rows and columns fix_rows() makes diagonal: one symbolic analysis serves all three.
  const Eigen::SparseMatrix<double> poisson_matrix =
      fix_rows(L + U, pinned, std::numeric_limits<double>::quiet_NaN());
  std::vector<char> on_boundary(n, 0);
  if (options.boundary == HeatBoundary::averaged)
    for (const auto vh : mesh.halfedges().vertices())
      if (mesh.halfedges().is_boundary(vh)) on_boundary[static_cast<size_t>(vh.idx())] = 1;
  const bool dirichlet = std::find(on_boundary.begin(), on_boundary.end(), 1) != on_boundary.end();
  const Eigen::SparseMatrix<double> dirichlet_matrix =
      dirichlet ? fix_rows(heat_matrix, on_boundary, 1.0) : Eigen::SparseMatrix<double>();
  std::vector<const Eigen::SparseMatrix<double>*> systems = {&heat_matrix, &poisson_matrix};
  if (dirichlet) systems.push_back(&dirichlet_matrix);
  std::vector<SparseCholesky> factors = SparseCholesky::factor_all(systems);
  s.heat = std::make_unique<SparseCholesky>(std::move(factors[0]));
  s.poisson = std::make_unique<SparseCholesky>(std::move(factors[1]));
  if (dirichlet) s.heat_dirichlet = std::make_unique<SparseCholesky>(std::move(factors[2]));
  s.perm = s.heat->permutation();
  s.inv_perm.assign(n, -1);
  for (size_t i = 0; i < n; ++i) s.inv_perm[static_cast<size_t>(s.perm[i])] = static_cast<int>(i);
  for (int v = 0; v < s.n; ++v)
    if (on_boundary[static_cast<size_t>(v)])
      s.boundary.push_back(s.inv_perm[static_cast<size_t>(v)]);

  s.component.resize(n);
  for (size_t i = 0; i < n; ++i) {
    s.component[i] = component[static_cast<size_t>(s.perm[i])];
    if (pinned[static_cast<size_t>(s.perm[i])]) s.pinned.push_back(static_cast<int>(i));
  }
  // Faces in order of their first permuted corner (a stable counting sort): the gradient
  // pass then walks u and b roughly in memory order.
  const auto n_faces = static_cast<size_t>(tri.F.rows());
  std::vector<int> first_corner(n_faces), slot(n + 1, 0);
  for (size_t f = 0; f < n_faces; ++f) {
    const auto fi = static_cast<Eigen::Index>(f);
    first_corner[f] = std::min({s.inv_perm[static_cast<size_t>(tri.F(fi, 0))],
                                s.inv_perm[static_cast<size_t>(tri.F(fi, 1))],
                                s.inv_perm[static_cast<size_t>(tri.F(fi, 2))]});
    ++slot[static_cast<size_t>(first_corner[f]) + 1];
  }
  std::partial_sum(slot.begin(), slot.end(), slot.begin());
  s.faces.resize(n_faces);
  for (size_t f = 0; f < n_faces; ++f) {
    const auto fi = static_cast<Eigen::Index>(f);
    s.faces[static_cast<size_t>(slot[static_cast<size_t>(first_corner[f])]++)] = face_operator(
        tri.lengths.row(fi).transpose(), {s.inv_perm[static_cast<size_t>(tri.F(fi, 0))],
                                          s.inv_perm[static_cast<size_t>(tri.F(fi, 1))],
                                          s.inv_perm[static_cast<size_t>(tri.F(fi, 2))]});
  }
}

HeatSolver::~HeatSolver() = default;

const HeatOptions& HeatSolver::options() const {
  return impl_->options;
}

long long HeatSolver::intrinsic_flips() const {
  return impl_->flips;
}

DistanceField HeatSolver::solve(const Source& source) const {
  validate(source, mesh());
  const Stencil stencil = impl_->stencil(mesh(), source);
  thread_local Workspace workspace;
  DistanceField field;
  impl_->solve_batch(&stencil, 1, workspace, &field);
  return field;
}

void HeatSolver::solve_many(std::span<const Source> sources, const FieldSink& sink,
                            const SolveManyOptions& options) const {
  for (const Source& source : sources) validate(source, mesh());
  if (sources.empty()) return;
  const size_t count = sources.size();
  const int threads = detail::worker_count(options.threads);
  // Batches no wider than the option, and enough of them to keep every thread busy. The batch
  // width does not change any result.
  const size_t per_thread =
      (count + static_cast<size_t>(threads) - 1) / static_cast<size_t>(threads);
  const size_t batch =
      std::clamp<size_t>(per_thread, 1, static_cast<size_t>(impl_->options.batch_size));
  const size_t n_batches = (count + batch - 1) / batch;

  std::mutex mutex;  // serializes sink and progress
  std::atomic<bool> cancelled{false};
  size_t done = 0;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, n_batches, 1),
        [&](const tbb::blocked_range<size_t>& range) {
          Workspace workspace;
          for (size_t index = range.begin(); index != range.end(); ++index) {
            if (cancelled.load(std::memory_order_relaxed)) return;
            const size_t first = index * batch;
            const size_t k = std::min(batch, count - first);
            std::vector<Stencil> stencils;
            stencils.reserve(k);
            for (size_t i = 0; i < k; ++i)
              stencils.push_back(impl_->stencil(mesh(), sources[first + i]));
            std::vector<DistanceField> fields(k);
            impl_->solve_batch(stencils.data(), static_cast<int>(k), workspace, fields.data());
            const std::lock_guard lock(mutex);
            for (size_t i = 0; i < k; ++i) sink(first + i, std::move(fields[i]));
            done += k;
            if (options.progress &&
                !options.progress(static_cast<double>(done) / static_cast<double>(count)))
              cancelled = true;
          }
        },
        tbb::simple_partitioner());
  });
  if (cancelled) throw Cancelled();
}

}  // namespace gics
