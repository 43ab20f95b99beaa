#version 330 core
// The tool's colour lit per vertex (tool.vert.glsl) and its code (index + 1) / 255 in alpha: the
// composite looks up the tool's opacity and outline by code, so one RGBA8 target holds everything.
// Built a second time with SARPD_OCCLUDER defined and occluder.frag.glsl inserted: a fragment
// behind what the left camera sees gets its tool's code + 16, the code of its faded opacity.
in vec3 v_colour;
in vec3 v_p_left;  // the fragment's point in the left camera (vision frame, metres)
uniform float u_tool_code;
layout(location = 0) out vec4 o_colour;
void main() {
  float code = u_tool_code;
#ifdef SARPD_OCCLUDER
  if (behindOccluder(v_p_left)) code += 16.0 / 255.0;
#endif
  o_colour = vec4(v_colour, code);
}
