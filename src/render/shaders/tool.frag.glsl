#version 330 core
// Blinn-Phong with a headlight at the camera (the endoscope's light is next to its lenses).
in vec3 v_position_eye;
in vec3 v_normal_eye;
uniform vec3 u_colour;    // linear RGB of the tool
uniform float u_alpha;    // the tool's opacity
uniform float u_outline;  // 1: this tool gets the outline
uniform float u_ambient;
uniform float u_specular;
uniform float u_shininess;
layout(location = 0) out vec4 o_premultiplied;  // colour * alpha, alpha
layout(location = 1) out vec2 o_mask;           // coverage, outline flag
void main() {
  vec3 n = normalize(v_normal_eye);
  vec3 v = normalize(-v_position_eye);
  if (dot(n, v) < 0.0) n = -n;  // no culling (see gl_camera.hpp): light both faces
  vec3 h = v;                  // light direction = view direction for a headlight
  float diffuse = max(dot(n, v), 0.0);
  float spec = pow(max(dot(n, h), 0.0), u_shininess);
  vec3 c = u_colour * (u_ambient + (1.0 - u_ambient) * diffuse) + vec3(u_specular * spec);
  c = clamp(c, 0.0, 1.0);
  o_premultiplied = vec4(c * u_alpha, u_alpha);
  o_mask = vec2(1.0, u_outline);
}
