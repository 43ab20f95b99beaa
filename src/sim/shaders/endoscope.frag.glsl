#version 330 core
// Blinn-Phong under a point light at the endoscope tip whose intensity falls off with distance,
// I(d) = I0 / (1 + (d / d_half)^2), and with the angle a off the endoscope's axis as cos(a)^k
// (the fibre bundle's cone): near objects and the middle of the view bright, the far tissue and
// the edges dim, as in a real endoscope view. Writes the colour and the object's tool id (0 for the scene).
in vec3 v_position_eye;
in vec3 v_normal_eye;
in vec2 v_object_xy;
uniform vec3 u_light_eye;  // light position, GL eye frame
uniform float u_light_intensity;
uniform float u_light_falloff;  // d_half, metres
uniform vec3 u_light_axis_eye;  // unit, the endoscope's viewing direction in the GL eye frame
uniform float u_light_cone;     // k
uniform float u_ambient;
uniform vec3 u_light_colour;  // the white-balanced light's colour (its luminance 1)
uniform vec3 u_albedo;
uniform float u_specular;
uniform float u_shininess;
uniform int u_textured;        // 1: albedo from the tissue texture
uniform sampler2D u_texture;
uniform float u_texture_size;  // metres covered by the texture, centred on the object origin
uniform float u_id;            // tool index + 1, over 255; 0 for scene objects
layout(location = 0) out vec4 o_colour;
layout(location = 1) out float o_id;
void main() {
  vec3 albedo = u_albedo;
  if (u_textured == 1) albedo = texture(u_texture, v_object_xy / u_texture_size + 0.5).rgb;
  vec3 n = normalize(v_normal_eye);
  vec3 v = normalize(-v_position_eye);
  if (dot(n, v) < 0.0) n = -n;  // drawn without culling (gl_camera.hpp): light both faces
  vec3 to_light = u_light_eye - v_position_eye;
  float d = length(to_light);
  vec3 l = to_light / max(d, 1e-6);
  float q = d / u_light_falloff;
  float cone = pow(max(dot(-l, u_light_axis_eye), 0.0), u_light_cone);
  float intensity = u_light_intensity * cone / (1.0 + q * q);
  float diffuse = max(dot(n, l), 0.0);
  vec3 h = normalize(l + v);
  float spec = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), u_shininess) : 0.0;
  vec3 c = u_light_colour * (albedo * (u_ambient + intensity * diffuse) +
                            vec3(intensity * u_specular * spec));
  o_colour = vec4(clamp(c, 0.0, 1.0), 1.0);
  o_id = u_id;
}
