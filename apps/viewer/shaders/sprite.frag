#version 330 core
in vec3 vColor;
in vec3 vCenterView;

uniform mat4 uProjection;
uniform float uRadius;        // m
uniform int uLit;             // 1: shade as a sphere (3D), 0: flat disc (2D)
uniform vec3 uLightDirView;   // towards the light, view space

uniform float uAlpha;     // 1: opaque (the fluid); below: the solids, blended

out vec4 fragColor;

void main() {
  vec2 p = gl_PointCoord * 2.0 - 1.0;
  p.y = -p.y;
  float r2 = dot(p, p);
  if (r2 > 1.0) discard;
  vec3 n = vec3(p, sqrt(1.0 - r2));
  float shade = 1.0;
  if (uLit == 1) shade = 0.35 + 0.65 * max(dot(n, normalize(uLightDirView)), 0.0);
  // The depth of the sphere's surface, so overlapping particles cut each other correctly.
  vec4 clip = uProjection * vec4(vCenterView + n * uRadius, 1.0);
  gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;
  fragColor = vec4(vColor * shade, uAlpha);
}
