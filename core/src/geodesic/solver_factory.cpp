// SPDX-License-Identifier: MIT
// make_solver() lives apart from geodesic.cpp so that linking one solver does not pull in all.
#include "gics/core/geodesic/dijkstra_solver.h"
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/geodesic/fmm_solver.h"
#include "gics/core/geodesic/geodesic.h"
#include "gics/core/geodesic/heat_solver.h"
#include "gics/core/support/error.h"

namespace gics {

std::unique_ptr<GeodesicSolver> make_solver(const Mesh& mesh, Method method) {
  switch (method) {
    case Method::heat:
      return std::make_unique<HeatSolver>(mesh);
    case Method::fmm:
      return std::make_unique<FmmSolver>(mesh);
    case Method::dijkstra:
      return std::make_unique<DijkstraSolver>(mesh);
    case Method::exact:
      return std::make_unique<ExactSolver>(mesh);
  }
  throw InvalidArgument("unknown geodesic method");
}

DistanceField geodesic_distance(const Mesh& mesh, const Source& source, Method method) {
  return make_solver(mesh, method)->solve(source);
}

}  // namespace gics
