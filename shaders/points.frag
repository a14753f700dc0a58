#version 330 core
in vec4 v_color;
uniform int u_pick_id;
layout(location = 0) out vec4 o_color;
layout(location = 1) out int o_id;
void main() {
  o_color = v_color;
  o_id = u_pick_id;
}
