#version 330 core
// World-space vertices with their own colour and pick id (edges, trajectory, plan, markers).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
layout(location = 2) in int a_id;
uniform mat4 u_view_projection;
uniform float u_point_size;
out vec4 v_color;
flat out int v_id;
void main() {
  gl_Position = u_view_projection * vec4(a_position, 1.0);
  gl_PointSize = u_point_size;
  v_color = a_color;
  v_id = a_id;
}
