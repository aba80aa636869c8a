// SPDX-License-Identifier: MIT
// gics::viewer::Session: owns the AppState and every change to it — loading shapes, picking a
// source, sketching, measuring, parameters — and the background jobs (the source, geodesic
// paths, descriptors, crest lines, soft maps; one session_*.cpp each, records in
// session_jobs.h). Widgets call it and
// repaint on changed(); it never touches GL, so it runs under QT_QPA_PLATFORM=offscreen.
#pragma once

#include "viewer_state.h"

#include <QObject>
#include <QString>
#include <QStringList>
#include <QThreadPool>
#include <QTimer>

#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

namespace gics::viewer {

class Session : public QObject {
  Q_OBJECT

 public:
  explicit Session(QObject* parent = nullptr);
  ~Session() override;  // cancels background jobs and waits for them

  const AppState& state() const { return state_; }
  render::Scene& scene() { return state_.scene; }
  const render::Scene& scene() const { return state_.scene; }

  /// Loads mesh files (OFF, OBJ, PLY, STL). Each failure is reported through error() and keeps
  /// the shapes already loaded. Returns how many loaded. Queues their descriptors.
  int load_files(const QStringList& paths);
  /// What load_files() does with a mesh that has unreferenced or duplicate vertices (which the
  /// solvers refuse, so it would never get a heatmap): the repair of `gics info --repair` (drop
  /// unused vertices, weld duplicates; renumbers vertices). The question gets the file and a
  /// description of the problems, and returns whether to repair.
  using RepairQuestion = std::function<bool(const QString& path, const QString& problems)>;
  void set_repair_question(RepairQuestion ask) { ask_repair_ = std::move(ask); }
  /// Adds a mesh built in memory (tests, generated shapes) as if loaded from a file.
  void add_mesh(Mesh mesh, const std::string& name);
  /// Closes shape `index`; Ctrl+Z (undo()) brings it back at its place in the list, with its
  /// visibility, cell camera, descriptors and measurements (the source it held comes back with
  /// the next Ctrl+Z).
  void close_shape(std::size_t index);
  /// Moves shape `from` to position `to` (grid order).
  void move_shape(std::size_t from, std::size_t to);

  /// A click on shape `shape` at a face and barycentric point: the new source (its nearest
  /// vertex when ViewerParams::snap_to_vertex).
  void pick(std::size_t shape, int face, const Eigen::Vector3d& bary, int nearest_vertex);
  /// Makes `source` on shape `shape` the current source: validates it (false, and error(), when
  /// it is not a source on that shape), then computes its field, signature and curves off the UI
  /// thread and shows them when done (changed()); a failure then is reported through error().
  /// A request made while one is computing replaces any other waiting one, so only the newest
  /// click is solved next.
  bool set_source(std::size_t shape, const Source& source, std::string label);
  /// Whether a source is being computed; wait_for_source() blocks until none is (and shows it),
  /// for scripted use and tests.
  bool source_busy() const;
  void wait_for_source();
  /// Removes the source (recorded for undo_source unless `remember` is false).
  void clear_source(bool remember = true);
  /// Back to the source before the last pick, sketch or clear (Ctrl+Z, through undo(), when no
  /// measurement came after it); false when none.
  bool undo_source();
  std::size_t undo_depth() const { return source_history_.size(); }
  /// Keeps the current source's signature in the plot.
  void pin_source();
  void clear_pins();

  /// Shift-click: adds a point to the polyline being sketched (a new sketch when on another
  /// shape); the points are joined along the surface: by shortest edge paths, or with
  /// ViewerParams::snap_sketch by exact geodesics, each computed off the UI thread from the
  /// point before (session_paths.cpp).
  void sketch_add(std::size_t shape, int face, const Eigen::Vector3d& bary);
  void sketch_undo();
  /// Makes the sketched polyline the source (needs two points). Returns whether it did; a
  /// snapped sketch whose geodesics are computing becomes the source once they are done.
  bool sketch_finish();
  void sketch_cancel();

