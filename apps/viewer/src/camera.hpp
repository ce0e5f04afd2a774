#pragma once
// The seed's free camera (position, front, up, yaw, pitch, field of view, speed), plus an
// orthographic mode for 2D scenes. Pure math: no OpenGL, so it is tested on its own.
//
// 3D scenes have gravity along -z, so the camera's world up is +z; yaw turns about z (0 deg
// looks along +x), pitch tilts towards +z. 2D scenes lie in the xy plane with y up.
#include <glm/glm.hpp>

namespace sph::viewer {

struct Ray {
  glm::vec3 origin{0}, direction{0, 0, -1};
};

class Camera {
 public:
  enum class Move { Forward, Backward, Left, Right, Up, Down };

  glm::vec3 position{0, -3, 0};
  glm::vec3 front{0, 1, 0};
  glm::vec3 up{0, 0, 1};
  glm::vec3 worldUp{0, 0, 1};
  float yaw = 90;                            ///< deg
  float pitch = 0;                           ///< deg, kept in [-89, 89]
  float fov = 45;                            ///< deg, vertical field of view (perspective)
  float speed = 1;                           ///< m/s when moving with WASD/QE
  float fastFactor = 4;                      ///< speed multiplier while Shift is held
  float sensitivity = 0.15f;                 ///< deg per pixel of mouse drag
  float nearPlane = 0.005f, farPlane = 100;  ///< m

  bool orthographic = false;  ///< 2D: orthographic view of the xy plane
  glm::vec2 orthoCenter{0};   ///< m, 2D: centre of the view
  float orthoHalfHeight = 1;  ///< m, 2D: half the visible height

  /// Recomputes front and up from yaw and pitch (the seed's step 2).
  void updateVectors();
  /// Moves by speed * dt (times fastFactor when fast) along the camera axes. 2D: pans, and
  /// Up/Down zoom.
  void move(Move m, float dt, bool fast);
  /// Mouse drag by (dx, dy) pixels: turns the camera (3D) or pans (2D, needs the viewport height).
  void look(float dx, float dy, float viewportHeight);
  /// Scroll: narrows (zooms in) or widens the field of view; 2D scales the view.
  void zoom(float scrollY);
  /// Places the camera so the whole box [lo, hi] is in view (2D: z ignored), between bands of
  /// `bottomBand` and `topBand` of the image's height (the overlay's legend and status line), each
  /// clamped to [0, 0.25].
  void frameBox(const glm::vec3& lo, const glm::vec3& hi, float aspect, float bottomBand = 0, float topBand = 0);

  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;
  /// The ray through a point of the viewport given in normalised device coordinates [-1, 1].
  Ray rayThrough(float ndcX, float ndcY, float aspect) const;
};

}  // namespace sph::viewer
