// SPDX-License-Identifier: MIT
// Semantic checks of the renderer that do not drift with the rasterizer (EGL, no X server).
#include "render_fixture.h"

#include "embedded_file.h"
#include "gics/core/mesh/procedural.h"
#include "gics/render/colormap.h"
#include "gl_program.h"
#include "overlay.h"

#include <epoxy/gl.h>

#include <algorithm>

#include <cmath>

namespace gics::test {
namespace {

using render::Rgba;
using namespace procedural;

class RendererTest : public RenderTest {};

TEST_F(RendererTest, BackgroundPixelsEqualTheClearColor) {
  const Mesh sphere = icosphere(1.0, 3);
  render::Scene scene = scene_of({&sphere});
  scene.background = {0.2f, 0.4f, 0.6f, 1.0f};
  const render::Image image = renderer().render_image(scene, {160, 120, 1, false, false});
  ASSERT_EQ(image.width, 160);
  ASSERT_EQ(image.height, 120);
  // The framed sphere leaves the corners empty.
  EXPECT_TRUE(region_is(image, 0, 0, 8, 8, scene.background, 0));
  EXPECT_TRUE(region_is(image, 152, 112, 160, 120, scene.background, 0));
  // ...and covers the centre.
  EXPECT_GT(channel_distance(image.pixel(80, 60), scene.background), 20);
}

TEST_F(RendererTest, TransparentExportHasZeroAlphaInTheCornersOnly) {
  const Mesh sphere = icosphere(1.0, 3);
  render::Scene scene = scene_of({&sphere});
  const render::Image image = renderer().render_image(scene, {128, 96, 2, true, false});
  ASSERT_EQ(image.width, 128);
  for (auto [x, y] : {std::pair{0, 0}, {127, 0}, {0, 95}, {127, 95}})
    EXPECT_EQ(image.pixel(x, y)[3], 0);
  EXPECT_EQ(image.pixel(64, 48)[3], 255);
}

TEST_F(RendererTest, ColorbarEndsMatchTheColormapEnds) {
  const Mesh sphere = icosphere(1.0, 3);
  render::Scene scene = scene_of({&sphere});
  std::vector<float> height(static_cast<std::size_t>(sphere.n_vertices()));
  for (int v = 0; v < sphere.n_vertices(); ++v)
    height[static_cast<std::size_t>(v)] = static_cast<float>(sphere.V()(v, 1));
  scene.shapes[0]->set_scalar(height);
  scene.scalar.colormap = render::Colormap::magma;
  scene.scalar.min = -1.0f;
  scene.scalar.max = 1.0f;
  scene.overlays.enabled = true;
  scene.overlays.shape_labels = false;
  const int w = 400, h = 300;
  const render::Image image = renderer().render_image(scene, {w, h, 1, false, true});
  const render::CellRect bar = render::layout_frame(scene, w, h, 1.0f).colorbar;
  ASSERT_FALSE(bar.empty());
  const int cy = bar.y + bar.height / 2;
  // Column i shows t = (i + 0.5) / width, from the colormap's start at the left to its end at
  // the right (the border covers the outermost columns).
  for (const int i : {2, bar.width / 2, bar.width - 3}) {
    const float t = (static_cast<float>(i) + 0.5f) / static_cast<float>(bar.width);
    const render::Rgb c = render::colormap_color(render::Colormap::magma, t);
    EXPECT_LE(channel_distance(image.pixel(bar.x + i, cy), {c[0], c[1], c[2], 1.0f}), 2) << i;
  }
}

// A flat square seen from straight above (orthographic), its scalar the x coordinate.
render::Scene flat_square_scene(const Mesh& plane) {
  render::Scene scene;
  scene.shapes.push_back(std::make_shared<render::ShapeView>("plane", plane));
  scene.overlays.enabled = false;
  scene.fit_all();
  scene.camera.set_view(render::StandardView::front);
  scene.camera.set_orthographic(true);
  return scene;
}

TEST_F(RendererTest, IsolinePixelsAppearWhereTheFieldCrossesALevel) {
  // plane_patch lies in the xy-plane; the front view looks down -z onto it.
  const Mesh plane = plane_patch(2.0, 2.0, 20, 20);
  render::Scene scene = flat_square_scene(plane);
  std::vector<float> x(static_cast<std::size_t>(plane.n_vertices()));
  for (int v = 0; v < plane.n_vertices(); ++v)
    x[static_cast<std::size_t>(v)] = static_cast<float>(plane.V()(v, 0));
  scene.shapes[0]->set_scalar(x);
  scene.scalar.colormap = render::Colormap::grey;
  scene.scalar.min = -2.0f;  // keep the colour light everywhere so the dark line stands out
  scene.scalar.max = -1.9f;
  scene.scalar.isolines = true;
  scene.scalar.isoline_levels = {0.25f};
  scene.scalar.isoline_width_px = 3.0f;
  const int w = 200, h = 200;
  const render::Image image = renderer().render_image(scene, {w, h, 1, false, false});
  const Eigen::Vector3f center = scene.shapes[0]->center();
  const auto on_level =
      renderer().project(scene, w, h, 0, Eigen::Vector3f(0.25f, center.y(), 0.0f));
  const auto off_level =
      renderer().project(scene, w, h, 0, Eigen::Vector3f(-0.5f, center.y(), 0.0f));
  ASSERT_TRUE(on_level && off_level);
  const int y = h / 2;
  const int xl = static_cast<int>(on_level->x), xo = static_cast<int>(off_level->x);
  // The isoline is the iso colour (near black); away from it the surface is light grey.
  int darkest = 255;
  for (int dx = -2; dx <= 2; ++dx) darkest = std::min<int>(darkest, image.pixel(xl + dx, y)[0]);
  EXPECT_LT(darkest, 40);
  EXPECT_GT(image.pixel(xo, y)[0], 150);
}

TEST_F(RendererTest, GridExportHasOneNonEmptyCellPerShape) {
  const Mesh sphere = icosphere(1.0, 2);
  const Mesh torus_mesh = torus(1.0, 0.3, 24, 12);
  const Mesh plane = plane_patch(1.0, 1.0, 4, 4);
  render::Scene scene = scene_of({&sphere, &torus_mesh, &plane});
  const int w = 300, h = 200;
  const render::FrameLayout layout = render::layout_frame(scene, w, h);
  ASSERT_EQ(layout.columns, 3);  // one row: square cells as large as 2x2 and no empty cell
  ASSERT_EQ(layout.rows, 1);
  const render::Image image = renderer().render_image(scene, {w, h, 1, false, false});
  for (std::size_t i = 0; i < 3; ++i) {
    const render::CellRect r = render::Renderer::cell_rect(scene, w, h, i);
    EXPECT_GT(count_not(image, r.x, r.y, r.x + r.width, r.y + r.height, scene.background, 0), 100)
        << "cell " << i;
  }
}

// Mean of the red channel over the pixels the shape covers (the background is white).
double covered_mean(const render::Image& image) {
  double sum = 0.0;
  long n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.pixel(x, y)[0] < 250) {
        sum += image.pixel(x, y)[0];
        ++n;
      }
  return n > 0 ? sum / static_cast<double>(n) : 255.0;
}

TEST_F(RendererTest, WireframeOfADenseMeshSeenSmallFadesInsteadOfTurningSolid) {
  // 81,920 faces in 120×120 pixels: triangles under a pixel, every fragment near an edge.
  const Mesh dense = icosphere(1.0, 6);
  render::Scene scene = scene_of({&dense});
  const render::Image plain = renderer().render_image(scene, {120, 120, 1, false, false});
  scene.wireframe = true;
  const render::Image wired = renderer().render_image(scene, {120, 120, 1, false, false});
  EXPECT_GT(covered_mean(wired), 0.6 * covered_mean(plain));
  // A coarse mesh keeps its full-strength lines: they darken it clearly.
  const Mesh coarse = icosphere(1.0, 1);
  render::Scene few = scene_of({&coarse});
  const render::Image coarse_plain = renderer().render_image(few, {240, 240, 1, false, false});
  few.wireframe = true;
  few.wireframe_width_px = 2.0f;
  const render::Image coarse_wired = renderer().render_image(few, {240, 240, 1, false, false});
  EXPECT_LT(covered_mean(coarse_wired), covered_mean(coarse_plain) - 5.0);
}

TEST_F(RendererTest, PickingAProjectedVertexReturnsAnIncidentFace) {
  const Mesh sphere = icosphere(1.0, 3);
  render::Scene scene = scene_of({&sphere});
  const int w = 320, h = 240;
  const Eigen::Vector3f eye(scene.camera.eye().x, scene.camera.eye().y, scene.camera.eye().z);
  int tested = 0;
  for (int v = 0; v < sphere.n_vertices(); v += 37) {
    const Eigen::Vector3f p = sphere.V().row(v).cast<float>();
    if (p.dot(eye.normalized()) < 0.5f) continue;  // clearly facing the camera
    const auto pixel = renderer().project(scene, w, h, 0, p);
    ASSERT_TRUE(pixel);
    const auto hit =
        renderer().pick(scene, w, h, static_cast<int>(pixel->x), static_cast<int>(pixel->y));
    ASSERT_TRUE(hit) << "vertex " << v;
    EXPECT_EQ(hit->shape, 0u);
    const auto face = sphere.F().row(hit->face);
    EXPECT_TRUE(face(0) == v || face(1) == v || face(2) == v)
        << "vertex " << v << " face " << hit->face;
    EXPECT_NEAR(hit->barycentric.sum(), 1.0f, 1e-5f);
    ++tested;
  }
  EXPECT_GE(tested, 5);
  EXPECT_FALSE(renderer().pick(scene, w, h, 1, 1));   // background
  EXPECT_FALSE(renderer().pick(scene, w, h, -1, 5));  // outside the frame
}

TEST_F(RendererTest, PickingAFaceCentroidReturnsThatFaceAndItsBarycentre) {
  const Mesh plane = plane_patch(2.0, 2.0, 6, 6);
  render::Scene scene = flat_square_scene(plane);
  const int w = 300, h = 300;
  for (int f : {0, 17, plane.n_faces() - 1}) {
    Eigen::Vector3f c = Eigen::Vector3f::Zero();
    for (int k = 0; k < 3; ++k)
      c += plane.V().row(plane.F()(f, k)).cast<float>().transpose() / 3.0f;
    const auto pixel = renderer().project(scene, w, h, 0, c);
    ASSERT_TRUE(pixel);
    const auto hit =
        renderer().pick(scene, w, h, static_cast<int>(pixel->x), static_cast<int>(pixel->y));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->face, static_cast<std::uint32_t>(f));
    // Within a pixel of the centroid: a 300-pixel view of a 2-unit square, faces ~0.33 units.
    EXPECT_NEAR((hit->position - c).norm(), 0.0f, 2.0f * 2.0f / 300.0f * 1.2f);
  }
}

