// SPDX-License-Identifier: MIT
// The viewer's main window: menus, the viewport, the shape list, parameters and signature plot
// docks, the status bar with the descriptor progress and its Cancel button, drag and drop,
// settings, error reporting and the scripted steps of the command line.
// Defined in main_window.cpp and main_window_menus.cpp, _tools.cpp, _docks.cpp, _files.cpp,
// _export.cpp.
#pragma once

#include "session.h"

#include "gics/render/renderer.h"

#include <QElapsedTimer>
#include <QMainWindow>
#include <QString>
#include <QStringList>
#include <QTimer>

#include <optional>

class QAction;
class QLabel;
class QMenu;
class QMimeData;
class QListWidget;
class QProgressBar;
class QPushButton;

namespace gics::viewer {

class ParametersWidget;
class MatchesTable;
class PlotWidget;
class ShapeRow;
class Viewport;

/// What the command line asks for once the shapes are loaded.
struct Script {
  QString pick;         ///< "SHAPE:SOURCE": a shape index or name, then v:…, f:… or poly:…
  QString screenshot;   ///< PNG written once descriptors are ready, the pick is shown and
                        ///< its sampled heatmaps are refined
  QString window_shot;  ///< PNG of the whole window (docks, plot, status bar) at that time
  QString match_curve;  ///< "SHAPE:LINE": crest line LINE of SHAPE as the curve query
  QString soft_map;     ///< "SOURCE:TARGET:V": that soft map, then vertex V's row shown
  int width = 0, height = 0;  ///< screenshot size; 0: the viewport's
  bool pin = false;           ///< pin the picked source's signature (P)
  bool quit = false;          ///< quit when done (exit code 1 after an error)
};

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  /// `use_settings`: read and write QSettings (off in tests).
  explicit MainWindow(bool use_settings = true, QWidget* parent = nullptr);
  ~MainWindow() override;

  Session& session() { return session_; }
  Viewport& viewport() { return *viewport_; }
  PlotWidget& plot() { return *plot_; }
  ParametersWidget& parameters() { return *parameters_; }
  QListWidget& shape_list() { return *shape_list_; }
  /// The row widget of shape `index` in the Shapes list (its visibility box, status, Cancel).
  ShapeRow* shape_row(int index) const;

  /// Opens mesh files: what File → Open, drag and drop and the command line all call.
  int open_files(const QStringList& paths);
  /// Opens the local files of dropped data (what dropEvent() calls). Returns how many loaded.
  int open_dropped(const QMimeData& mime);
  /// Writes a PNG of the scene. Returns false (after reporting) on failure.
  bool export_image(const QString& path, const render::ExportOptions& options);
  bool export_plot(const QString& path);  ///< .csv or .svg by extension
  /// Per-vertex values from .npy, .csv or .txt onto shape `shape` (main_window_data.cpp).
  bool import_values_file(const QString& path, std::size_t shape);
  /// Shape `shape` as drawn: a binary PLY with colours and the values (app::colored_mesh_ply).
  bool export_colored_ply(const QString& path, std::size_t shape);
  /// The source's isocontours, as drawn, as .obj 'l' lines or .ply edges.
  bool export_isocontours(const QString& path);
  /// Runs the command line's steps (pick, screenshot, quit) once descriptors are ready.
  void run_script(const Script& script);

  /// Modal error dialogs on (default) or off (scripted runs, tests): errors still go to the
  /// status bar, stderr and last_error().
  void set_dialogs(bool on) { dialogs_ = on; }
  /// --log: status-bar messages also on stderr with the seconds since start, and a summary of
  /// the frame times when the script ends (measurements of big meshes).
  void set_log(bool on);
  /// Without dialogs: the answer to "repair this mesh?" (scripted sessions, tests).
  void set_repair_without_asking(bool repair) { repair_without_asking_ = repair; }
  QString last_error() const { return last_error_; }
  /// An error in the viewer's words: the core's hints at the command line's --max-faces (which
  /// the viewer has not) become what a viewer user can do.
  static QString viewer_wording(const QString& message);
  int error_count() const { return error_count_; }

