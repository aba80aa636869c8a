// SPDX-License-Identifier: MIT
// `gics render` end to end (EGL, no X server): valid PNGs of the requested size, the layers it
// is asked for, and clear refusals of bad input that leave no file behind.
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/array_io.h"
#include "gics/render/image.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

namespace gics {
namespace {

using test::run_command;

std::string gics(const std::string& args) {
  return test::cli_path().string() + " render " + args;
}

std::filesystem::path sphere_file(double radius = 1.0, const std::string& name = "sphere.off") {
  return test::write_temp_mesh(name, procedural::icosphere(radius, 2));
}

// Pixels of a cell that are not the white background.
long long covered(const render::Image& image, int x0, int x1) {
  long long n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = x0; x < x1; ++x)
      if (image.pixel(x, y)[0] < 250) ++n;
  return n;
}

TEST(CliRender, WritesAPngOfTheRequestedSize) {
  const auto mesh = sphere_file();
  const auto out = test::temp_dir() / "plain.png";
  const auto r =
      run_command(gics(mesh.string() + " --size 200x120 --supersample 1 -o " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const render::Image image = render::read_png(out);
  EXPECT_EQ(image.width, 200);
  EXPECT_EQ(image.height, 120);
  const std::uint8_t* corner = image.pixel(0, image.height - 1);
  EXPECT_EQ(corner[0], 255);  // the white background
  EXPECT_EQ(corner[3], 255);
}

TEST(CliRender, SourceLayersAndTransparentBackground) {
  const auto mesh = sphere_file();
  const auto plain = test::temp_dir() / "p.png", field = test::temp_dir() / "f.png";
  ASSERT_EQ(run_command(gics(mesh.string() + " --size 160x120 --transparent --no-overlays -o " +
                             plain.string()))
                .exit_code,
            0);
  const auto r = run_command(
      gics(mesh.string() + " -s v:0 --method heat --size 160x120 --transparent --no-overlays -o " +
           field.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const render::Image a = render::read_png(plain), b = render::read_png(field);
  EXPECT_EQ(a.pixel(0, 0)[3], 0);
  EXPECT_EQ(b.pixel(159, 119)[3], 0);
  EXPECT_NE(a.rgba, b.rgba);  // the field, contours and marker changed the picture
}

TEST(CliRender, TwoShapesWithTheDescriptorHeatmap) {
  const auto mesh = sphere_file();
  const auto out = test::temp_dir() / "two.png";
  const auto r =
      run_command(gics(mesh.string() + " " + mesh.string() +
                       " -s v:3 --method heat -n 16 --size 240x120 --supersample 1 --cache-dir " +
                       (test::temp_dir() / "cache").string() + " -o " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(render::read_png(out).width, 240);
}

TEST(CliRender, HeatmapsOfBigShapesComeFromSamples) {
  // --map-samples 30 stands in for auto on a big mesh: the heatmap is the sampled map, whose
  // samples' descriptors land in the cache under their own entry.
  const auto mesh = sphere_file();
  const auto cache = test::temp_dir() / "sampled_cache";
  std::filesystem::remove_all(cache);
  const auto out = test::temp_dir() / "sampled.png";
  const auto r = run_command(gics(mesh.string() + " " + mesh.string() +
                                  " -s v:3 --method heat -n 16 --map-samples 30 --size 240x120 "
                                  "--supersample 1 --cache-dir " +
                                  cache.string() + " -o " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(render::read_png(out).width, 240);
  int sampled = 0, full = 0;
  for (const auto& f : std::filesystem::directory_iterator(cache)) {
    if (f.path().extension() != ".npy") continue;
    (f.path().filename().string().ends_with("-s30.npy") ? sampled : full) += 1;
  }
  EXPECT_EQ(sampled, 1);
  EXPECT_EQ(full, 0);
}

TEST(CliRender, OwnScaleFramesEachShapeInItsCell) {
  const auto big = sphere_file(1.0, "big.off"), small = sphere_file(0.1, "small.off");
  const auto shared = test::temp_dir() / "shared.png", own = test::temp_dir() / "own.png";
  const std::string args =
      big.string() + " " + small.string() + " --size 200x100 --no-overlays --supersample 1 -o ";
  ASSERT_EQ(run_command(gics(args + shared.string())).exit_code, 0);
  ASSERT_EQ(run_command(gics(args + own.string() + " --own-scale")).exit_code, 0);
  const render::Image a = render::read_png(shared), b = render::read_png(own);
  // One shared scale: the sphere ten times smaller covers about a hundredth of the pixels.
  EXPECT_LT(covered(a, 100, 200) * 20, covered(a, 0, 100));
  // Each framed in its own cell: both spheres fill their cells alike.
  EXPECT_NEAR(static_cast<double>(covered(b, 100, 200)) / static_cast<double>(covered(b, 0, 100)),
              1.0, 0.1);
}

TEST(CliRender, IsolinesAloneKeepTheBaseColour) {
  const auto mesh = sphere_file();
  const auto iso = test::temp_dir() / "iso.png", field = test::temp_dir() / "field.png";
  const std::string args =
      mesh.string() + " -s v:0 -n 8 --size 160x120 --supersample 1 --no-overlays";
  ASSERT_EQ(run_command(gics(args + " --show isolines -o " + iso.string())).exit_code, 0);
  ASSERT_EQ(run_command(gics(args + " --show field,isolines -o " + field.string())).exit_code, 0);
  // Pixels with colour (not grey): the colormap's with the field, only the source marker's without.
  const auto coloured = [](const render::Image& image) {
    long long n = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
      const auto [lo, hi] = std::minmax({image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]});
      if (hi - lo > 30) ++n;
    }
    return n;
  };
  // Near-black pixels: the isolines (and the marker's rim); lit surface is never below 50.
  const auto dark = [](const render::Image& image) {
    long long n = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4)
      if (std::max({image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]}) < 35) ++n;
    return n;
  };
  const render::Image a = render::read_png(iso), b = render::read_png(field);
  const long long with_field = coloured(b);
  EXPECT_GT(with_field, 2000);
  EXPECT_LT(coloured(a) * 8, with_field);
  std::cerr << "dark pixels: isolines only " << dark(a) << ", with the field " << dark(b) << '\n';
  EXPECT_GT(dark(a), 2 * dark(b) / 3);  // the same isolines either way
}

TEST(CliRender, PerVertexValuesFromNpy) {
  const auto mesh = sphere_file();
  const Mesh m = procedural::icosphere(1.0, 2);
  const auto values = test::temp_dir() / "values.npy";
  write_vector(values, m.V().col(2));
  const auto out = test::temp_dir() / "s.png";
  auto r = run_command(
      gics(mesh.string() + " --scalar " + values.string() + " --size 100x100 -o " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto short_values = test::temp_dir() / "short.npy";
  write_vector(short_values, m.V().col(2).head(5));
  r = run_command(
      gics(mesh.string() + " --scalar " + short_values.string() + " -o " + out.string() + "x.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("5 values"), std::string::npos) << r.err;
}

TEST(CliRender, BadInputIsOneLineAndLeavesNoFile) {
  const auto mesh = sphere_file();
  const auto out = test::temp_dir() / "bad.png";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--size 0x10", "--size"},
      {"--size big", "--size"},
      {"--show field", "need a --source"},
      {"--show heat -s v:0", "--show 'heat'"},
      {"--show isolines,signature-distance -s v:0", "use curves"},
      {"-s v:99999", "out of range"},
      {"--colormap rainbow", "unknown colormap"},
      {"--camera 1,2", "--camera"},
      {"--size 100000x10", "at most 16384 pixels a side"},
      {"--up w", "up axis 'w'"},
      {"--isolines 0 -s v:0", "--isolines '0'"},
      {"--isolines many -s v:0", "--isolines 'many'"},
      {"--line-width -1 -s v:0", "--line-width"},
      {"--scale 0", "--scale '0'"},
      {"--plot-svg p.txt -s v:0", "must name a .svg"},
      {"--map-samples lots", "--map-samples"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = run_command(gics(mesh.string() + " " + args + " -o " + out.string()));
    EXPECT_EQ(r.exit_code, 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
  const auto r = run_command(gics(mesh.string() + " -o " + (test::temp_dir() / "x.jpg").string()));
  EXPECT_EQ(r.exit_code, 1);
  const auto missing = run_command(gics("/no/such.off -o " + out.string()));
  EXPECT_EQ(missing.exit_code, 1);
}

std::string figure(const std::string& args) {
  return test::cli_path().string() + " figure " + args;
}

TEST(CliFigure, ARowOfShapesSizedForPrintWithItsPlotAsSvg) {
  const auto a = sphere_file(1.0, "fig_a.off"), b = sphere_file(0.8, "fig_b.off");
  const auto out = test::temp_dir() / "figure.png", svg = test::temp_dir() / "figure.svg";
  std::filesystem::remove(svg);
  // 60 mm at 200 dpi: 472 pixels wide, text of 8 pt = 22 px.
  const auto r = run_command(figure(a.string() + " " + b.string() + " " + a.string() +
                                    " -s v:0 -n 16 --no-cache --supersample 1 --width-mm 60 --dpi "
                                    "200 --plot-svg " +
                                    svg.string() + " -o " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const render::Image image = render::read_png(out);
  EXPECT_EQ(image.width, 472);
  EXPECT_GT(image.height, 60);
  EXPECT_LT(image.height, image.width);  // a row, not a grid
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("width=\"80mm\""), std::string::npos);
  EXPECT_NE(text.find("<polyline"), std::string::npos);
  EXPECT_NE(text.find("geodesic radius r (mesh units)"), std::string::npos);
  EXPECT_NE(text.find("isocontour length (mesh units)"), std::string::npos);
  EXPECT_NE(text.find("isocontours drawn"), std::string::npos);
  // without a source there is nothing to show
  const auto none = run_command(figure(a.string() + " -o " + out.string()));
  EXPECT_NE(none.exit_code, 0);  // a usage error
  EXPECT_NE(none.err.find("--source"), std::string::npos) << none.err;
}

}  // namespace
}  // namespace gics