TEST_F(RendererTest, CurvesAreRibbonsOfTheRequestedPixelWidth) {
  const Mesh plane = plane_patch(2.0, 2.0, 4, 4);
  render::Scene scene = flat_square_scene(plane);
  const Eigen::Vector3f c = scene.shapes[0]->center();
  render::Curve line;
  line.points = {Eigen::Vector3f(-0.8f, c.y(), 0.0f), Eigen::Vector3f(0.8f, c.y(), 0.0f)};
  line.color = {1.0f, 0.0f, 0.0f, 1.0f};
  scene.shapes[0]->set_curves({line});
  scene.curve_width_px = 7.0f;
  const int w = 200, h = 200;
  const render::Image image = renderer().render_image(scene, {w, h, 1, false, false});
  const auto mid = renderer().project(scene, w, h, 0, Eigen::Vector3f(0.0f, c.y(), 0.0f));
  ASSERT_TRUE(mid);
  int red_rows = 0;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* p = image.pixel(static_cast<int>(mid->x), y);
    if (p[0] > 200 && p[1] < 80 && p[2] < 80) ++red_rows;
  }
  EXPECT_GE(red_rows, 5);
  EXPECT_LE(red_rows, 8);
}

TEST_F(RendererTest, MarkersAreDiscsAtTheirPoints) {
  const Mesh sphere = icosphere(1.0, 3);
  render::Scene scene = scene_of({&sphere});
  const Eigen::Vector3f eye(scene.camera.eye().x, scene.camera.eye().y, scene.camera.eye().z);
  const Eigen::Vector3f p = eye.normalized();  // the sphere point facing the camera
  scene.shapes[0]->set_markers({{p, {0.0f, 0.0f, 1.0f, 1.0f}, 16.0f}});
  const int w = 200, h = 200;
  const render::Image image = renderer().render_image(scene, {w, h, 1, false, false});
  const auto pixel = renderer().project(scene, w, h, 0, p);
  ASSERT_TRUE(pixel);
  const std::uint8_t* q = image.pixel(static_cast<int>(pixel->x), static_cast<int>(pixel->y));
  EXPECT_LT(q[0], 30);
  EXPECT_GT(q[2], 220);
}