  QAction* open_action() const { return open_action_; }
  QAction* export_action() const { return export_action_; }
  QAction* quick_save_action() const { return quick_save_action_; }
  /// Where Ctrl+S writes (asked on first use; in settings). Empty until chosen.
  const QString& quick_save_dir() const { return screenshot_dir_; }
  void set_quick_save_dir(const QString& dir) { screenshot_dir_ = dir; }
  /// The session (shapes, parameters, cameras, source, pins) as JSON, written atomically; and
  /// back. Problems go to the error dialog; the rest is restored.
  bool save_session(const QString& path);
  bool open_session(const QString& path);
  /// Unsaved work: shapes are open and they, the parameters, source, pins or measurements
  /// differ from the last session saved or opened (or from the start, mark_saved()); the
  /// cameras do not count, nor parameters alone (the settings keep them).
  bool unsaved() const { return !session_.state().shapes.empty() && work() != saved_work_; }
  void mark_saved() { saved_work_ = work(); }
  /// Autosave (main_window_autosave.cpp): the session written atomically to `path` 2 s after a
  /// change (empty: off, the default), removed on a clean quit. With dialogs, quitting with
  /// unsaved work asks Save / Discard / Cancel.
  void set_autosave(const QString& path);
  const QString& autosave_path() const { return autosave_path_; }
  /// Where the viewer autosaves: autosave.gics.json in the app's config folder.
  static QString default_autosave_path();
  /// Opens the autosaved session at `path` (asking first with dialogs) and says so in the
  /// status bar. True when restored.
  bool restore_autosave(const QString& path);
  /// Closes the shape selected in the Shapes list (Ctrl+W; Ctrl+Z brings it back).
  void close_selected_shape();
  /// Files opened, newest first (File → Open recent; kept in the settings).
  const QStringList& recent_files() const { return recent_files_; }
  static constexpr int kRecentFiles = 8;
  /// The whole window (docks, plot, status bar) as a PNG, written atomically.
  bool save_window_screenshot(const QString& path);
  QAction* cancel_action() const { return cancel_action_; }
  QAction* crest_action() const { return crest_action_; }
  QAction* soft_map_action() const { return soft_map_action_; }
  QAction* measure_action() const { return measure_action_; }
  QAction* snap_sketch_action() const { return snap_sketch_action_; }

 signals:
  void script_finished(int exit_code);

 protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void closeEvent(QCloseEvent* event) override;

 private:
  void build_menus();
  /// The Tools toolbar and the Source menu's tools: sketch mode (`sketch`, made in
  /// build_menus()), snap to geodesics, measure mode, Clear measurements.
  void build_tools(QMenu* source, QAction* sketch);
  void build_docks();
  void build_status_bar();
  void show_error(const QString& message);
  /// The sketch or measure mode's permanent status-bar label and the viewport's cursor.
  void update_mode_indicator();
  void refresh_shape_list();
  void refresh_shape_progress();
  void refresh_plot();
  void refresh_matches();
  /// Goes `step` rows on in the Matches table (wrapping) and turns the camera to that match.
  void step_match(int step);
  void on_open();
  void on_export_image();
  void on_quick_save();
  void fill_recent_menu();
  bool choose_quick_save_dir();
  static QString default_screenshot_dir();
  /// Where exports are proposed: the quick-save folder (or its default), made if missing.
  QString export_dir() const;
  void on_export_plot(const QString& extension);
  void on_import_values();
  void on_export_colored_ply();
  void on_export_isocontours();
  /// The shape selected in the Shapes list (the first when none is).
  std::size_t selected_shape() const;
  void on_progress(double fraction, const QString& shape, int queued);
  void set_columns(int columns);
  void load_settings();
  void save_settings() const;
  void script_step();
  QString last_dir() const;
  QByteArray work() const;
  void write_autosave();
  bool ask_to_save();  // false: the user cancelled the quit

  Session session_;
  Viewport* viewport_ = nullptr;
  ParametersWidget* parameters_ = nullptr;
  PlotWidget* plot_ = nullptr;
  MatchesTable* matches_ = nullptr;
  QListWidget* shape_list_ = nullptr;
  QLabel* hover_label_ = nullptr;
  QLabel* mode_label_ = nullptr;  // "Sketch mode" / "Measure mode" while one is on
  QAction* sketch_action_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* cancel_button_ = nullptr;
  QAction* open_action_ = nullptr;
  QAction* export_action_ = nullptr;
  QAction* quick_save_action_ = nullptr;
  QAction* cancel_action_ = nullptr;
  QAction* shared_camera_action_ = nullptr;
  QAction* trackball_action_ = nullptr;
  QAction* crest_action_ = nullptr;
  QAction* soft_map_action_ = nullptr;
  QAction* measure_action_ = nullptr;
  QAction* snap_sketch_action_ = nullptr;
  bool use_settings_ = true;
  bool dialogs_ = true;
  bool repair_without_asking_ = false;
  QString last_error_;
  int error_count_ = 0;
  QString last_dir_;
  QString screenshot_dir_;  // Ctrl+S's folder
  QStringList recent_files_;
  QByteArray saved_work_;  // work() at the last save or open
  QString session_path_;   // the last session saved or opened
  QString autosave_path_;  // empty: no autosave
  QTimer autosave_timer_;
  QByteArray autosaved_;  // the last session autosaved
  bool autosave_connected_ = false;
  QMenu* recent_menu_ = nullptr;
  std::optional<Script> script_;
  bool script_picked_ = false;
  bool script_soft_map_started_ = false;
  bool log_ = false;
  QElapsedTimer started_;
  bool script_steps_done_ = false;  // picked and shown: the shots wait for refined heatmaps
  int script_status_ = 0;
};

}  // namespace gics::viewer
