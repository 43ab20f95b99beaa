#version 330 core
// Blinn-Phong with a headlight at the camera (the endoscope's light is next to its lenses),
// evaluated per vertex: llvmpipe pays per fragment, and the tool meshes are fine enough that
// interpolated lighting looks the same.
layout(location = 0) in vec3 a_position;  // link frame, metres
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model_view;  // link -> GL eye
uniform mat4 u_projection;  // glProjectionFromVisionIntrinsics of the pinhole canvas
uniform mat4 u_left_from_eye;  // this eye's camera -> the left camera, vision frames
uniform vec3 u_colour;      // linear RGB of the tool
uniform float u_ambient;
uniform float u_specular;
uniform float u_shininess;
out vec3 v_colour;
out vec3 v_p_left;  // for the occluded overlay (occluder.frag.glsl)
void main() {
  vec4 p = u_model_view * vec4(a_position, 1.0);
  v_p_left = (u_left_from_eye * vec4(p.x, -p.y, -p.z, 1.0)).xyz;  // GL eye -> vision
  // Rigid model-view: the rotation part transforms normals.
  vec3 n = normalize(mat3(u_model_view) * a_normal);
  vec3 v = normalize(-p.xyz);
  if (dot(n, v) < 0.0) n = -n;  // no culling (see gl_camera.hpp): light both faces
  // Headlight: the light direction is the view direction, so the half vector is v too.
  float diffuse = max(dot(n, v), 0.0);
  float spec = pow(diffuse, u_shininess);
  v_colour = clamp(u_colour * (u_ambient + (1.0 - u_ambient) * diffuse) + vec3(u_specular * spec),
                   0.0, 1.0);
  gl_Position = u_projection * p;
}
