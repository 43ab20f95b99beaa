#version 330 core
// The vertex warp's tool colour with its opacity, blended (SRC_ALPHA, ONE_MINUS_SRC_ALPHA) over
// the image in the display.
in vec3 v_colour;
uniform float u_alpha;
out vec4 o_colour;
void main() {
  o_colour = vec4(v_colour, u_alpha);
}
