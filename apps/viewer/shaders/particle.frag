#version 330 core
in vec3 vColor;
in vec3 vNormal;

uniform int uLit;         // 1: diffuse shading of spheres, 0: flat discs
uniform vec3 uLightDir;   // towards the light, world space

uniform float uAlpha;     // 1: opaque (the fluid); below: the solids, blended

out vec4 fragColor;

void main() {
  float shade = 1.0;
  if (uLit == 1) shade = 0.35 + 0.65 * max(dot(normalize(vNormal), normalize(uLightDir)), 0.0);
  fragColor = vec4(vColor * shade, uAlpha);
}
