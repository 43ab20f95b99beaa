#version 330 core
// The paper's dotted red highlight: dashes along the display's diagonals, as the composite draws.
uniform float u_dash;  // display pixels per dash
uniform vec3 u_outline_colour;
out vec4 o_colour;
void main() {
  if ((int(floor((gl_FragCoord.x + gl_FragCoord.y) / u_dash)) & 1) != 0) discard;
  o_colour = vec4(u_outline_colour, 1.0);
}
