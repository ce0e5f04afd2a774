#version 330 core
// Fast path for large particle counts: one point per particle, sized to the sphere's
// projected diameter and shaded as a sphere in sprite.frag (4 to 40x fewer vertices than the
// sphere mesh, which is what software renderers such as llvmpipe spend their time on).
layout(location = 2) in vec3 iCenter;  // particle position, m
layout(location = 3) in vec4 iColor;   // colour-map colour

uniform mat4 uView;
uniform mat4 uProjection;
uniform float uRadius;          // m
uniform float uViewportHeight;  // pixels
uniform int uOrtho;             // 1: orthographic projection

out vec3 vColor;
out vec3 vCenterView;
out float vSize;  // the point's size, pixels

void main() {
  vec4 viewPos = uView * vec4(iCenter, 1.0);
  gl_Position = uProjection * viewPos;
  float w = uOrtho == 1 ? 1.0 : gl_Position.w;
  gl_PointSize = max(uRadius * uProjection[1][1] * uViewportHeight / w, 1.0);
  vSize = gl_PointSize;
  vColor = iColor.rgb;
  vCenterView = viewPos.xyz;
}
