#version 330 core
// Paper §II-B: for each display pixel, sample the pinhole render through the distortion map and
// blend the tools over the image with their opacity; add a dotted outline along the inside of the
// mask's edge. The target already holds the image, so pixels without a tool are discarded after
// two fetches (most of a scissor rectangle is not tool).
uniform sampler2D u_image;   // RGBA, texelFetch
uniform sampler2D u_map;     // RGBA8: (canvas pixel - display pixel), 16-bit fixed point in RG, BA
uniform float u_map_scale;   // fixed-point units per pixel
uniform float u_map_offset;  // the code of a zero offset; 65535: no canvas pixel
uniform sampler2D u_canvas;  // lit tool colour (rgb), tool code (a * 255; 0: no tool)
const int kCodes = 32;  // 2 (kMaxTools + 1) (distortion_pass.hpp): + 16 behind an occluder
uniform float u_tool_alpha[kCodes];    // opacity per code (0 for code 0)
uniform float u_tool_outline[kCodes];  // 1: the tool gets the outline
uniform vec2 u_canvas_size;
uniform int u_outline_enabled;
uniform float u_outline_offset;  // canvas pixels
uniform float u_dash;            // display pixels per dash
uniform vec3 u_outline_colour;
out vec4 o_colour;

// The canvas holds nothing but this frame's tools (the renderer clears what it drew before).
// llvmpipe's texelFetch is far cheaper than a filtered texture(), and llvmpipe runs the whole
// shader whatever discard and branches say, so every fetch counts: the canvas is read once, as
// the four texels of the bilinear footprint, and filtered here.
ivec2 g_max;

int codeAt(ivec2 i) {
  return int(texelFetch(u_canvas, i, 0).a * 255.0 + 0.5);
}

float coverageNearest(vec2 m) {
  return codeAt(clamp(ivec2(floor(m + 0.5)), ivec2(0), g_max)) > 0 ? 1.0 : 0.0;
}

// One canvas texel: premultiplied colour and (coverage, outline flag).
void texel(ivec2 i, out vec4 premultiplied, out vec2 mask) {
  vec4 t = texelFetch(u_canvas, i, 0);
  int code = min(int(t.a * 255.0 + 0.5), kCodes - 1);
  float a = u_tool_alpha[code];
  premultiplied = vec4(t.rgb * a, a);
  mask = vec2(code > 0 ? 1.0 : 0.0, u_tool_outline[code]);
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 code = floor(texelFetch(u_map, p, 0) * 255.0 + 0.5);
  vec2 e = vec2(code.r + 256.0 * code.g, code.b + 256.0 * code.a);
  if (e.x == 65535.0) discard;
  // Canvas pixel in OpenCV's convention (centres at integers).
  vec2 m = vec2(p) + (e - u_map_offset) / u_map_scale;
  g_max = ivec2(u_canvas_size) - 1;
  vec2 f = floor(m);
  vec2 w = m - f;
  ivec2 i0 = clamp(ivec2(f), ivec2(0), g_max);
  ivec2 i1 = clamp(ivec2(f) + 1, ivec2(0), g_max);
  vec4 c00, c10, c01, c11;
  vec2 m00, m10, m01, m11;
  texel(i0, c00, m00);
  texel(ivec2(i1.x, i0.y), c10, m10);
  texel(ivec2(i0.x, i1.y), c01, m01);
  texel(i1, c11, m11);
  if (m00.x + m10.x + m01.x + m11.x <= 0.0) discard;
  vec2 mask = mix(mix(m00, m10, w.x), mix(m01, m11, w.x), w.y);
  vec4 tool = mix(mix(c00, c10, w.x), mix(c01, c11, w.x), w.y);
  vec3 image = texelFetch(u_image, p, 0).rgb;
  // alpha = 0 gives image * 1 + 0: the image bit for bit.
  vec3 c = image * (1.0 - tool.a) + tool.rgb;
  if (u_outline_enabled != 0 && mask.y > 0.25 && mask.x >= 0.5) {
    float o = u_outline_offset;
    float lo = min(min(coverageNearest(m + vec2(o, 0.0)), coverageNearest(m - vec2(o, 0.0))),
                   min(coverageNearest(m + vec2(0.0, o)), coverageNearest(m - vec2(0.0, o))));
    bool dotted = (int(floor((gl_FragCoord.x + gl_FragCoord.y) / u_dash)) & 1) == 0;
    if (lo < 0.5 && dotted) c = u_outline_colour;
  }
  o_colour = vec4(c, 1.0);
}