  /// Measure mode (session_paths.cpp): the first click gives A, the second (on the same shape)
  /// B and a Measurement whose exact geodesic is computed off the UI thread, one path at a time
  /// (changed() once it shows). A click on another shape starts again from A there.
  void measure_click(std::size_t shape, int face, const Eigen::Vector3d& bary);
  /// Drops a waiting A (Esc).
  void measure_cancel();
  /// Removes every measurement; those computing are cancelled.
  void clear_measurements();
  /// Measurement i's readout: its geodesic length, the straight-line distance |A − B| and their
  /// ratio, in the units of the shape's file (the display scale does not enter).
  QString measurement_text(std::size_t i) const;
  /// Whether geodesic paths (measurements, snapped sketch segments) are waiting or computing;
  /// wait_for_paths() blocks until none is (and shows them), for scripted use and tests.
  bool paths_busy() const;
  void wait_for_paths();
  /// Ctrl+Z: removes the last measurement, reopens the last closed shape or undoes the last
  /// source change (undo_source()), whichever came last. False when there is nothing to undo.
  bool undo();

  void set_params(const ViewerParams& params);
  /// Shows or hides shape `index` (a hidden shape gives its cell to the others).
  void set_visible(std::size_t index, bool visible);
  /// Grid columns (0 = automatic) and whether one camera serves every cell.
  void set_layout(int columns, bool shared_camera);
  /// The axis of every mesh drawn upward, or none for each mesh's render::guess_up_axis()
  /// (also what new meshes get); refits the cameras.
  void set_up_axis(std::optional<render::UpAxis> up);
  /// The session as a small JSON document (session_file.cpp): shapes by path, visibility,
  /// parameters, up axis, scale mode, layout, cameras, the source and the pins.
  QByteArray save_session() const;
  /// Replaces the session with a saved one; returns what could not be restored (empty: all).
  QStringList restore_session(const QByteArray& json);
  /// Normalize scale: each shape drawn at unit area (render::ShapeView::display_scale =
  /// 1/√area). automatic: on while the shapes' sizes (√area) differ by more than kScaleRatio.
  /// Unless off, each cell is framed for its own shape (render::Scene::frame_each); off: true
  /// sizes through one camera, so they compare.
  enum class ScaleMode { automatic, on, off };
  static constexpr double kScaleRatio = 3.0;
  void set_scale_mode(ScaleMode mode);
  ScaleMode scale_mode() const { return scale_mode_; }
  /// Whether shapes are drawn normalized now.
  bool scale_normalized() const { return scale_normalized_; }
  std::optional<render::UpAxis> up_axis() const { return up_axis_; }
  /// The viewport's frame size in pixels, so that fit_all() frames shapes in narrow cells too.
  void set_frame_size(int width, int height, float pixel_scale = 1.0f);
  /// Fits every camera to its shape (the shared one to the largest), whole in its cell.
  void fit_all();

  /// Descriptors: where they are cached, (re)start those missing, cancel the running ones.
  void set_cache_dir(std::filesystem::path dir) { cache_dir_ = std::move(dir); }
  const std::filesystem::path& cache_dir() const { return cache_dir_; }
  /// Queues every shape without descriptors (smallest first; those in the disk cache load at
  /// once, the others run concurrently up to max_descriptor_jobs()).
  void compute_missing_descriptors();
  /// Cancels every shape's descriptor work (queued and running).
  void cancel_descriptors();
  /// Cancels one shape's: it is marked cancelled at once and its result, if any, dropped.
  void cancel_descriptors(std::uint64_t shape_id);
  bool descriptors_busy() const;
  /// Heatmaps of big shapes come from farthest-point samples (core/signature/sampled_map.h):
  /// -1 (auto) samples shapes of kSampledMapFrom vertices or more with kSampledMapSamples, 0
  /// never samples, N > 0 samples every shape of more than N vertices with N. Applies to the
  /// descriptors computed from then on (set it before loading).
  void set_map_samples(int samples) { map_samples_ = samples; }
  /// The samples shape `s` gets (0: all-vertex descriptors).
  int map_samples_of(const ViewerShape& s) const;
  /// Whether a sampled heatmap is being refined (the descriptors of its best cells).
  bool heatmaps_busy() const { return !refine_jobs_.empty(); }
  /// Exact all-vertex descriptors take minutes to hours: they wait (DescriptorStatus::awaiting)
  /// until the user says go, after exact_estimate_ready() has said how long they would take.
  void confirm_exact_descriptors();
  /// No exact descriptors: the method goes back to the one before exact, with its heatmaps.
  void decline_exact_descriptors();
  /// Shapes whose descriptors are computed at the same time: one per core.
  int max_descriptor_jobs() const { return max_descriptor_jobs_; }

