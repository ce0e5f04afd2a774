// The viewer's math without OpenGL: sphere mesh, camera, colour maps, picking rays.
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "camera.hpp"
#include "color_map.hpp"
#include "meshes.hpp"

namespace sph::viewer {
namespace {

TEST(SphereMesh, VerticesOnTheSphereAndClosedSurface) {
  const int sectors = 10, stacks = 6;
  const Mesh m = makeSphere(0.5f, sectors, stacks);
  EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>((sectors + 1) * (stacks + 1)));
  EXPECT_EQ(m.indices.size(), static_cast<std::size_t>(3 * 2 * sectors * (stacks - 1)));
  for (const Vertex& v : m.vertices) EXPECT_NEAR(glm::length(v.position), 0.5f, 1e-5f);
  // Triangles wind outwards: the normal of each face points away from the centre.
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const glm::vec3 a = m.vertices[m.indices[t]].position, b = m.vertices[m.indices[t + 1]].position,
                    c = m.vertices[m.indices[t + 2]].position;
    const glm::vec3 n = glm::cross(b - a, c - a);
    ASSERT_GT(glm::length(n), 0.0f) << "degenerate triangle " << t / 3;
    EXPECT_GT(glm::dot(n, (a + b + c) / 3.0f), 0.0f) << "triangle " << t / 3 << " faces inwards";
  }
  EXPECT_THROW(makeSphere(1, 2, 6), std::invalid_argument);
}

TEST(DiscMesh, FanInTheXyPlane) {
  const Mesh m = makeDisc(1, 16);
  EXPECT_EQ(m.vertices.size(), 17u);
  EXPECT_EQ(m.indices.size(), 48u);
  for (const Vertex& v : m.vertices) EXPECT_EQ(v.position.z, 0.0f);
}

TEST(BoxOutline, TwelveEdges) {
  const Mesh m = makeBoxOutline(glm::vec3(0), glm::vec3(1, 2, 3), glm::vec3(1));
  EXPECT_EQ(m.indices.size(), 24u);
  std::set<std::pair<unsigned, unsigned>> edges;
  for (std::size_t i = 0; i < m.indices.size(); i += 2) {
    const glm::vec3 d = m.vertices[m.indices[i + 1]].position - m.vertices[m.indices[i]].position;
    EXPECT_EQ((d.x != 0) + (d.y != 0) + (d.z != 0), 1) << "an edge must run along one axis";
    edges.insert({m.indices[i], m.indices[i + 1]});
  }
  EXPECT_EQ(edges.size(), 12u);
}

TEST(Camera, MovesAlongItsAxes) {
  Camera c;
  c.yaw = 90;  // looking along +y
  c.pitch = 0;
  c.updateVectors();
  EXPECT_NEAR(c.front.y, 1, 1e-6);
  const glm::vec3 p0 = c.position;
  c.move(Camera::Move::Forward, 1, false);
  EXPECT_NEAR(c.position.y - p0.y, c.speed, 1e-5);
  c.move(Camera::Move::Right, 1, false);  // right of +y with z up is +x
  EXPECT_NEAR(c.position.x - p0.x, c.speed, 1e-5);
  const glm::vec3 p1 = c.position;
  c.move(Camera::Move::Up, 1, true);  // Shift: fastFactor times faster
  EXPECT_NEAR(c.position.z - p1.z, c.speed * c.fastFactor, 1e-5);
}

TEST(Camera, MouseLookClampsPitchAndScrollZooms) {
  Camera c;
  c.updateVectors();
  c.look(0, -10000, 600);  // drag far up
  EXPECT_LE(c.pitch, 89.0f);
  EXPECT_NEAR(glm::length(c.front), 1, 1e-5);
  const float fov = c.fov;
  c.zoom(1);
  EXPECT_LT(c.fov, fov);
}

TEST(Camera, FrameBoxPutsTheBoxCentreInTheMiddle) {
  Camera c;
  c.frameBox(glm::vec3(0), glm::vec3(2, 1, 1), 1.5f);
  const glm::vec4 clip = c.projection(1.5f) * c.view() * glm::vec4(1, 0.5f, 0.5f, 1);
  EXPECT_NEAR(clip.x / clip.w, 0, 1e-4);
  EXPECT_NEAR(clip.y / clip.w, 0, 1e-4);
  // Every corner is inside the view.
  for (int k = 0; k < 8; ++k) {
    const glm::vec4 q = c.projection(1.5f) * c.view() * glm::vec4((k & 1) * 2, (k >> 1) & 1, (k >> 2) & 1, 1);
    EXPECT_LT(std::abs(q.x / q.w), 1.0f);
    EXPECT_LT(std::abs(q.y / q.w), 1.0f);
  }
  // The ray through the centre of the screen passes through the box centre.
  const Ray r = c.rayThrough(0, 0, 1.5f);
  const glm::vec3 toCentre = glm::vec3(1, 0.5f, 0.5f) - r.origin;
  EXPECT_NEAR(glm::length(glm::cross(r.direction, toCentre)) / glm::length(toCentre), 0, 1e-4);
}

