// SPDX-License-Identifier: MIT
// `gics`: the command-line tool. Exit codes: 0 success, 1 bad input (one line on stderr),
// 2 bad usage (CLI11's message), 3 internal error, 130 cancelled (Ctrl-C).
#include "commands.h"

#include "gics/core/support/error.h"
#include "gics/core/support/progress.h"

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{
      "gics: Geodesic Iso-Curve Signatures (Gehre, Bommes, Kobbelt, VMV 2016) on triangle meshes.\n"
      "Meshes are read from OFF, OBJ, PLY or STL. Run 'gics COMMAND --help' for one command."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gics 0.1.0");
  gics::cli::add_info_command(app);
  gics::cli::add_geodesic_command(app);
  gics::cli::add_signature_command(app);
  gics::cli::add_descriptors_command(app);
  gics::cli::add_distance_map_command(app);
  gics::cli::add_decimate_command(app);
  gics::cli::add_eval_command(app);
  gics::cli::add_isocontours_command(app);
  gics::cli::add_render_command(app);
  gics::cli::add_figure_command(app);
  gics::cli::add_crest_lines_command(app);
  gics::cli::add_match_curves_command(app);
  gics::cli::add_softmap_command(app);
  gics::cli::add_stability_command(app);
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
