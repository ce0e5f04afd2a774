#version 330 core
in vec3 vColor;
in vec3 vCenterView;
in float vSize;  // the point's size, pixels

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
  // A point of a few pixels is drawn whole: cut to a disc on the pixel grid, neighbouring
  // particles' discs lose different pixels and a lattice of them shows a moire (diamonds in a
  // 2D column at 2-3 pixels a particle).
  if (r2 > 1.0 && vSize >= 4.0) discard;
  vec3 n = vec3(p, sqrt(max(1.0 - r2, 0.0)));
  float shade = 1.0;
  if (uLit == 1) shade = 0.35 + 0.65 * max(dot(n, normalize(uLightDirView)), 0.0);
  // The depth of the sphere's surface, so overlapping particles cut each other correctly.
  vec4 clip = uProjection * vec4(vCenterView + n * uRadius, 1.0);
  gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;
  fragColor = vec4(vColor * shade, uAlpha);
}
