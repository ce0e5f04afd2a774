#version 330 core
// One instance per particle: the sphere (or disc) mesh moved to the particle's centre.
layout(location = 0) in vec3 aPosition;   // mesh vertex, unit radius
layout(location = 1) in vec3 aColor;      // mesh vertex colour (a tint, white by default)
layout(location = 2) in vec3 iCenter;     // per instance: particle position, m
layout(location = 3) in vec4 iColor;      // per instance: colour-map colour

uniform mat4 uView;
uniform mat4 uProjection;
uniform float uRadius;  // m

out vec3 vColor;
out vec3 vNormal;

void main() {
  vColor = aColor * iColor.rgb;
  vNormal = aPosition;
  gl_Position = uProjection * uView * vec4(iCenter + uRadius * aPosition, 1.0);
}
