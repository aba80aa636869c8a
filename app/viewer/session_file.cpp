// SPDX-License-Identifier: MIT
// The Session as a small JSON file (File → Save session / Open session): the shapes by path with
// their visibility, the parameters, the up axis and scale mode, the layout, the cameras, the
// source, the pinned signatures and the measurements (their points; the paths are computed
// again). Meshes are read again from their paths; descriptors come from the disk cache. Keys
// added later ("measurements") are optional, so older files load as they did.
#include "session.h"

#include "params_io.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <type_traits>

namespace gics::viewer {
namespace {

constexpr int kSessionVersion = 1;

QJsonObject camera_json(const render::Camera& c) {
  const render::Camera::Pose p = c.pose();
  return {{"orientation",
           QJsonArray{p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z}},
          {"target", QJsonArray{p.target.x, p.target.y, p.target.z}},
          {"distance", p.distance},
          {"radius", p.radius},
          {"orthographic", p.orthographic},
          {"frame_aspect", p.frame_aspect},
          {"fit_distance", p.fit_distance}};
}

void apply_camera(const QJsonValue& v, render::Camera& camera) {
  const QJsonObject o = v.toObject();
  const QJsonArray q = o["orientation"].toArray(), t = o["target"].toArray();
  if (q.size() != 4 || t.size() != 3) return;
  render::Camera::Pose p;
  p.orientation =
      glm::quat(static_cast<float>(q[0].toDouble()), static_cast<float>(q[1].toDouble()),
                static_cast<float>(q[2].toDouble()), static_cast<float>(q[3].toDouble()));
  p.target = {t[0].toDouble(), t[1].toDouble(), t[2].toDouble()};
  p.distance = static_cast<float>(o["distance"].toDouble(-1.0));
  p.radius = static_cast<float>(o["radius"].toDouble(-1.0));
  p.orthographic = o["orthographic"].toBool(false);
  p.frame_aspect = static_cast<float>(o["frame_aspect"].toDouble(1.0));
  p.fit_distance = static_cast<float>(o["fit_distance"].toDouble(0.0));
  camera.set_pose(p);  // ignores a malformed pose
}

QJsonArray point_json(const SurfacePoint& p) {
  return {p.face, p.bary[0], p.bary[1], p.bary[2]};
}

std::optional<SurfacePoint> point_from(const QJsonValue& v) {
  const QJsonArray a = v.toArray();
  if (a.size() != 4) return std::nullopt;
  return SurfacePoint{a[0].toInt(-1),
                      Eigen::Vector3d(a[1].toDouble(), a[2].toDouble(), a[3].toDouble())};
}

QJsonArray source_json(const Source& source) {
  QJsonArray elements;
  for (const SourceElement& e : source.elements)
    std::visit(
        [&](const auto& element) {
          using T = std::decay_t<decltype(element)>;
          if constexpr (std::is_same_v<T, int>) {
            elements.append(QJsonObject{{"vertex", element}});
          } else if constexpr (std::is_same_v<T, SurfacePoint>) {
            elements.append(QJsonObject{{"point", point_json(element)}});
          } else {
            QJsonArray points;
            for (const SurfacePoint& p : element.points) points.append(point_json(p));
            elements.append(QJsonObject{{"polyline", points}});
          }
        },
        e);
  return elements;
}

std::optional<Source> source_from(const QJsonArray& elements) {
  Source source;
  for (const QJsonValue& v : elements) {
    const QJsonObject o = v.toObject();
    if (o.contains("vertex")) {
      source.elements.emplace_back(o["vertex"].toInt(-1));
    } else if (o.contains("point")) {
      const auto p = point_from(o["point"]);
      if (!p) return std::nullopt;
      source.elements.emplace_back(*p);
    } else if (o.contains("polyline")) {
      SurfacePolyline line;
      for (const QJsonValue& q : o["polyline"].toArray()) {
        const auto p = point_from(q);
        if (!p) return std::nullopt;
        line.points.push_back(*p);
      }
      source.elements.emplace_back(std::move(line));
    } else {
      return std::nullopt;
    }
  }
  if (source.elements.empty()) return std::nullopt;
  return source;
}

QJsonArray vector_json(const Eigen::VectorXd& v) {
  QJsonArray a;
  for (Eigen::Index i = 0; i < v.size(); ++i) a.append(v[i]);
  return a;
}

Eigen::VectorXd vector_from(const QJsonValue& v) {
  const QJsonArray a = v.toArray();
  Eigen::VectorXd out(a.size());
  for (qsizetype i = 0; i < a.size(); ++i) out[static_cast<Eigen::Index>(i)] = a[i].toDouble();
  return out;
}

}  // namespace

QByteArray Session::save_session() const {
  QJsonObject root{{"gics_session", kSessionVersion}};
  QJsonArray shapes;
  for (const ViewerShape& s : state_.shapes)
    shapes.append(QJsonObject{
        {"path", QString::fromStdString(s.path)},
        {"name", QString::fromStdString(s.name())},
        {"visible", s.view->visible},
        {"color", QJsonArray{s.view->base_color[0], s.view->base_color[1], s.view->base_color[2]}},
        {"opacity", s.view->opacity}});
  root["shapes"] = shapes;
  root["params"] = QJsonObject::fromVariantMap(params_to_map(state_.params));
  root["up"] = up_axis_ ? QString::fromUtf8(render::to_string(*up_axis_).data()) : QString("auto");
  root["scale"] = static_cast<int>(scale_mode_);
  root["columns"] = state_.scene.columns;
  root["shared_camera"] = state_.scene.shared_camera;
  root["camera"] = camera_json(state_.scene.camera);
  QJsonArray cells;
  for (const render::Camera& c : state_.scene.cell_cameras) cells.append(camera_json(c));
  root["cell_cameras"] = cells;
  if (state_.source)
    if (const auto index = state_.index_of(state_.source->shape_id))
      root["source"] = QJsonObject{{"shape", static_cast<int>(*index)},
                                   {"label", QString::fromStdString(state_.source->label)},
                                   {"elements", source_json(state_.source->source)}};
  QJsonArray pins;
  for (const PlottedSignature& p : state_.pinned)
    pins.append(QJsonObject{{"label", QString::fromStdString(p.label)},
                            {"radii", vector_json(p.signature.radii)},
                            {"lengths", vector_json(p.signature.lengths)},
                            {"dmax", p.signature.dmax},
                            {"color", QJsonArray{p.color[0], p.color[1], p.color[2], p.color[3]}}});
  root["pins"] = pins;
  QJsonArray measurements;
  for (const Measurement& m : state_.measurements)
    if (const auto index = state_.index_of(m.shape_id))
      measurements.append(QJsonObject{{"shape", static_cast<int>(*index)},
                                      {"a", point_json(m.a)},
                                      {"b", point_json(m.b)},
                                      {"length", m.done ? m.path.length : -1.0}});
  root["measurements"] = measurements;
  return QJsonDocument(root).toJson();
}

QStringList Session::restore_session(const QByteArray& json) {
  QJsonParseError parse;
  const QJsonDocument doc = QJsonDocument::fromJson(json, &parse);
  if (doc.isNull()) return {QString("not a session file: %1").arg(parse.errorString())};
  const QJsonObject root = doc.object();
  if (root["gics_session"].toInt(0) != kSessionVersion)
    return {QString("not a GICS Studio session (version %1 expected)").arg(kSessionVersion)};
  QStringList problems;
  while (!state_.shapes.empty()) close_shape(state_.shapes.size() - 1);
  source_history_.clear();
  closed_shapes_.clear();  // an opened session is not undone shape by shape
  clear_pins();
  const ViewerParams params = params_from_map(root["params"].toObject().toVariantMap());
  set_params(params);
  const QString up = root["up"].toString("auto");
  try {
    up_axis_ = up == "auto" ? std::nullopt : std::optional(render::parse_up_axis(up.toStdString()));
  } catch (const std::exception& e) {
    problems << e.what();
  }
  scale_mode_ = static_cast<ScaleMode>(std::clamp(root["scale"].toInt(0), 0, 2));
  // Shapes by path; one that cannot be read is reported and the others come back.
  QStringList paths;
  std::vector<bool> visible;
  std::vector<QJsonObject> looks;
  for (const QJsonValue& v : root["shapes"].toArray()) {
    paths << v.toObject()["path"].toString();
    visible.push_back(v.toObject()["visible"].toBool(true));
    looks.push_back(v.toObject());
  }
  std::vector<int> index_of_saved(static_cast<std::size_t>(paths.size()), -1);
  for (qsizetype i = 0; i < paths.size(); ++i) {
    const std::size_t before = state_.shapes.size();
    if (load_files({paths[i]}) == 1) {
      index_of_saved[static_cast<std::size_t>(i)] = static_cast<int>(before);
      state_.shapes.back().view->visible = visible[static_cast<std::size_t>(i)];
      const QJsonObject& look = looks[static_cast<std::size_t>(i)];
      const QJsonArray c = look["color"].toArray();
      render::ShapeView& view = *state_.shapes.back().view;
      if (c.size() == 3)
        view.base_color = {std::clamp(static_cast<float>(c[0].toDouble()), 0.0f, 1.0f),
                           std::clamp(static_cast<float>(c[1].toDouble()), 0.0f, 1.0f),
                           std::clamp(static_cast<float>(c[2].toDouble()), 0.0f, 1.0f)};
      view.opacity = std::clamp(static_cast<float>(look["opacity"].toDouble(1.0)), 0.05f, 1.0f);
    } else {
      problems << QString("%1: could not be opened").arg(paths[i]);
    }
  }
  set_layout(root["columns"].toInt(0), root["shared_camera"].toBool(true));
  update_display_scales();
  apply_camera(root["camera"], state_.scene.camera);
  const QJsonArray cells = root["cell_cameras"].toArray();
  for (qsizetype i = 0; i < cells.size(); ++i) {
    const int j = i < static_cast<qsizetype>(index_of_saved.size())
                      ? index_of_saved[static_cast<std::size_t>(i)]
                      : -1;
    if (j >= 0 && static_cast<std::size_t>(j) < state_.scene.cell_cameras.size())
      apply_camera(cells[i], state_.scene.cell_cameras[static_cast<std::size_t>(j)]);
  }
  for (const QJsonValue& v : root["pins"].toArray()) {
    const QJsonObject o = v.toObject();
    PlottedSignature pin;
    pin.label = o["label"].toString().toStdString();
    pin.signature.radii = vector_from(o["radii"]);
    pin.signature.lengths = vector_from(o["lengths"]);
    pin.signature.dmax = o["dmax"].toDouble();
    const QJsonArray c = o["color"].toArray();
    if (c.size() == 4)
      pin.color = {static_cast<float>(c[0].toDouble()), static_cast<float>(c[1].toDouble()),
                   static_cast<float>(c[2].toDouble()), static_cast<float>(c[3].toDouble())};
    if (pin.signature.radii.size() == pin.signature.lengths.size() &&
        pin.signature.radii.size() > 0)
      state_.pinned.push_back(std::move(pin));
  }
  for (const QJsonValue& v : root["measurements"].toArray()) {  // their paths: queued
    const QJsonObject o = v.toObject();
    const int saved = o["shape"].toInt(-1);
    const int index = saved >= 0 && saved < static_cast<int>(index_of_saved.size())
                          ? index_of_saved[static_cast<std::size_t>(saved)]
                          : -1;
    const auto a = point_from(o["a"]), b = point_from(o["b"]);
    bool valid = index >= 0 && a && b;
    if (valid) {
      try {
        const Mesh& mesh = *state_.shapes[static_cast<std::size_t>(index)].mesh;
        validate(Source::point(*a), mesh);
        validate(Source::point(*b), mesh);
      } catch (const std::exception&) {
        valid = false;
      }
    }
    if (valid)
      add_measurement(state_.shapes[static_cast<std::size_t>(index)].id(), *a, *b);
    else
      problems << "a measurement could not be restored";
  }
  if (root.contains("source")) {
    const QJsonObject s = root["source"].toObject();
    const int saved = s["shape"].toInt(-1);
    const std::optional<Source> source = source_from(s["elements"].toArray());
    const int index = saved >= 0 && saved < static_cast<int>(index_of_saved.size())
                          ? index_of_saved[static_cast<std::size_t>(saved)]
                          : -1;
    if (!source || index < 0)
      problems << "the source could not be restored";
    else if (!set_source(static_cast<std::size_t>(index), *source,
                         s["label"].toString().toStdString()))
      problems << "the source is not on its shape any more";
  }
  refresh_scene();
  emit shapes_changed();
  emit changed();
  return problems;
}

}  // namespace gics::viewer
