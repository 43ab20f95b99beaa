#version 330 core
layout(location = 0) in vec3 a_position;  // link frame, metres
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model_view;   // link -> GL eye
uniform mat4 u_projection;   // glProjectionFromVisionIntrinsics of the pinhole canvas
out vec3 v_position_eye;
out vec3 v_normal_eye;
void main() {
  vec4 p = u_model_view * vec4(a_position, 1.0);
  v_position_eye = p.xyz;
  // Rigid model-view: the rotation part transforms normals.
  v_normal_eye = mat3(u_model_view) * a_normal;
  gl_Position = u_projection * p;
}