TEST_F(RendererTest, ChangingTheScalarChangesTheImage) {
  const Mesh sphere = icosphere(1.0, 2);
  render::Scene scene = scene_of({&sphere});
  std::vector<float> values(static_cast<std::size_t>(sphere.n_vertices()), 0.0f);
  scene.shapes[0]->set_scalar(values);
  const render::Image a = renderer().render_image(scene, {64, 64, 1, false, false});
  std::fill(values.begin(), values.end(), 1.0f);
  scene.shapes[0]->set_scalar(values);
  const render::Image b = renderer().render_image(scene, {64, 64, 1, false, false});
  EXPECT_NE(a.rgba, b.rgba);
}

TEST_F(RendererTest, ImagesBeyondTheGlLimitAreRefused) {
  const Mesh sphere = icosphere(1.0, 1);
  render::Scene scene = scene_of({&sphere});
  const int too_big = renderer().max_image_size() + 1;
  EXPECT_THROW(renderer().render_image(scene, {too_big, 16, 1, false, false}), render::RenderError);
  EXPECT_THROW(renderer().render_image(scene, {0, 16, 1, false, false}), InvalidArgument);
}

}  // namespace
}  // namespace gics::test

namespace gics::test {
namespace {

TEST_F(RendererTest, OnlyChangedQuantitiesAreUploadedAndNothingIsRecompiled) {
  const Mesh sphere = procedural::icosphere(1.0, 2);
  render::Scene scene = scene_of({&sphere});
  renderer().render_image(scene, {32, 32, 1, false, false});
  const render::RenderStats first = renderer().stats();
  renderer().render_image(scene, {32, 32, 1, false, false});
  EXPECT_EQ(renderer().stats().buffer_uploads, first.buffer_uploads);  // nothing changed
  scene.shapes[0]->set_scalar(
      std::vector<float>(static_cast<std::size_t>(sphere.n_vertices()), 0.5f));
  renderer().render_image(scene, {32, 32, 1, false, false});
  EXPECT_EQ(renderer().stats().buffer_uploads, first.buffer_uploads + 1);  // the scalar alone
  scene.scalar.colormap = render::Colormap::turbo;  // style changes are uniforms only
  scene.scalar.isolines = true;
  scene.scalar.isoline_period = 0.1f;
  renderer().render_image(scene, {32, 32, 1, false, false});
  EXPECT_EQ(renderer().stats().buffer_uploads, first.buffer_uploads + 1);
  EXPECT_EQ(renderer().stats().programs_built, first.programs_built);
}

TEST_F(RendererTest, ShaderErrorsNameTheIncludedFileAndLine) {
  std::vector<std::string> files;
  std::string text = render::expand_shader("mesh.frag", files);
  ASSERT_EQ(files.front(), "mesh.frag");
  ASSERT_NE(std::find(files.begin(), files.end(), "colormap.glsl"), files.end());
  EXPECT_EQ(text.find("#include"), std::string::npos);
  // Break a line of colormap.glsl inside the expanded text and let the driver find it.
  const std::string good = "return texture(u_colormaps";
  const std::size_t at = text.find(good);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, good.size(), "return undefined_function(u_colormaps");
  const GLuint shader = glCreateShader(GL_FRAGMENT_SHADER);
  const char* source = text.c_str();
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_TRUE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  ASSERT_EQ(ok, GL_FALSE);
  char log[4096] = {};
  glGetShaderInfoLog(shader, sizeof log, nullptr, log);
  glDeleteShader(shader);
  // The line of that call in shaders/colormap.glsl.
  int line = 0;
  {
    const EmbeddedFile* f = find_embedded(kShaderFiles, kShaderFiles_count, "colormap.glsl");
    ASSERT_NE(f, nullptr);
    const std::string src = f->text;
    line = 1 + static_cast<int>(std::count(
                   src.begin(), src.begin() + static_cast<std::ptrdiff_t>(src.find(good)), '\n'));
  }
  const std::string mapped = render::map_shader_log(log, files);
  EXPECT_NE(mapped.find("colormap.glsl:" + std::to_string(line) + ":"), std::string::npos)
      << mapped;
}

TEST(ShaderLog, MesaAndNvidiaFormatsAreMapped) {
  const std::vector<std::string> files = {"mesh.frag", "colormap.glsl"};
  EXPECT_EQ(render::map_shader_log("1:12(3): error: bad\n", files),
            "colormap.glsl:12:3: error: bad");
  EXPECT_EQ(render::map_shader_log("0(7) : error C0000: x\n", files),
            "mesh.frag:7: error C0000: x");
}

}  // namespace
}  // namespace gics::test
