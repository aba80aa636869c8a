// SPDX-License-Identifier: MIT
// Evaluation results as dicts of numpy arrays, and the options of the evaluation functions,
// shared by the bindings of evaluate() and of its distributed parts.
#pragma once

#include "bindings.h"

#include "gics/core/evaluation/evaluation.h"

#include <cstdint>

namespace gics::python {

EvaluationOptions evaluation_options(int cmc_ranks, int negatives, double negative_min_distance,
                                     std::uint64_t seed, double princeton_max,
                                     double princeton_step, int threads);

/// {"queries", "target_vertices", "plain": {"cmc", "roc", "princeton"}, "symmetric" or None}.
py::dict evaluation_dict(const EvaluationResult& r);

}  // namespace gics::python
