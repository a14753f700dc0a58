#version 330 core
in vec2 v_uv;
uniform sampler2D u_cells;
uniform int u_pick_id;
layout(location = 0) out vec4 o_color;
layout(location = 1) out int o_id;
void main() {
  vec4 c = texture(u_cells, v_uv);
  if (c.a < 0.01) discard;  // transparent cells (unknown, when asked) let the points show
  o_color = c;
  o_id = u_pick_id;
}
