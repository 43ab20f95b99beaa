// The occluded overlay (issue 31), inserted after #version into the tool shaders that are built
// with it (occluder_shader.hpp): whether a point of a tool lies behind what the left camera sees
// at its pixel, by more than a margin. The depth is the console's, from the delayed stereo pair.
uniform sampler2D u_occluder;    // R32F, the left image resampled: z (m) seen there, 0: unknown
uniform vec4 u_left_intrinsics;  // fx, fy, cx, cy of the left image
uniform float u_left_k[8];       // its distortion, OpenCV's order
uniform float u_left_r_max;      // beyond this normalised radius the lens model folds back
uniform vec2 u_left_size;        // the left image's width, height (pixels)
uniform float u_occluder_margin_m;
bool behindOccluder(vec3 p_left) {
  if (p_left.z <= 1e-4) return false;
  vec2 xy = p_left.xy / p_left.z;
  if (length(xy) > u_left_r_max) return false;
  // OpenCV's distortion (camera_model.hpp's distortNormalized), as tool_warp.vert.glsl's.
  float r2 = dot(xy, xy);
  float radial = (1.0 + r2 * (u_left_k[0] + r2 * (u_left_k[1] + r2 * u_left_k[4]))) /
                 (1.0 + r2 * (u_left_k[5] + r2 * (u_left_k[6] + r2 * u_left_k[7])));
  vec2 d = xy * radial +
           vec2(2.0 * u_left_k[2] * xy.x * xy.y + u_left_k[3] * (r2 + 2.0 * xy.x * xy.x),
                u_left_k[2] * (r2 + 2.0 * xy.y * xy.y) + 2.0 * u_left_k[3] * xy.x * xy.y);
  vec2 uv = u_left_intrinsics.zw + u_left_intrinsics.xy * d;
  // Pixel centres at integers; the map's rows run top-down as the image's.
  vec2 tc = (uv + 0.5) / u_left_size;
  if (any(lessThan(tc, vec2(0.0))) || any(greaterThan(tc, vec2(1.0)))) return false;
  float z = texture(u_occluder, tc).r;
  return z > 0.0 && z < p_left.z - u_occluder_margin_m;
}
