// SPDX-License-Identifier: MIT
// Printable figures (EGL): panels that never cover a shape, a grid with no empty cell, text that
// grows with the export, markers that show on every colormap, upright shapes.
#include "render_fixture.h"

#include "gics/core/mesh/procedural.h"
#include "gics/render/layout.h"

#include <algorithm>
#include <cmath>

namespace gics::test {
namespace {

using namespace procedural;

class FigureTest : public RenderTest {};

// Every overlay on: colorbar, shape names, two text lines, a plot with a legend and marks.
void all_overlays_on(render::Scene& scene) {
  scene.overlays.enabled = true;
  scene.overlays.colorbar_label = "D_GICS to the source";
  scene.overlays.text = {"source: shape0 v:12", "soft map shape0->shape1"};
  scene.overlays.plot = true;
  scene.overlays.plot_title = "GICS signature";
  scene.overlays.plot_x_label = "geodesic radius r (mesh units)";
  scene.overlays.plot_y_label = "isocontour length (mesh units)";
  render::PlotSeries series;
  series.name = "shape0 v:12";
  for (int i = 1; i <= 50; ++i) {
    series.x.push_back(0.04f * static_cast<float>(i));
    series.y.push_back(std::sin(0.06f * static_cast<float>(i)) * 6.0f);
  }
  series.events = {10, 30};
  scene.overlays.plot_series = {series};
  for (int i = 1; i <= 14; ++i)
    scene.overlays.plot_marks.push_back({0.14f * static_cast<float>(i), {1, 0, 0, 1}});
}

// The bounding box of a shape's projected vertices, in pixels.
render::CellRect projected_box(const render::Renderer& renderer, const render::Scene& scene, int w,
                               int h, std::size_t shape, float scale) {
  float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
  const auto& p = scene.shapes[shape]->positions();
  for (Eigen::Index v = 0; v < p.rows(); ++v) {
    const auto q = renderer.project(scene, w, h, shape, p.row(v).transpose(), scale);
    if (!q) continue;
    x0 = std::min(x0, q->x);
    y0 = std::min(y0, q->y);
    x1 = std::max(x1, q->x);
    y1 = std::max(y1, q->y);
  }
  const int ix = static_cast<int>(std::floor(x0)), iy = static_cast<int>(std::floor(y0));
  return {ix, iy, static_cast<int>(std::ceil(x1)) - ix, static_cast<int>(std::ceil(y1)) - iy};
}

TEST_F(FigureTest, NoOverlayMeetsAShapeAndEveryShapeIsWholeInItsCell) {
  const Mesh sphere = icosphere(1.0, 2);
  const Mesh ring = torus(1.0, 0.3, 24, 12);
  const Mesh tall = cylinder(0.3, 2.5, 16, 6);
  const Mesh plane = plane_patch(2.0, 1.0, 6, 3);
  const Mesh small = icosphere(0.2, 1);
  const Mesh strip = bent_strip(3.0, 0.5, 12, 3, 1.0);
  const std::vector<const Mesh*> all = {&sphere, &ring, &tall, &plane, &small, &strip};
  for (std::size_t n = 1; n <= all.size(); ++n)
    for (const auto& [w, h] : {std::pair{1280, 720}, std::pair{700, 1000}, std::pair{1920, 1080}})
      for (const float scale : {1.0f, 2.0f}) {
        SCOPED_TRACE(std::to_string(n) + " shapes, " + std::to_string(w) + "x" + std::to_string(h) +
                     " at scale " + std::to_string(scale));
        render::Scene scene =
            scene_of(std::vector<const Mesh*>(all.begin(), all.begin() + static_cast<long>(n)));
        for (std::size_t i = 0; i < n; ++i) scene.shapes[i]->set_scalar(coordinate(*all[i], 0));
        scene.scalar.min = -1.5f;
        scene.scalar.max = 1.5f;
        all_overlays_on(scene);
        const render::FrameLayout L = render::layout_frame(scene, w, h, scale);
        ASSERT_EQ(L.cells.size(), n);
        EXPECT_FALSE(L.plot.empty());
        EXPECT_FALSE(L.colorbar.empty());
        EXPECT_FALSE(L.text.empty());
        // No empty cell: fewer missing cells than a row, and the last row centred.
        EXPECT_LT(L.columns * L.rows - static_cast<int>(n), L.columns);
        const render::CellRect& first = L.cells[static_cast<std::size_t>((L.rows - 1) * L.columns)];
        const render::CellRect& last = L.cells.back();
        const int grid_right = L.cells[static_cast<std::size_t>(L.columns - 1)].x +
                               L.cells[static_cast<std::size_t>(L.columns - 1)].width;
        EXPECT_NEAR(first.x - L.cells[0].x, grid_right - (last.x + last.width), 1);
        const render::CellRect cell = L.cells[0];
        scene.fit_all(static_cast<float>(cell.width) / static_cast<float>(cell.height));
        const std::vector<render::CellRect> overlays = L.overlay_rects();
        float fill = 0.0f;
        for (std::size_t i = 0; i < n; ++i) {
          const render::CellRect box = projected_box(renderer(), scene, w, h, i, scale);
          for (const render::CellRect& o : overlays)
            EXPECT_FALSE(o.overlaps(box))
                << "shape " << i << " at " << box.x << "," << box.y << " " << box.width << "x"
                << box.height << " meets an overlay at " << o.x << "," << o.y << " " << o.width
                << "x" << o.height;
          const render::CellRect& c = L.cells[i];
          EXPECT_GE(box.x, c.x - 1);
          EXPECT_GE(box.y, c.y - 1);
          EXPECT_LE(box.x + box.width, c.x + c.width + 1);
          EXPECT_LE(box.y + box.height, c.y + c.height + 1);
          fill = std::max(fill,
                          std::max(static_cast<float>(box.width) / static_cast<float>(c.width),
                                   static_cast<float>(box.height) / static_cast<float>(c.height)));
        }
        // ... and the shape that sets the shared camera fills its cell (94% less perspective).
        EXPECT_GT(fill, 0.85f);
      }
}

TEST_F(FigureTest, ThreeShapesMakeOneRowNotAGridWithAnEmptyCell) {
  const Mesh sphere = icosphere(1.0, 1);
  render::Scene scene = scene_of({&sphere, &sphere, &sphere});
  const render::FrameLayout L = render::layout_frame(scene, 1280, 720);
  EXPECT_EQ(L.columns, 3);
  EXPECT_EQ(L.rows, 1);
}

// Rows of the rectangle holding pixels darker than 128 (text ink on white).
int ink_rows(const render::Image& image, const render::CellRect& r) {
  int first = -1, last = -1;
  for (int y = std::max(0, r.y); y < std::min(image.height, r.y + r.height); ++y)
    for (int x = std::max(0, r.x); x < std::min(image.width, r.x + r.width); ++x)
      if (image.pixel(x, y)[0] < 128) {
        if (first < 0) first = y;
        last = y;
        break;
      }
  return first < 0 ? 0 : last - first + 1;
}

TEST_F(FigureTest, TextIsFourTimesTallerInAFourTimesLargerExport) {
  const Mesh sphere = icosphere(1.0, 2);
  render::Scene scene = scene_of({&sphere});
  scene.overlays.enabled = true;
  scene.overlays.text = {"Hdlpq 0.25"};
  int heights[2] = {0, 0};
  const int sizes[2][2] = {{640, 360}, {2560, 1440}};
  for (int k = 0; k < 2; ++k) {
    const int w = sizes[k][0], h = sizes[k][1];
    const float scale = render::figure_scale(w, h);
    const render::Image image = renderer().render_image(scene, {w, h, 1, false, true, scale});
    heights[k] = ink_rows(image, render::layout_frame(scene, w, h, scale).text);
  }
  ASSERT_GT(heights[0], 4) << "the small export's text is not readable";
  const double ratio = static_cast<double>(heights[1]) / heights[0];
  EXPECT_NEAR(ratio, 4.0, 0.5) << heights[0] << " px and " << heights[1] << " px";
}

// WCAG contrast ratio of two sRGB colours.
double contrast(const std::uint8_t* a, const std::uint8_t* b) {
  const auto luminance = [](const std::uint8_t* p) {
    double l = 0.0;
    const double w[3] = {0.2126, 0.7152, 0.0722};
    for (int c = 0; c < 3; ++c) {
      const double v = p[c] / 255.0;
      l += w[c] * (v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
    }
    return l;
  };
  const double la = luminance(a), lb = luminance(b);
  return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
}

TEST_F(FigureTest, MarkersContrastWithEveryColormapAtTheirEdge) {
  // A flat square seen from the front, one colour everywhere; a marker at its centre. Some ring
  // around the marker's edge must contrast 3:1 (WCAG for graphics) with the surface under it.
  const Mesh plane = plane_patch(2.0, 2.0, 4, 4);
  for (const render::Colormap map : render::kColormaps)
    for (const float t : {0.0f, 0.35f, 0.7f, 1.0f}) {
      SCOPED_TRACE(std::string(render::colormap_name(map)) + " at " + std::to_string(t));
      render::Scene scene = scene_of({&plane});
      scene.camera.set_view(render::StandardView::front);
      scene.camera.set_orthographic(true);
      scene.fit_all();
      scene.shapes[0]->set_scalar(
          std::vector<float>(static_cast<std::size_t>(plane.n_vertices()), t));
      scene.scalar.colormap = map;
      const int w = 120, h = 120;
      const render::Image bare = renderer().render_image(scene, {w, h, 1, false, false});
      const Eigen::Vector3f c = scene.shapes[0]->center();
      scene.shapes[0]->set_markers({{c, {1.0f, 0.3f, 0.1f, 1.0f}, 24.0f}});
      const render::Image marked = renderer().render_image(scene, {w, h, 1, false, false});
      const auto centre = renderer().project(scene, w, h, 0, c);
      ASSERT_TRUE(centre);
      double best = 0.0;
      for (float radius = 5.0f; radius <= 11.5f; radius += 0.5f) {
        double worst = 1e9;
        for (int k = 0; k < 48; ++k) {
          const double a = 2.0 * M_PI * k / 48.0;
          const int x = static_cast<int>(std::lround(centre->x + radius * std::cos(a)));
          const int y = static_cast<int>(std::lround(centre->y + radius * std::sin(a)));
          worst = std::min(worst, contrast(marked.pixel(x, y), bare.pixel(x, y)));
        }
        best = std::max(best, worst);  // the ring all round the marker: its weakest pixel
      }
      EXPECT_GE(best, 3.0);
    }
}

// A four-legged box "animal" standing on the xy-plane (z up): body above, legs below.
render::ShapeView standing_animal(bool z_up) {
  std::vector<Eigen::Vector3f> v;
  std::vector<Eigen::Vector3i> f;
  const auto box = [&](Eigen::Vector3f lo, Eigen::Vector3f hi) {
    const int b = static_cast<int>(v.size());
    for (int k = 0; k < 8; ++k)
      v.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
    const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                             {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (const auto& q : quads) {
      f.emplace_back(b + q[0], b + q[1], b + q[2]);
      f.emplace_back(b + q[0], b + q[2], b + q[3]);
    }
  };
  box({-0.3f, -1.0f, 0.6f}, {0.3f, 1.0f, 1.0f});
  for (const float x : {-0.2f, 0.2f})
    for (const float y : {-0.85f, 0.85f})
      box({x - 0.05f, y - 0.05f, 0.0f}, {x + 0.05f, y + 0.05f, 0.6f});
  Eigen::MatrixX3f positions(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector3f p = v[i];
    positions.row(static_cast<Eigen::Index>(i)) =
        z_up ? p.transpose() : Eigen::RowVector3f(p.x(), p.z(), -p.y());  // the same, y up
  }
  Eigen::Matrix<std::uint32_t, -1, 3> faces(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i)
    faces.row(static_cast<Eigen::Index>(i)) = f[i].cast<std::uint32_t>().transpose();
  return render::ShapeView("animal", positions, faces);
}

TEST_F(FigureTest, AZUpShapeIsGuessedAndDrawnUpright) {
  const render::ShapeView z_up = standing_animal(true), y_up = standing_animal(false);
  EXPECT_EQ(render::guess_up_axis(z_up.positions()), render::UpAxis::pos_z);
  EXPECT_EQ(render::guess_up_axis(y_up.positions()), render::UpAxis::pos_y);
  for (const render::StandardView view :
       {render::StandardView::front, render::StandardView::left, render::StandardView::back}) {
    render::Scene scene;
    scene.shapes.push_back(std::make_shared<render::ShapeView>(z_up));
    scene.shapes[0]->up = render::guess_up_axis(z_up.positions());
    scene.overlays.enabled = false;
    scene.camera.set_view(view);
    scene.fit_all();
    const int w = 200, h = 200;
    const auto back = renderer().project(scene, w, h, 0, {0.0f, 0.0f, 1.0f});   // top of the body
    const auto foot = renderer().project(scene, w, h, 0, {0.2f, 0.85f, 0.0f});  // a foot
    ASSERT_TRUE(back && foot);
    EXPECT_GT(foot->y, back->y + 40.0f) << "the feet are not below the back on screen";
  }
}

}  // namespace
}  // namespace gics::test
