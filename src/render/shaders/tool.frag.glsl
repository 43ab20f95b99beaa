#version 330 core
// The tool's colour lit per vertex (tool.vert.glsl) and its code (index + 1) / 255 in alpha: the
// composite looks up the tool's opacity and outline by code, so one RGBA8 target holds everything.
in vec3 v_colour;
uniform float u_tool_code;
layout(location = 0) out vec4 o_colour;
void main() {
  o_colour = vec4(v_colour, u_tool_code);
}
