#include "shaders.h"

namespace ovallab::render::detail {

// ovals: one instanced quad per oval; the fragment shader evaluates the four-arc outline exactly
// (signed distance in the body frame) and smooths the edge over one pixel.
const char* const k_oval_vs = R"(#version 330 core
layout(location = 0) in vec4 i_pose;    // centre x, y (m), cos theta, sin theta
layout(location = 1) in vec4 i_shape;   // a, b, r (m), side-arc radius R (0: disk, < 0: stadium)
layout(location = 2) in vec4 i_colour;  // fill
uniform vec4 u_world_to_ndc;            // ndc = xy * u.xy + u.zw
uniform float u_m_per_px;
uniform vec2 u_offset;                  // periodic image shift (m)
out vec2 v_local;
out vec2 v_world;
flat out vec4 v_shape;
flat out vec4 v_colour;
void main() {
  vec2 corner = vec2((gl_VertexID & 1) == 0 ? -1.0 : 1.0, (gl_VertexID & 2) == 0 ? -1.0 : 1.0);
  // pad by 0.75 px: every pixel centre with coverage (distance < 0.5 px) is inside the quad, and
  // no more; fill is what the software rasteriser pays for with thousands of grains
  vec2 local = corner * (i_shape.xy + 0.75 * u_m_per_px);
  vec2 world = i_pose.xy + u_offset +
               vec2(i_pose.z * local.x - i_pose.w * local.y, i_pose.w * local.x + i_pose.z * local.y);
  v_local = local;
  v_world = world;
  v_shape = i_shape;
  v_colour = i_colour;
  gl_Position = vec4(world * u_world_to_ndc.xy + u_world_to_ndc.zw, 0.0, 1.0);
}
)";

const char* const k_oval_fs = R"(#version 330 core
in vec2 v_local;
in vec2 v_world;
flat in vec4 v_shape;
flat in vec4 v_colour;
uniform float u_m_per_px;
uniform vec4 u_h_inv;   // inverse cell matrix, row-major
uniform vec4 u_clip;    // fractional clip box lo0, lo1, hi0, hi1
out vec4 o_colour;

// signed distance (m) to the four-arc oval, by symmetry fold to the first quadrant: the line
// through the side-arc centre (0, b - R) and the end-arc centre (a - r, 0) separates the end arc
// from the side arc; on either side the distance to that arc's circle is exact near the outline
float oval_sd(vec2 p, vec4 s) {
  vec2 q = abs(p);
  float a = s.x, b = s.y, r = s.z, R = s.w;
  if (R == 0.0) return length(q) - a;
  vec2 ce = vec2(a - r, 0.0);
  if (R < 0.0) return q.x > ce.x ? length(q - ce) - r : q.y - b;
  vec2 cs = vec2(0.0, b - R);
  vec2 d = ce - cs;
  float side = d.x * (q.y - cs.y) - d.y * (q.x - cs.x);
  return side < 0.0 ? length(q - ce) - r : length(q - cs) - R;
}

void main() {
  vec2 f = vec2(dot(u_h_inv.xy, v_world), dot(u_h_inv.zw, v_world));
  if (f.x < u_clip.x || f.y < u_clip.y || f.x >= u_clip.z || f.y >= u_clip.w) discard;
  float sd = oval_sd(v_local, v_shape) / u_m_per_px;  // px
  float coverage = clamp(0.5 - sd, 0.0, 1.0);
  if (coverage <= 0.0) discard;
  // a darker rim and a thin line along the long axis (a radius for disks) show orientation
  float b_px = v_shape.y / u_m_per_px;
  float rim_px = min(1.2, 0.15 * b_px);
  float rim = clamp(sd + rim_px + 0.5, 0.0, 1.0);
  float axis = 0.0;
  if (b_px > 3.0) {
    axis = clamp(0.6 - abs(v_local.y) / u_m_per_px, 0.0, 1.0);
    if (v_shape.w == 0.0 && v_local.x < 0.0) axis = 0.0;
  }
  vec3 fill = v_colour.rgb * (1.0 - 0.5 * rim);
  // the axis line darkens light fills and lightens dark ones, so it shows on every map colour
  float luminance = dot(v_colour.rgb, vec3(0.299, 0.587, 0.114));
  vec3 line = luminance < 0.25 ? vec3(1.0) : vec3(0.0);
  o_colour = vec4(mix(fill, line, 0.35 * axis), coverage);
}
)";

