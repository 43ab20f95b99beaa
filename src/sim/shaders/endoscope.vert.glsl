#version 330 core
// The simulated endoscope's geometry pass: every object (tool part, board, peg, ring, tissue).
layout(location = 0) in vec3 a_position;  // object frame, metres
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model_view;  // object -> GL eye (rigid)
uniform mat4 u_projection;  // glProjectionFromVisionIntrinsics of the pinhole canvas
out vec3 v_position_eye;
out vec3 v_normal_eye;
out vec2 v_object_xy;  // for the tissue texture, which is laid out in its plane's xy
void main() {
  vec4 p = u_model_view * vec4(a_position, 1.0);
  v_position_eye = p.xyz;
  v_normal_eye = mat3(u_model_view) * a_normal;
  v_object_xy = a_position.xy;
  gl_Position = u_projection * p;
}
