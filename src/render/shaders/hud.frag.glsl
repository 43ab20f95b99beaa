#version 330 core
// The HUD: a premultiplied BGRA texture drawn at u_offset (display pixels, rows top-down),
// blended with ONE, ONE_MINUS_SRC_ALPHA.
uniform sampler2D u_hud;
uniform ivec2 u_offset;
out vec4 o_colour;
void main() {
  o_colour = texelFetch(u_hud, ivec2(gl_FragCoord.xy) - u_offset, 0);
}
