#version 330 core
// A scan's points in its own frame; u_model places them (so a pose change never re-uploads).
layout(location = 0) in vec3 a_position;
layout(location = 1) in float a_intensity;

uniform mat4 u_view_projection;
uniform mat4 u_model;
uniform int u_coloring;     // 0 height, 1 intensity, 2 the layer colour, 3 the layer's value
uniform vec4 u_color;       // layer colour (mode 2, and the alpha of every mode)
uniform vec2 u_range;       // value range mapped onto the ramp (height, intensity or value)
uniform float u_value;      // mode 3: e.g. the correction size of the scan in metres
uniform float u_point_size;
uniform float u_clip_above;  // world z above which points are cut away (the ceiling)

out vec4 v_color;

//#include colormap.glsl

void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  // The ceiling cut here rather than with discard in points.frag (which would turn off the early
  // depth test): a point outside the clip volume is dropped before rasterisation.
  gl_Position = world.z > u_clip_above ? vec4(2.0, 2.0, 2.0, 1.0) : u_view_projection * world;
  gl_PointSize = u_point_size;
  float span = max(u_range.y - u_range.x, 1e-6);
  if (u_coloring == 0) {
    v_color = vec4(mapstationRamp((world.z - u_range.x) / span), u_color.a);
  } else if (u_coloring == 1) {
    v_color = vec4(mapstationRamp((a_intensity - u_range.x) / span), u_color.a);
  } else if (u_coloring == 3) {
    v_color = vec4(mapstationRamp((u_value - u_range.x) / span), u_color.a);
  } else {
    v_color = u_color;
  }
}