  /// Crest lines of every shape that lacks them, in one background job (cancellable; shown
  /// only when every shape's lines and signatures are done). Starts when the layer is on.
  void compute_crest_lines();
  void cancel_crest_lines();
  bool crest_lines_busy() const;
  /// Makes crest line `line` of shape `shape` the source and the curve query: every crest
  /// line is coloured by its D_GICS to it. Returns false when there is no such line.
  bool select_curve(std::size_t shape, int line);
  /// The crest line of shape `shape` nearest to `p` within two mean edge lengths, else -1.
  int crest_line_near(std::size_t shape, const Eigen::Vector3d& p) const;

  /// Soft map mode: computes the soft map of shape `source` onto shape `target` in the
  /// background (GICS compatibility, then entropic transport; cancellable). Refuses, through
  /// error() with the core's message, shapes over SoftMapOptions::max_vertices. Once it is
  /// done, a click on the source shape shows that vertex's distribution on the target.
  bool compute_soft_map(std::size_t source, std::size_t target);
  void cancel_soft_map();
  bool soft_map_busy() const;
  /// Shows source vertex `v`'s row of the soft map as the target's heatmap.
  void show_soft_map_row(int v);
  void clear_soft_map();

  /// Milliseconds from the start of the last shown source's computation to its display: field,
  /// signature, isocontours, every heatmap.
  double last_source_ms() const { return last_source_ms_; }

  /// The signatures the plot shows: pinned ones, then the current source's.
  std::vector<PlottedSignature> plotted() const;

  /// A row of the Matches table: a shape's match of the given rank (1 = best) to the source.
  struct MatchRow {
    std::size_t shape = 0;
    int rank = 0;
    int vertex = -1;
    double distance = 0.0;  ///< D_GICS
  };
  /// Whether the plot shows radii and lengths over each signature's d_max: when the parameters
  /// say so, or when the plotted signatures' d_max differ more than kPlotScaleRatio times.
  bool plot_normalized() const;
  static constexpr double kPlotScaleRatio = 2.0;
  /// The plot's sample under the mouse (series and sample of plotted(), -1: none): the current
  /// source's sample is drawn as an isocontour on its shape.
  void set_plot_hover(int series, int sample);
  std::optional<double> hover_radius() const { return hover_radius_; }

  /// Every shape's best matches, in the grid's order, best first.
  std::vector<MatchRow> matches() const;
  /// Turns the camera of that shape's cell (the shared one, when shared) so that the vertex's
  /// side faces the viewer, and frames the shapes for the new view (render::Scene::reframe).
  void turn_to_vertex(std::size_t shape, int vertex);
  /// Shape `shape`'s surface colour (where no values are drawn) and opacity (clamped to
  /// [0.05, 1]); saved with the session.
  void set_shape_look(std::size_t shape, render::Rgb color, float opacity);

  /// Shows `values` (one a vertex, e.g. from gics descriptors or numpy) on shape `shape`,
  /// colouring every shape that has imported values instead of its heatmap. Throws
  /// InvalidArgument when the count is not the shape's vertex count.
  void import_values(std::size_t shape, Eigen::VectorXd values, std::string name);
  bool show_imported() const { return show_imported_; }
  void set_show_imported(bool on);
  void clear_imported_values();