// force chains: one instanced capsule per chain piece, width in pixels
const char* const k_chain_vs = R"(#version 330 core
layout(location = 0) in vec4 i_ends;        // x0, y0, x1, y1 (m), inside the cell
layout(location = 1) in float i_half_width; // px
layout(location = 2) in vec4 i_colour;
uniform vec4 u_world_to_ndc;
uniform vec2 u_viewport;   // px
uniform float u_m_per_px;
uniform vec2 u_offset;
out vec2 v_seg;            // along, across (px), from the first end
out vec2 v_world;
flat out float v_len;
flat out float v_half_width;
flat out vec4 v_colour;
vec2 to_px(vec2 w) { return (w * u_world_to_ndc.xy + u_world_to_ndc.zw) * 0.5 * u_viewport; }
void main() {
  vec2 w0 = i_ends.xy + u_offset;
  vec2 p0 = to_px(w0);
  vec2 d = to_px(i_ends.zw + u_offset) - p0;
  float len = length(d);
  vec2 t = len > 1e-6 ? d / len : vec2(1.0, 0.0);
  vec2 n = vec2(-t.y, t.x);
  float e = i_half_width + 0.75;  // covers every pixel centre with coverage, as for the ovals
  vec2 along = vec2((gl_VertexID & 1) == 0 ? -e : len + e, (gl_VertexID & 2) == 0 ? -e : e);
  vec2 off = t * along.x + n * along.y;
  v_seg = along;
  v_world = w0 + off * u_m_per_px;
  v_len = len;
  v_half_width = i_half_width;
  v_colour = i_colour;
  gl_Position = vec4((p0 + off) / (0.5 * u_viewport), 0.0, 1.0);
}
)";

const char* const k_chain_fs = R"(#version 330 core
in vec2 v_seg;
in vec2 v_world;
flat in float v_len;
flat in float v_half_width;
flat in vec4 v_colour;
uniform vec4 u_h_inv;
uniform vec4 u_clip;
out vec4 o_colour;
void main() {
  vec2 f = vec2(dot(u_h_inv.xy, v_world), dot(u_h_inv.zw, v_world));
  if (f.x < u_clip.x || f.y < u_clip.y || f.x >= u_clip.z || f.y >= u_clip.w) discard;
  // distance to the segment: round caps join the pieces of a chain at the grain centres
  float d = length(vec2(max(max(-v_seg.x, v_seg.x - v_len), 0.0), v_seg.y));
  float coverage = clamp(v_half_width + 0.5 - d, 0.0, 1.0);
  if (coverage <= 0.0) discard;
  o_colour = vec4(v_colour.rgb, v_colour.a * coverage);
}
)";

// 2d overlay (text, plots, colour bar) in pixels, top-left origin. uv.x >= 0: glyph coverage
// from the font atlas; uv.x < 0: solid, with edge smoothing alpha = clamp(-uv.x - 1 - |uv.y|)
const char* const k_canvas_vs = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_colour;
uniform vec2 u_viewport;
out vec2 v_uv;
out vec4 v_colour;
void main() {
  v_uv = a_uv;
  v_colour = a_colour;
  gl_Position = vec4(a_pos.x / u_viewport.x * 2.0 - 1.0, 1.0 - a_pos.y / u_viewport.y * 2.0, 0.0, 1.0);
}
)";

const char* const k_canvas_fs = R"(#version 330 core
in vec2 v_uv;
in vec4 v_colour;
uniform sampler2D u_atlas;
out vec4 o_colour;
void main() {
  float coverage = v_uv.x >= 0.0 ? texture(u_atlas, v_uv).r
                                 : clamp(-v_uv.x - 1.0 - abs(v_uv.y), 0.0, 1.0);
  o_colour = vec4(v_colour.rgb, v_colour.a * coverage);
}
)";

}  // namespace ovallab::render::detail
