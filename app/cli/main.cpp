// SPDX-License-Identifier: MIT
// `gics`: the command-line tool. Exit codes: 0 success, 1 bad input (one line on stderr),
// 2 bad usage (CLI11's message), 3 internal error, 130 cancelled (Ctrl-C). A write error on
// stdout (a full disk, /dev/full) is bad input too: exit 1.
#include "cli_common.h"
#include "commands.h"
#include "progress_bar.h"

#include "gics/app/work_limits.h"
#include "gics/core/support/error.h"
#include "gics/core/support/progress.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

namespace {

int parse_and_run(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const gics::Cancelled&) {
    std::cerr << "gics: cancelled; nothing was written\n";
    return 130;
  } catch (const gics::InternalError& e) {
    std::cerr << "gics: " << e.what() << '\n';
    return 3;
  } catch (const gics::Error& e) {
    std::cerr << "gics: error: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "gics: internal error: " << e.what() << '\n';
    return 3;
  }
  return 0;
}

/// Flushes stdout; a run whose output did not get out fails (exit 1) with one line.
int flush_stdout(int code) {
  errno = 0;
  std::cout.flush();
  const bool flushed = std::fflush(stdout) == 0;
  const int error = errno;
  if ((flushed && !std::ferror(stdout) && std::cout) || code != 0) return code;
  // The error may have come with an earlier write, its errno since overwritten.
  std::cerr << "gics: error: cannot write to standard output"
            << (error != 0 ? std::string(": ") + std::strerror(error) : std::string()) << '\n';
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "gics: Geodesic Iso-Curve Signatures (Gehre, Bommes, Kobbelt, VMV 2016) on triangle meshes.\n"
      "Meshes are read from OFF, OBJ, PLY or STL. Run 'gics COMMAND --help' for one command.\n"
      "--max-faces and --max-memory may also follow the command."};
  app.require_subcommand(1);
  app.fallthrough();  // before the subcommands, which inherit it: top-level options after them
  app.set_version_flag("--version", "gics " GICS_VERSION);  // the project's (app/python/gics)
  gics::app::WorkLimits limits;
  // Every mesh read polls Ctrl-C. Before a command installs the handler, Ctrl-C ends the
  // process (the default action); after (distance-map reads its targets then), a read in
  // progress stops with Cancelled.
  limits.read.progress = [](double) { return !gics::cli::interrupted(); };
  gics::cli::add_work_limit_options(app, limits);
  gics::cli::add_info_command(app, limits);
  gics::cli::add_geodesic_command(app, limits);
  gics::cli::add_path_command(app, limits);
  gics::cli::add_signature_command(app, limits);
  gics::cli::add_descriptors_command(app, limits);
  gics::cli::add_distance_map_command(app, limits);
  gics::cli::add_decimate_command(app, limits);
  gics::cli::add_eval_command(app, limits);
  gics::cli::add_isocontours_command(app, limits);
  gics::cli::add_render_command(app, limits);
  gics::cli::add_figure_command(app, limits);
  gics::cli::add_crest_lines_command(app, limits);
  gics::cli::add_match_curves_command(app, limits);
  gics::cli::add_softmap_command(app, limits);
  gics::cli::add_stability_command(app, limits);
  return flush_stdout(parse_and_run(app, argc, argv));
}
