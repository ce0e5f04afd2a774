#include "camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace sph::viewer {

void Camera::updateVectors() {
  pitch = std::clamp(pitch, -89.0f, 89.0f);
  const float y = glm::radians(yaw), p = glm::radians(pitch);
  front = glm::normalize(glm::vec3(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), std::sin(p)));
  const glm::vec3 right = glm::normalize(glm::cross(front, worldUp));
  up = glm::normalize(glm::cross(right, front));
}

void Camera::move(Move m, float dt, bool fast) {
  const float d = speed * dt * (fast ? fastFactor : 1.0f);
  if (orthographic) {
    const float pan = d * orthoHalfHeight;
    switch (m) {
      case Move::Forward:
        orthoCenter.y += pan;
        break;
      case Move::Backward:
        orthoCenter.y -= pan;
        break;
      case Move::Left:
        orthoCenter.x -= pan;
        break;
      case Move::Right:
        orthoCenter.x += pan;
        break;
      case Move::Up:
        orthoHalfHeight *= std::exp(-d);
        break;  // E: zoom in
      case Move::Down:
        orthoHalfHeight *= std::exp(d);
        break;  // Q: zoom out
    }
    return;
  }
  const glm::vec3 right = glm::normalize(glm::cross(front, worldUp));
  switch (m) {
    case Move::Forward:
      position += front * d;
      break;
    case Move::Backward:
      position -= front * d;
      break;
    case Move::Left:
      position -= right * d;
      break;
    case Move::Right:
      position += right * d;
      break;
    case Move::Up:
      position += worldUp * d;
      break;
    case Move::Down:
      position -= worldUp * d;
      break;
  }
}

void Camera::look(float dx, float dy, float viewportHeight) {
  if (orthographic) {
    const float metresPerPixel = 2 * orthoHalfHeight / std::max(1.0f, viewportHeight);
    orthoCenter.x -= dx * metresPerPixel;
    orthoCenter.y += dy * metresPerPixel;
    return;
  }
  yaw -= dx * sensitivity;
  pitch -= dy * sensitivity;
  updateVectors();
}

void Camera::zoom(float scrollY) {
  if (orthographic) {
    orthoHalfHeight *= std::exp(-0.1f * scrollY);
    return;
  }
  fov = std::clamp(fov - 2.0f * scrollY, 5.0f, 90.0f);
}

void Camera::frameBox(const glm::vec3& lo, const glm::vec3& hi, float aspect, float bottomBand, float topBand) {
  const glm::vec3 c = 0.5f * (lo + hi), size = hi - lo;
  if (orthographic) {
    // the box's height fills the free part f of the image, its width the whole width, with a margin
    const float bottom = std::clamp(bottomBand, 0.0f, 0.25f), top = std::clamp(topBand, 0.0f, 0.25f);
    const float f = 1 - bottom - top;
    orthoHalfHeight = 0.55f * std::max(size.y / f, size.x / std::max(aspect, 1e-3f));
    // the box's centre at the middle of the free part: (bottom - top) half heights above the view's
    orthoCenter = glm::vec2(c.x, c.y - (bottom - top) * orthoHalfHeight);
    speed = 1;
    return;
  }
  // Look at the box from the -y side, a little from above.
  yaw = 90;
  pitch = -20;
  fov = 45;
  updateVectors();
  const float radius = 0.5f * glm::length(size);
  // The distance from the centre at which every corner of the box lies inside the frustum, with
  // a margin: a corner at (x, y) across and z along the view, from the centre, needs
  // |x| <= (z + dist) tan(half fov across) and |y| <= (z + dist) tan(half fov). (0.8 x the
  // bounding sphere's distance cut off tall and cubic boxes: the top and bottom of a 3D column.)
  const float tanY = std::tan(glm::radians(fov) * 0.5f), tanX = tanY * std::max(aspect, 1e-3f);
  const glm::vec3 right = glm::normalize(glm::cross(front, up));
  // corner k of the box, from its centre
  const auto corner = [&](int k) {
    return glm::vec3((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z) - c;
  };
  float dist = 0;
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 q = corner(k);
    const float along = glm::dot(q, front);
    dist = std::max(dist, std::abs(glm::dot(q, right)) / tanX - along);
    dist = std::max(dist, std::abs(glm::dot(q, up)) / tanY - along);
  }
  const float bottom = std::clamp(bottomBand, 0.0f, 0.25f), top = std::clamp(topBand, 0.0f, 0.25f);
  if (bottom > 0 || top > 0) {
    // Between the overlay's bands: the camera lifted by e along up so that the centre is at the
    // middle of the free part of the image (NDC y = bottom - top), and moved back until every
    // corner lies within 1/1.12 of the free part's half height and of the half width.
    const float mid = bottom - top, half = 1 - bottom - top;
    float e = 0;
    for (int it = 0; it < 200; ++it, dist *= 1.03f) {
      e = -mid * dist * tanY;
      bool inside = true;
      for (int k = 0; k < 8 && inside; ++k) {
        const glm::vec3 q = corner(k);
        const float z = dist + glm::dot(q, front);
        inside = z > 0 && std::abs(glm::dot(q, right)) / (z * tanX) <= 1 / 1.12f &&
                 std::abs((glm::dot(q, up) - e) / (z * tanY) - mid) <= half / 1.12f;
      }
      if (inside) break;
    }
    dist = std::max(dist, 1e-3f);
    position = c - front * dist + up * e;
  } else {
    dist = std::max(1.12f * dist, 1e-3f);  // and room for the overlay in the corners
    position = c - front * dist;
  }
  speed = std::max(0.1f, radius);
  nearPlane = std::max(1e-4f, dist * 0.01f);
  farPlane = dist * 10 + radius * 4;
}

glm::mat4 Camera::view() const {
  if (orthographic) {
    const glm::vec3 eye(orthoCenter, 1.0f);
    return glm::lookAt(eye, glm::vec3(orthoCenter, 0.0f), glm::vec3(0, 1, 0));
  }
  return glm::lookAt(position, position + front, up);
}

glm::mat4 Camera::projection(float aspect) const {
  if (orthographic) {
    const float h = orthoHalfHeight, w = h * aspect;
    return glm::ortho(-w, w, -h, h, 0.01f, 10.0f);
  }
  return glm::perspective(glm::radians(fov), aspect, nearPlane, farPlane);
}

Ray Camera::rayThrough(float ndcX, float ndcY, float aspect) const {
  const glm::mat4 inv = glm::inverse(projection(aspect) * view());
  glm::vec4 a = inv * glm::vec4(ndcX, ndcY, -1, 1), b = inv * glm::vec4(ndcX, ndcY, 1, 1);
  a /= a.w;
  b /= b.w;
  Ray r;
  r.origin = glm::vec3(a);
  r.direction = glm::normalize(glm::vec3(b - a));
  return r;
}

}  // namespace sph::viewer