  /// A turn of cell `cell`'s camera (every cell's when none) ended, a drag or a standard view:
  /// frames the shapes for the new view.
  void camera_turned(std::optional<std::size_t> cell);
  /// Hover readout of vertex v of shape `shape`: id, geodesic and descriptor distances.
  QString readout(std::size_t shape, int vertex, int face = -1) const;

 signals:
  void changed();         ///< anything drawn changed: repaint
  void shapes_changed();  ///< shapes added, removed, reordered, or their descriptor status
  void error(const QString& message);
  void message(const QString& message);
  /// Descriptor work: fraction of the running job, the shape's name, shapes still queued.
  void descriptor_progress(double fraction, const QString& shape, int queued);
  void descriptors_idle();
  void heatmaps_refined();  ///< the last heatmap refinement ended
  /// The measured cost of the awaiting exact descriptors, as a question for the user.
  void exact_estimate_ready(const QString& question);
  /// Per-shape descriptor progress changed (ViewerShape::descriptor_fraction and its estimate).
  void shape_progress();
  void crest_lines_finished();  ///< the crest job ended (done, cancelled or failed)
  void soft_map_finished();     ///< the soft map job ended (done, cancelled or failed)

 private:
  struct DescriptorJob;
  struct RefineJob;
  struct SourceJob;
  struct CrestJob;
  struct SoftMapJob;
  void soft_map_job_finished();
  void crest_job_finished();
  void clear_crest_lines();
  QString recompute_curve_matches();  // returns the status bar's report, empty when none
  void add_shape(Mesh mesh, const std::string& path, const std::string& name);
  void rebuild_solvers();
  void start_next_descriptor_job();
  void start_descriptor_job(ViewerShape& shape);
  void descriptor_job_finished(DescriptorJob* job);
  /// A coarse first sampling of a running job's shape: its heatmap shows now.
  void coarse_samples_ready(std::uint64_t shape_id, std::uint64_t generation,
                            std::shared_ptr<const SampledTarget> coarse);
  std::filesystem::path descriptor_cache_file(const ViewerShape& shape) const;
  /// Refines the sampled heatmaps just interpolated (recompute_heatmaps), cancelling older ones.
  void start_refine_jobs();
  void refine_job_finished(RefineJob* job);
  void queue_descriptors(ViewerShape& shape);
  std::string descriptor_key(const ViewerShape& shape) const;
  void start_exact_estimate();
  void poll_progress();
  /// A source to compute: its shape, the label shown, and what to do once it is shown.
  struct SourceRequest {
    std::uint64_t shape_id = 0;
    Source source;
    std::string label;
    std::function<void()> then;
    bool undo = false;  // restores an earlier source: not itself recorded for undo
  };
  // Earlier sources, newest last (none: there was no source), for undo_source(); `step` orders
  // them among the measurements for undo().
  struct SourceRecord {
    std::uint64_t shape_id = 0;
    Source source;
    std::string label;
  };
  struct SourceUndo {
    std::optional<SourceRecord> record;
    std::uint64_t step = 0;
  };
  std::vector<SourceUndo> source_history_;
  // Closed shapes, newest last, for undo(): the shape, its place and what close_shape() dropped.
  struct ClosedShape {
    ViewerShape shape;
    std::size_t index = 0;
    render::Camera cell_camera;
    std::vector<Measurement> measurements;
    std::uint64_t step = 0;
  };
  std::vector<ClosedShape> closed_shapes_;
  void reopen_closed_shape();
  // After a shape closed or came back: scales, heatmaps, curve matches, the scene, signals.
  void shape_set_changed();
  std::uint64_t undo_step_ = 0;  // the last step given to a source change, measurement or close
  RepairQuestion ask_repair_;
  QString curve_matches_;  // the last curve-matching report, shown while the query lasts  // none:
                           // never repair (the mesh loads as it is)
  void remember_source();
  bool request_source(std::size_t shape, const Source& source, std::string label,
                      std::function<void()> then);
  void start_source_job(SourceRequest request);
  void source_job_finished();
  void recompute_source(std::function<void()> then);
  /// The heatmaps of every shape, or of shape `only` (its descriptors arrived: the others keep
  /// their maps and refinements).
  void recompute_heatmaps(std::optional<std::uint64_t> only = std::nullopt);
  /// A geodesic path to compute (session_paths.cpp): measurement `measurement`'s, or, when that
  /// is 0, segment `segment` of the sketch (from its click `segment` to the next).
  struct PathRequest {
    std::uint64_t shape_id = 0;
    std::uint64_t measurement = 0;
    std::size_t segment = 0;
    SurfacePoint from, to;
  };
  struct PathJob;
  void request_path(PathRequest request);
  void start_next_path_job();
  void path_job_finished();
  /// Drops the waiting requests `which` selects and cancels the running one if it is one.
  void cancel_paths(const std::function<bool(const PathRequest&)>& which);
  /// Requests the sketch's missing segments when snapped; cancels them when not.
  void update_sketch_paths();
  /// What close_shape() drops of shape `id`: its measurements, paths and waiting A.
  void drop_shape_paths(std::uint64_t id);
  /// The sketch's polyline as drawn and as the source: snapped or by edge paths.
  SurfacePolyline sketched_polyline(const ViewerShape& shape, const SketchState& sketch) const;
  /// Adds a measurement of shape `shape_id` from a to b and queues its path.
  void add_measurement(std::uint64_t shape_id, const SurfacePoint& a, const SurfacePoint& b);
  std::unique_ptr<PathJob> path_job_;
  std::deque<PathRequest> path_queue_;
  void refresh_scene();  // quantities and style into the render::Scene
  void refresh_overlays();
  ViewerShape* shape_by_id(std::uint64_t id);