TEST(Camera, FrameBoxKeepsTallAndCubicBoxesInView) {
  // z is up: a column 0.2 x 0.2 x 1 (the hydrostatic tank), a cube, and a wide flat box, in a
  // wide and a narrow image. 0.8 x the bounding sphere's distance cut the column's top and bottom.
  for (const glm::vec3 hi : {glm::vec3(0.2f, 0.2f, 1), glm::vec3(1), glm::vec3(4, 1.5f, 0.3f)})
    for (const float aspect : {16.0f / 9.0f, 0.5f}) {
      Camera c;
      c.frameBox(glm::vec3(0), hi, aspect);
      float most = 0;
      for (int k = 0; k < 8; ++k) {
        const glm::vec3 p((k & 1) ? hi.x : 0, (k & 2) ? hi.y : 0, (k & 4) ? hi.z : 0);
        const glm::vec4 q = c.projection(aspect) * c.view() * glm::vec4(p, 1);
        ASSERT_GT(q.w, 0);
        most = std::max({most, std::abs(q.x / q.w), std::abs(q.y / q.w)});
      }
      EXPECT_LT(most, 0.95f) << "box " << hi.x << " x " << hi.y << " x " << hi.z << ", aspect " << aspect;
      EXPECT_GT(most, 0.8f) << "and it fills the view";
    }
}

TEST(Camera, OrthographicFramingLeavesTheOverlayBandsFree) {
  // a 4 x 3 box in a 640 x 360 image with bands of 76 (legend) and 40 (status) pixels: the box
  // lies between them, its height filling 1/1.1 of the free part (the margin), centred in it
  const float aspect = 640.0f / 360.0f, bottom = 76.0f / 360.0f, top = 40.0f / 360.0f;
  Camera c;
  c.orthographic = true;
  c.frameBox(glm::vec3(-2, 0, 0), glm::vec3(2, 3, 0), aspect, bottom, top);
  const glm::mat4 m = c.projection(aspect) * c.view();
  const float yLo = 0.5f * ((m * glm::vec4(-2, 0, 0, 1)).y + 1), yHi = 0.5f * ((m * glm::vec4(2, 3, 0, 1)).y + 1);
  EXPECT_GT(yLo, bottom);
  EXPECT_LT(yHi, 1 - top);
  EXPECT_NEAR((yHi - yLo) / (1 - bottom - top), 1 / 1.1f, 1e-4);
  EXPECT_NEAR(0.5f * (yLo + yHi), bottom + 0.5f * (1 - bottom - top), 1e-4);
  // without bands the box is centred as before
  Camera d;
  d.orthographic = true;
  d.frameBox(glm::vec3(-2, 0, 0), glm::vec3(2, 3, 0), aspect);
  EXPECT_FLOAT_EQ(d.orthoCenter.y, 1.5f);
}

TEST(Camera, PerspectiveFramingLeavesTheOverlayBandsFree) {
  // the 3D boxes of FrameBoxKeepsTallAndCubicBoxesInView in a 640 x 360 image with the overlay's
  // bands (76 and 40 pixels): every corner between them and within the width
  const float aspect = 640.0f / 360.0f, bottom = 76.0f / 360.0f, top = 40.0f / 360.0f;
  for (const glm::vec3 hi : {glm::vec3(0.2f, 0.2f, 1), glm::vec3(1), glm::vec3(4, 1.5f, 0.3f)}) {
    Camera c;
    c.frameBox(glm::vec3(0), hi, aspect, bottom, top);
    float lowest = 1, highest = -1, widest = 0;
    for (int k = 0; k < 8; ++k) {
      const glm::vec3 p((k & 1) ? hi.x : 0, (k & 2) ? hi.y : 0, (k & 4) ? hi.z : 0);
      const glm::vec4 q = c.projection(aspect) * c.view() * glm::vec4(p, 1);
      ASSERT_GT(q.w, 0);
      lowest = std::min(lowest, q.y / q.w), highest = std::max(highest, q.y / q.w);
      widest = std::max(widest, std::abs(q.x / q.w));
    }
    EXPECT_GT(lowest, -1 + 2 * bottom) << hi.x << " x " << hi.y << " x " << hi.z;
    EXPECT_LT(highest, 1 - 2 * top);
    EXPECT_LT(widest, 1.0f);
    EXPECT_GT(std::max(widest, (highest - lowest) / (2 - 2 * bottom - 2 * top)), 0.7f) << "and it fills the free part";
  }
}

TEST(Camera, OrthographicPanAndZoom) {
  Camera c;
  c.orthographic = true;
  c.frameBox(glm::vec3(0), glm::vec3(4, 2, 0), 2);
  EXPECT_FLOAT_EQ(c.orthoCenter.x, 2);
  EXPECT_FLOAT_EQ(c.orthoCenter.y, 1);
  const float h = c.orthoHalfHeight;
  c.zoom(1);
  EXPECT_LT(c.orthoHalfHeight, h);
  c.move(Camera::Move::Right, 1, false);
  EXPECT_GT(c.orthoCenter.x, 2);
}

TEST(ColorMap, EndsAndClamping) {
  for (auto kind : {ColorMapKind::Viridis, ColorMapKind::Turbo, ColorMapKind::CoolWarm}) {
    EXPECT_EQ(colorMap(kind, -1), colorMap(kind, 0));
    EXPECT_EQ(colorMap(kind, 2), colorMap(kind, 1));
    EXPECT_NE(colorMap(kind, 0), colorMap(kind, 1));
    EXPECT_EQ(colorMap(kind, NAN), colorMap(kind, 0));
  }
  // Viridis runs from dark purple to yellow.
  EXPECT_GT(colorMap(ColorMapKind::Viridis, 0).z, colorMap(ColorMapKind::Viridis, 0).y);
  EXPECT_GT(colorMap(ColorMapKind::Viridis, 1).x, 0.9f);
  EXPECT_EQ(colorMapPacked(ColorMapKind::Viridis, 1) >> 24, 255u);
}

}  // namespace
}  // namespace sph::viewer
