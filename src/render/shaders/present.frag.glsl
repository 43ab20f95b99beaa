#version 330 core
// Both eyes into one target: 0 left only, 1 right only, 2 side by side, 3 red-cyan anaglyph.
uniform sampler2D u_left;
uniform sampler2D u_right;
uniform int u_layout;
uniform vec2 u_target_size;
uniform int u_flip_y;  // 1 for a window (GL's rows bottom-up), 0 for offscreen targets
out vec4 o_colour;
void main() {
  vec2 uv = gl_FragCoord.xy / u_target_size;
  if (u_flip_y != 0) uv.y = 1.0 - uv.y;
  vec3 c;
  if (u_layout == 0) {
    c = texture(u_left, uv).rgb;
  } else if (u_layout == 1) {
    c = texture(u_right, uv).rgb;
  } else if (u_layout == 2) {
    c = uv.x < 0.5 ? texture(u_left, vec2(uv.x * 2.0, uv.y)).rgb
                   : texture(u_right, vec2(uv.x * 2.0 - 1.0, uv.y)).rgb;
  } else {
    c = vec3(texture(u_left, uv).r, texture(u_right, uv).gb);
  }
  o_colour = vec4(c, 1.0);
}