  AppState state_;
  std::filesystem::path cache_dir_;
  std::vector<std::unique_ptr<DescriptorJob>> descriptor_jobs_;  // running, one per shape
  std::vector<std::unique_ptr<RefineJob>> refine_jobs_;          // running or cancelled
  int map_samples_ = -1;                                         // set_map_samples()
  std::unique_ptr<SourceJob> source_job_;
  std::optional<SourceRequest> pending_source_;
  std::unique_ptr<CrestJob> crest_job_;
  std::unique_ptr<SoftMapJob> soft_map_job_;
  bool crest_again_ = false;          // shapes were added while the crest job ran
  std::vector<std::uint64_t> queue_;  // waiting, smallest shape first
  int max_descriptor_jobs_ = 1;
  // Descriptor and estimate jobs run on their own threads: Qt paints with the global pool's, so
  // long jobs there would freeze the window until one finished.
  QThreadPool descriptor_pool_;
  // Geodesic paths run one at a time on a thread of their own (an exact solve keeps every
  // window: ~200 MB on a 44k-vertex mesh), never behind descriptor jobs.
  QThreadPool path_pool_;
  bool exact_confirmed_ =
      false;  // the user said go for exact descriptors (until the method changes)
  struct EstimateJob;
  std::unique_ptr<EstimateJob> estimate_job_;
  Method method_before_exact_ = Method::heat;  // what declining exact returns to
  QTimer progress_timer_;
  std::uint64_t generation_ = 0;        // bumped when descriptor options change
  std::uint64_t crest_generation_ = 0;  // bumped when crest options change
  int pinned_colors_ = 0;
  double last_source_ms_ = 0.0;
  std::optional<double> hover_radius_;  // set_plot_hover(), mesh units
  bool show_imported_ = false;          // import_values() turns it on
  int frame_width_ = 0, frame_height_ = 0;
  float pixel_scale_ = 1.0f;               // the viewport's device pixel ratio
  std::optional<render::UpAxis> up_axis_;  // none: guessed per mesh
  ScaleMode scale_mode_ = ScaleMode::automatic;
  bool scale_normalized_ = false;
  /// Sets every shape's display scale for scale_mode_; true when one changed.
  bool update_display_scales();
};

}  // namespace gics::viewer
