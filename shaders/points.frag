#version 330 core
in vec4 v_color;
in float v_world_z;
uniform int u_pick_id;
uniform float u_clip_above;  // world z above which points are cut away (the ceiling)
layout(location = 0) out vec4 o_color;
layout(location = 1) out int o_id;
void main() {
  if (v_world_z > u_clip_above) discard;
  o_color = v_color;
  o_id = u_pick_id;
}
