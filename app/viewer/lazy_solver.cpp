// SPDX-License-Identifier: MIT
#include "lazy_solver.h"

namespace gics::viewer {

const GeodesicSolver& LazySolver::built() const {
  std::call_once(once_, [this] { solver_ = make_solver(mesh(), method_); });
  return *solver_;
}

DistanceField LazySolver::solve(const Source& source) const {
  return built().solve(source);
}

DistanceField LazySolver::solve(const Source& source, const Progress& progress) const {
  return built().solve(source, progress);
}

void LazySolver::solve_many(std::span<const Source> sources, const FieldSink& sink,
                            const SolveManyOptions& options) const {
  built().solve_many(sources, sink, options);
}

std::shared_ptr<const GeodesicSolver> viewer_solver(const Mesh& mesh, Method method) {
  if (method == Method::heat) return std::make_shared<const LazySolver>(mesh, method);
  return std::shared_ptr<const GeodesicSolver>(make_solver(mesh, method));
}

}  // namespace gics::viewer
