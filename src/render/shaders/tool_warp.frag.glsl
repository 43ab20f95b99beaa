#version 330 core
// The vertex warp's tool colour with its opacity, blended (SRC_ALPHA, ONE_MINUS_SRC_ALPHA) over
// the image in the display. Built a second time with SARPD_OCCLUDER defined and
// occluder.frag.glsl inserted: a fragment behind what the left camera sees keeps only a share
// of its opacity.
in vec3 v_colour;
in vec3 v_p_left;  // the fragment's point in the left camera (vision frame, metres)
uniform float u_alpha;
#ifdef SARPD_OCCLUDER
uniform float u_occluded_alpha;
#endif
out vec4 o_colour;
void main() {
  float alpha = u_alpha;
#ifdef SARPD_OCCLUDER
  if (behindOccluder(v_p_left)) alpha *= u_occluded_alpha;
#endif
  o_colour = vec4(v_colour, alpha);
}
