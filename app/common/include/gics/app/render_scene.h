// SPDX-License-Identifier: MIT
// The scene `gics render`, `gics figure` and gics.render() draw: meshes upright in a grid, a
// source's field or descriptor-distance maps, legible isocontours, markers, the signature plot,
// cameras framed on the shapes and turned to the source. Shared so that they draw the same
// picture.
#pragma once

#include "gics/app/plot_export.h"
#include "gics/app/signature_flags.h"
#include "gics/app/work_limits.h"

#include "gics/core/support/progress.h"
#include "gics/render/scene.h"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace gics::app {

struct RenderSceneOptions {
  std::vector<std::string> meshes;
  std::vector<std::string> sources;
  std::vector<std::string> show;     ///< layers as given (empty: the defaults)
  std::vector<std::string> scalars;  ///< one .npy per mesh, or none
  SignatureFlags flags;
  std::string colormap = "viridis";
  std::string range;
  std::string up = "auto";      ///< +x … -z, or auto (render::guess_up_axis per mesh)
  std::string isolines = "14";  ///< a count of isocontours, or "all"
  float line_width = 2.0f;      ///< isocontour and isoline width in pixels at scale 1
  bool flat = false;
  int columns = 0;
  bool own_scale = false;
  int best = 1;
  std::string cache_dir;
  bool no_cache = false;
  std::string map_samples = "auto";  ///< signature-distance maps: auto, all or a count
};

struct RenderScene {
  render::Scene scene;
  PlotSvgOptions plot;  ///< the signature plot's labels and marks, for --plot-svg
  /// The source's surface normal turned upright with the first shape (zero: no source).
  Eigen::Vector3f facing = Eigen::Vector3f::Zero();
};

/// What a scene shows, already in memory: the Python package's gics.render() passes arrays.
struct SceneInput {
  std::vector<Mesh> meshes;
  std::vector<std::string> names;        ///< one per mesh: cell labels and messages
  std::vector<Eigen::VectorXd> scalars;  ///< one per mesh, or none
  std::string scalar_label;              ///< the colorbar's label for `scalars`
  std::optional<Source> source;          ///< on meshes[0]
  std::string source_label;              ///< how the plot title names the source
};

/// Checks the options of `o` that need no mesh, then loads its meshes (within `limits`), its
/// scalars (.npy, one per mesh) and its sources (on the first mesh). Throws InvalidArgument,
/// IoError and what load_input_mesh() throws.
SceneInput load_scene_input(const RenderSceneOptions& o, const WorkLimits& limits);

/// The progress of one mesh's descriptors, `mesh` its index in SceneInput::meshes: called once
/// per mesh, just before its descriptors are computed; the callback it returns is dropped when
/// they are done. An empty MeshProgress, or an empty callback, reports nothing.
using MeshProgress = std::function<Progress(std::size_t mesh)>;

/// Solves the source and descriptors as the layers of `o` ask and builds the scene (cameras not
/// fitted: see frame_cameras); o.meshes, o.scalars and o.sources are not read. Throws
/// InvalidArgument on bad options or descriptors that would not fit in memory, Cancelled when a
/// progress callback returns false.
RenderScene build_render_scene(const RenderSceneOptions& o, SceneInput input,
                               const WorkLimits& limits, const MeshProgress& progress = {});

/// Fits the cameras for cells of `cell_aspect`: `view` (a standard view) or `camera`
/// ("az,el,dist") when given, else facing the source on the first shape when there is one,
/// else the default three-quarter view.
void frame_cameras(RenderScene& scene, float cell_aspect, const std::string& view,
                   const std::string& camera, bool orthographic);

/// Writes the signature plot of the scene as SVG (atomically), `width_mm`×`height_mm`.
void write_plot_svg(const RenderScene& scene, const std::filesystem::path& path, double width_mm,
                    double height_mm);

/// The largest image side, in pixels, before supersampling: the size of the largest render
/// buffer common GPUs offer, and 55 inches at 300 dpi.
inline constexpr int kMaxImageSide = 16384;

/// "WIDTHxHEIGHT", each 1 to kMaxImageSide; throws InvalidArgument.
std::pair<int, int> parse_size(const std::string& text);

/// Throws InvalidArgument unless `png` ends in .png and `plot_svg` (when given) in .svg, IoError
/// unless both can be written (check_output_file()): checked before any work.
void check_render_outputs(const std::string& png, const std::string& plot_svg);

/// Throws InvalidArgument when an image of width x height pixels rendered at `supersample`
/// would not fit in the memory `limits` allow (4 bytes a pixel, the supersampled frame twice).
void check_image_memory(const WorkLimits& limits, int width, int height, int supersample);

/// `count` comma-separated numbers; throws InvalidArgument naming `flag`.
std::vector<float> parse_floats(const std::string& text, std::size_t count,
                                const std::string& flag);

}  // namespace gics::app
