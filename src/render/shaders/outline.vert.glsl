#version 330 core
// The vertex warp's outline quads (silhouette_edges.hpp), already projected on the CPU: display
// pixel and camera depth, moved u_bias_m towards the camera for the depth test.
layout(location = 0) in vec3 a_pixel_depth;
uniform vec2 u_size;
uniform vec2 u_depth_range;  // near, far (m)
uniform float u_bias_m;
void main() {
  float near = u_depth_range.x;
  float far = u_depth_range.y;
  float z = max(a_pixel_depth.z - u_bias_m, near);
  // The depth tool_warp.vert.glsl gives a point at depth z.
  float ndc_z = ((far + near) / (far - near) * z - 2.0 * far * near / (far - near)) / z;
  gl_Position = vec4((a_pixel_depth.xy + 0.5) / u_size * 2.0 - 1.0, ndc_z, 1.0);
}
