// SPDX-License-Identifier: MIT
// The viewing camera: an orbit about a target with turntable (world-up) or trackball rotation,
// pan, zoom, perspective or orthographic projection, and standard views. Each cell of a scene
// shows its shape centred at the origin, so one camera can be shared by all cells.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <span>
#include <string_view>

namespace gics::render {

enum class StandardView { front, back, left, right, top, bottom };

/// Parses "front", "back", "left", "right", "top", "bottom"; throws InvalidArgument.
StandardView parse_standard_view(std::string_view name);

class Camera {
 public:
  Camera();

  /// A camera on a sphere about the origin: azimuth about +y and elevation above the xz-plane
  /// in degrees, distance in scene units; looking at the origin, +y up.
  static Camera from_spherical(float azimuth_deg, float elevation_deg, float distance);

  /// Frames a sphere of `radius` about `center` (keeps the orientation) in a view of the given
  /// aspect (width / height): vertically, or horizontally when the view is narrower than tall.
  void fit(const glm::vec3& center, float radius, float aspect = 1.0f);
  /// Frames `points` (about the origin, which becomes the target; keeps the orientation) so
  /// that their projection fills a view of the given aspect with a small margin: tighter than
  /// fit() for elongated shapes. `aspect` 0 frames them for the aspect of their own projection,
  /// which with projection_matrix()'s widening fills a view of every aspect in its limiting
  /// direction. `radius` bounds them and sets the clip planes.
  void fit_points(std::span<const glm::vec3> points, float radius, float aspect = 0.0f);
  /// The aspect the last fit framed for: projection_matrix() widens the field of view of a
  /// narrower view so that what was framed stays in it (a layout change never clips a shape).
  float frame_aspect() const { return frame_aspect_; }
  /// This camera's orientation, projection kind, and zoom and pan relative to its own last
  /// fit, applied to `frame`'s framing: a shared camera driving cells framed for their shapes.
  Camera applied_to(const Camera& frame) const;
  /// Turns the camera (about its target, +y kept up) to look along -direction, so a surface
  /// whose normal is `direction` faces the viewer; the elevation is kept within [-25°, 50°] so
  /// the shape is not seen from straight above or below.
  void face(const glm::vec3& direction);
  /// Turntable: rotate about world +y by d_azimuth and about the camera's right axis by
  /// d_elevation (radians); elevation is kept within ±89°.
  void turntable(float d_azimuth, float d_elevation);
  /// Trackball (Shoemake arcball): rotate as if dragging the unit sphere from `from` to `to`,
  /// both in normalized cell coordinates [-1, 1]² (y up).
  void trackball(const glm::vec2& from, const glm::vec2& to);
  /// Pan by a fraction of the visible height (x right, y up).
  void pan(const glm::vec2& delta);
  /// Multiply the distance (perspective) or the visible height (orthographic) by `factor`.
  void zoom(float factor);
  void set_view(StandardView view);

  void set_orthographic(bool on) { orthographic_ = on; }
  bool orthographic() const { return orthographic_; }

  /// Everything that places the camera, for saving and restoring a session.
  struct Pose {
    glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 target{0.0f};
    float distance = 3.0f;
    float radius = 1.0f;
    bool orthographic = false;
    float frame_aspect = 1.0f;  ///< frame_aspect()
    float fit_distance = 0.0f;  ///< the distance of the last fit (0: unknown, no zoom applied)
  };
  Pose pose() const {
    return {orientation_, target_, distance_, radius_, orthographic_, frame_aspect_, fit_distance_};
  }
  /// Restores a pose (a non-unit orientation is normalized; bad numbers keep the current one).
  void set_pose(const Pose& pose);

  glm::mat4 view_matrix() const;
  /// Projection for a cell of aspect width/height; near/far planes follow the framed radius.
  /// A cell narrower than frame_aspect() gets a wider field of view (the framed width kept).
  glm::mat4 projection_matrix(float aspect) const;

  const glm::vec3& target() const { return target_; }
  float distance() const { return distance_; }
  float radius() const { return radius_; }
  glm::vec3 eye() const;

 private:
  glm::quat orientation_;  // camera-to-world rotation
  glm::vec3 target_{0.0f};
  float distance_ = 3.0f;
  float radius_ = 1.0f;
  float fov_y_ = glm::radians(35.0f);
  bool orthographic_ = false;
  float frame_aspect_ = 1.0f;
  float fit_distance_ = 0.0f;
};

}  // namespace gics::render
