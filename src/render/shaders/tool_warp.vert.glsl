#version 330 core
// The vertex warp (render_options.hpp, DistortionMethod::kVertexWarp): each vertex projected
// through the camera's own lens model straight into the display (vertex_warp.cpp mirrors this on
// the CPU), lit per vertex by the headlight Blinn-Phong of tool.vert.glsl.
layout(location = 0) in vec3 a_position;  // link frame, metres
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model_view;   // link -> this eye's camera, vision frame (x right, y down, z ahead)
uniform mat4 u_left_from_eye;  // this eye's camera -> the left camera, vision frames
uniform vec4 u_intrinsics;   // fx, fy, cx, cy of the display image
uniform float u_k[8];        // k1 k2 p1 p2 k3 k4 k5 k6, OpenCV's order (unused ones are 0)
uniform float u_r_max;       // clamp radius of the normalised coordinates (vertex_warp.hpp)
uniform vec2 u_size;         // display width, height (pixels)
uniform vec2 u_depth_range;  // near, far (m)
uniform vec3 u_colour;
uniform float u_ambient;
uniform float u_specular;
uniform float u_shininess;
out vec3 v_colour;
out vec3 v_p_left;  // for the occluded overlay (occluder.frag.glsl)
void main() {
  vec4 p = u_model_view * vec4(a_position, 1.0);
  v_p_left = (u_left_from_eye * p).xyz;
  vec3 n = normalize(mat3(u_model_view) * a_normal);
  vec3 v = normalize(-p.xyz);
  if (dot(n, v) < 0.0) n = -n;  // unculled (open) meshes: light both faces
  float diffuse = max(dot(n, v), 0.0);
  float spec = pow(diffuse, u_shininess);
  v_colour = clamp(u_colour * (u_ambient + (1.0 - u_ambient) * diffuse) + vec3(u_specular * spec),
                   0.0, 1.0);

  float near = u_depth_range.x;
  float far = u_depth_range.y;
  float z = max(p.z, near);
  vec2 xy = p.xy / z;
  // The polynomial folds back far outside the image: clamp, then push outward.
  float r = length(xy);
  float push = 1.0;
  if (r > u_r_max) {
    push = r / u_r_max;
    xy *= u_r_max / r;
  }
  // OpenCV's distortion (camera_model.hpp's distortNormalized).
  float r2 = dot(xy, xy);
  float radial = (1.0 + r2 * (u_k[0] + r2 * (u_k[1] + r2 * u_k[4]))) /
                 (1.0 + r2 * (u_k[5] + r2 * (u_k[6] + r2 * u_k[7])));
  vec2 d = xy * radial + vec2(2.0 * u_k[2] * xy.x * xy.y + u_k[3] * (r2 + 2.0 * xy.x * xy.x),
                              u_k[2] * (r2 + 2.0 * xy.y * xy.y) + 2.0 * u_k[3] * xy.x * xy.y);
  vec2 c = u_intrinsics.zw;
  vec2 uv = c + (u_intrinsics.xy * d) * push;
  // Pixel centres at integers (OpenCV) -> NDC; GL's y is the image row (the display is stored
  // top-down, like the image). w = depth keeps the interpolation perspective-correct.
  vec2 ndc = (uv + 0.5) / u_size * 2.0 - 1.0;
  float zc = (far + near) / (far - near) * p.z - 2.0 * far * near / (far - near);
  gl_Position = vec4(ndc * p.z, zc, p.z);
}
