// SPDX-License-Identifier: MIT
// The viewer's seam to the app logic shared with `gics render` (gics/app/source_view.h): the
// source's field, signature, isocontours and markers; best-match markers; plot series.
#pragma once

#include "viewer_state.h"

namespace gics::viewer {

/// Solves the source on `mesh` and derives what the viewer shows for it (shape id and label
/// left to the caller). Throws gics::Error on a source the solver refuses.
SourceState compute_source_state(const Mesh& mesh, const GeodesicSolver& solver,
                                 const Source& source, const ViewerParams& params);

/// Markers at the k vertices of smallest finite distance.
std::vector<render::Marker> best_matches(const Mesh& mesh, const Eigen::VectorXd& distances, int k,
                                         const render::Rgba& color);

/// A signature as a plot series (length over radius), its split/merge events marked.
render::PlotSeries plot_series(const Signature& signature, const std::string& name,
                               const render::Rgba& color);

}  // namespace gics::viewer
