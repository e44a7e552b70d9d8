#pragma once
// Private: GLSL sources of the renderer (GLSL 4.50 core).

#include <string>

// Numbers that the C++ code and the GLSL sources share, written once: as macros, so that
// they paste into the sources' string literals.
#define OMNIPITCH_SHADER_TEXT(x) OMNIPITCH_SHADER_TEXT_(x)
#define OMNIPITCH_SHADER_TEXT_(x) #x
// Depth slices per clear of the cube's depth (CubePass): the faces' depth is cleared once
// every 8 frames; fewer slices clear more often, more leave each slice fewer of a float's
// bits for its exact depths (below).
#define OMNIPITCH_DEPTH_SLICES 8
// The warp's disk as a polygon of this many triangles (kWarpDiskVertex): at 96 the polygon
// overshoots the disk by 1 - cos(pi / 96), 0.05 % of its radius.
#define OMNIPITCH_DISK_SEGMENTS 96

namespace omnipitch::shaders {

// Robots, goals, ball, clutter and the camera robot's body into one cube face: color and
// surface id, and as depth the distance from the viewpoint along the face's axis, in this
// frame's slice of the depth range (see CubePass::draw):
// u_depth_base + x / kDepthSlices, x that distance over the far plane, rounded to 2^-20
// (0.4 mm). Every such sum is exact in a float, so the distance read back is the same
// in every slice.
inline constexpr const char* kObjectVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
uniform mat4 u_clip_from_model;
uniform mat4 u_viewpoint_from_model;  // robot axes, origin at the viewpoint
out vec3 v_normal;
out vec3 v_color;
out vec3 v_position;  // viewpoint frame
void main() {
  gl_Position = u_clip_from_model * vec4(a_position, 1.0);
  v_normal = mat3(u_viewpoint_from_model) * a_normal;
  v_color = a_color;
  v_position = (u_viewpoint_from_model * vec4(a_position, 1.0)).xyz;
}
)";

inline constexpr int kDepthSlices = OMNIPITCH_DEPTH_SLICES;
#define DEPTH_SLICES_DEFINE \
  "#define DEPTH_SLICES " OMNIPITCH_SHADER_TEXT(OMNIPITCH_DEPTH_SLICES) "\n"

inline constexpr const char* kObjectFragment = "#version 450 core\n" DEPTH_SLICES_DEFINE R"(
in vec3 v_normal;
in vec3 v_color;
in vec3 v_position;
uniform uint u_id;
uniform float u_depth_base;  // this frame's slice: [base, base + 1 / slices)
uniform vec2 u_near_far;
uniform vec3 u_face_axis;    // the face's view direction, viewpoint frame
uniform vec3 u_light;  // unit vector towards the light, robot axes
uniform float u_ambient;
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_id;
void main() {
  o_color = vec4(v_color * (u_ambient + (1.0 - u_ambient) * abs(dot(normalize(v_normal), u_light))), 1.0);
  o_id = u_id;
  float x = min(round(dot(v_position, u_face_axis) / u_near_far.y * 1048576.0), 1048575.0) /
            1048576.0;
  // A negative base: the usual depth (the camera robot's body, baked once, wants its
  // precision near the viewpoint).
  gl_FragDepth = u_depth_base < 0.0 ? gl_FragCoord.z : u_depth_base + x * (1.0 / float(DEPTH_SLICES));
}
)";

// The cube's texel a direction falls on, as SampleTables' cubeFace() up to rounding: the face of
// its largest component (of a tie, the later axis), the column along the face's right and the row
// along its up, of the face's own columns and rows (texel (0, 0) at the layer's corner). The faces'
// axes and sizes are uniforms (WarpPass::setFaceUniforms).
#define FACE_TEXEL                                                                        \
  "uniform vec3 u_face_right[6];\n"                                                       \
  "uniform vec3 u_face_up[6];\n"                                                          \
  "uniform vec2 u_face_size[6];\n"                                                        \
  "ivec3 faceTexel(vec3 d) {\n"                                                           \
  "  vec3 a = abs(d);\n"                                                                  \
  "  int axis = a.y >= a.x && a.y >= a.z ? 1 : (a.z >= a.x && a.z >= a.y ? 2 : 0);\n"     \
  "  int f = 2 * axis + (d[axis] < 0.0 ? 1 : 0);\n"                                       \
  "  // As llvmpipe's cube look-up rounds it: 0.5 / |ma| first, then s = sc ima + 0.5.\n" \
  "  float ima = 0.5 / a[axis];\n"                                                        \
  "  vec2 st = vec2(dot(d, u_face_right[f]), dot(d, u_face_up[f])) * ima + 0.5;\n"        \
  "  ivec2 size = ivec2(u_face_size[f]);\n"                                               \
  "  return ivec3(clamp(ivec2(floor(st * u_face_size[f])), ivec2(0), size - 1), f);\n"    \
  "}\n"

// Distance from the viewpoint along unit direction `dir` of what the cube's depth holds at
// `texel` (faceTexel(dir)), or 1e9 where this frame drew nothing: a depth at or past the
// top of its slice is an earlier frame's or the clear's. (Color and id are not cleared
// either; they count only where the depth says this frame drew something.)
#define DEPTH_TO_DISTANCE                                                      \
  DEPTH_SLICES_DEFINE                                                          \
  FACE_TEXEL                                                                   \
  "uniform sampler2DArray u_depth;\n"                                          \
  "uniform vec2 u_near_far;\n"                                                 \
  "uniform float u_depth_base;\n"                                              \
  "float objectDistance(vec3 dir, ivec3 texel) {\n"                            \
  "  float d = texelFetch(u_depth, texel, 0).r;\n"                             \
  "  if (d >= u_depth_base + 1.0 / float(DEPTH_SLICES)) return 1e9;\n"         \
  "  float axial = (d - u_depth_base) * float(DEPTH_SLICES) * u_near_far.y;\n" \
  "  vec3 a = abs(dir);\n"                                                     \
  "  return axial / max(a.x, max(a.y, a.z));\n"                                \
  "}\n"

// The same from the usual perspective depth (near 0.02 m, far 400 m; 1: nothing drawn), as
// the camera robot's body is drawn once.
#define PERSPECTIVE_DEPTH_TO_DISTANCE                                    \
  FACE_TEXEL                                                             \
  "uniform sampler2DArray u_depth;\n"                                    \
  "uniform vec2 u_near_far;\n"                                           \
  "float objectDistance(vec3 dir, ivec3 texel) {\n"                      \
  "  float d = texelFetch(u_depth, texel, 0).r;\n"                       \
  "  if (d >= 1.0) return 1e9;\n"                                        \
  "  float n = u_near_far.x, f = u_near_far.y;\n"                        \
  "  float z_eye = 2.0 * n * f / (f + n - (2.0 * d - 1.0) * (f - n));\n" \
  "  vec3 a = abs(dir);\n"                                               \
  "  return z_eye / max(a.x, max(a.y, a.z));\n"                          \
  "}\n"

// Once per renderer, the table of what each sample sees that never changes (the warp's
// u_samples): the camera robot's own body is fixed in the robot frame, so a sample sees it
// or it does not. Where it does (nearer than the floor; nothing else can come between the
// mirror and the robot's own body): its color (packed RGBA8), its id, 0 and the marker -1
// as the last float. Elsewhere the sample's floor point (x, y), its distance and its
// footprint, -2 where the sample sees no floor. Floats are stored as their bits.
inline constexpr const char* kBakeFragment = "#version 450 core\n" PERSPECTIVE_DEPTH_TO_DISTANCE R"(
uniform sampler2D u_rays;
uniform sampler2D u_floor;
uniform sampler2DArray u_color;
uniform usampler2DArray u_ids;
layout(location = 0) out uvec4 o_sample;
void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec4 ray = texelFetch(u_rays, px, 0);
  vec4 fl = texelFetch(u_floor, px, 0);
  vec3 dir = ray.w > 0.5 ? ray.xyz : vec3(0.0, 0.0, -1.0);
  ivec3 texel = faceTexel(dir);
  float body = ray.w > 0.5 ? objectDistance(dir, texel) : 1e9;
  bool floor_seen = fl.w > 0.0;
  if (body < 1e8 && (!floor_seen || body < fl.z)) {
    o_sample = uvec4(packUnorm4x8(texelFetch(u_color, texel, 0)), texelFetch(u_ids, texel, 0).r, 0u,
                     floatBitsToUint(-1.0));
  } else {
    o_sample = uvec4(floatBitsToUint(fl.xyz), floatBitsToUint(floor_seen ? fl.w : -2.0));
  }
}
)";

// A full-screen triangle.
inline constexpr const char* kWarpVertex = R"(#version 450 core
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

// The warp's geometry: a fan of kDiskSegments triangles around the disk that holds every
// sample that sees the mirror (u_disk: center and radius in window coordinates). The
// samples outside it never change and keep what the output was cleared to; shading them,
// up to their early return, was a sixth of the warp pass.
inline constexpr int kDiskSegments = OMNIPITCH_DISK_SEGMENTS;
inline constexpr const char* kWarpDiskVertex =
    "#version 450 core\n#define DISK_SEGMENTS " OMNIPITCH_SHADER_TEXT(OMNIPITCH_DISK_SEGMENTS) R"(
uniform vec3 u_disk;      // center x, y and radius, window coordinates
uniform vec2 u_viewport;  // width and height, samples
void main() {
  int corner = gl_VertexID % 3;
  float step = 6.283185307179586 / float(DISK_SEGMENTS);
  float a = step * float(gl_VertexID / 3 + (corner == 2 ? 1 : 0));
  // The polygon's edges touch the circle from outside.
  vec2 p = u_disk.xy + (corner == 0 ? vec2(0.0) : u_disk.z / cos(0.5 * step) * vec2(cos(a), sin(a)));
  gl_Position = vec4(2.0 * p / u_viewport - 1.0, 0.0, 1.0);
}
)";

// Each output sample. The floor is shaded here: the sample's floor point (fixed in the
// robot frame, precomputed from the mirror model) is moved into the field frame and the
// paint's distance there (of the field's line elements, or read from the baked table with
// floor_shading baked) gives its coverage, anti-aliased over the sample's footprint.
// Objects come from the cube and win where they are nearer than the floor along the ray.
//
// Element counts the warp shader's uniform arrays hold; the renderer checks the field
// against them (FieldLineTable). Every field in scenes/ has 17 segments, 5 or 7 arcs (a lab
// field's penalty arcs) and 3 disks: room for fields with more markings, and all of them
// together within the 64 bits a candidate-grid cell holds (kMaxElements, LineGrid).
inline constexpr int kMaxSegments = 48;
inline constexpr int kMaxArcs = 16;
inline constexpr int kMaxDisks = 8;
inline constexpr int kMaxElements = 64;  // two 32-bit words a cell

// `baked`: the lines' coverage from PaintDistanceTexture instead (floor_shading "baked").
inline std::string warpFragment(bool baked) {
  return std::string("#version 450 core\n") + (baked ? "#define BAKED_FLOOR\n" : "") +
         DEPTH_TO_DISTANCE R"(
#define MAX_SEGMENTS )" +
         std::to_string(kMaxSegments) + R"(
#define MAX_ARCS )" +
         std::to_string(kMaxArcs) + R"(
#define MAX_DISKS )" +
         std::to_string(kMaxDisks) + R"(
uniform sampler2D u_rays;    // xyz: ray direction (robot frame); w: 1 where the mirror is seen
uniform usampler2D u_samples;  // kBakeFragment's table: the own body's color and id, or the
                               // floor point (robot frame), its distance from the viewpoint
                               // and the sample's footprint on the floor (metres)
uniform sampler2DArray u_color;
uniform usampler2DArray u_ids;
uniform vec2 u_field_t;      // field_from_robot
uniform vec2 u_field_r;      // (cos theta, sin theta)
uniform vec2 u_carpet_half;  // half extent of the carpet texture (field plus border)
uniform vec2 u_carpet_end;   // where the carpet ends: the border, or the innermost run-off edge
uniform float u_half_width;  // half the line width
uniform int u_num_segments;
uniform vec4 u_segments[MAX_SEGMENTS];  // a.xy, b.xy
uniform uint u_segment_ids[MAX_SEGMENTS];
uniform int u_num_arcs;
uniform vec4 u_arcs[MAX_ARCS];          // center.xy, radius, unused
uniform vec2 u_arc_angles[MAX_ARCS];    // start, sweep
uniform uint u_arc_ids[MAX_ARCS];
uniform int u_num_disks;
uniform vec3 u_disks[MAX_DISKS];        // center.xy, radius
uniform uint u_disk_ids[MAX_DISKS];
uniform vec3 u_carpet_color;
uniform vec3 u_hall_color;
uniform vec3 u_line_color;
uniform vec3 u_outside_color;
uniform vec3 u_sky_color;
uniform sampler2D u_carpet_texture;  // over the carpet, each in [0, 1]: r the carpet's
                                     // brightness, g the light on the floor, b the paint
                                     // a line lost; offset + scale x texel gives each factor
uniform vec3 u_carpet_offset;
uniform vec3 u_carpet_scale;
uniform uint u_carpet_id;
// Which elements can touch each 0.25 m cell of the floor (bit i: element i, counting the
// segments, then the arcs, then the disks): samples whose footprint is at most twice
// u_grid_margin only evaluate those. The grid covers the paint plus the margin.
uniform usampler2D u_grid;
uniform vec2 u_grid_origin;
uniform float u_grid_cell;
uniform float u_grid_margin;
// The paint's distance baked (PaintDistanceTexture): r the signed distance to the nearest
// paint, g its half-width; and its surface id.
uniform sampler2D u_paint_distance;
uniform usampler2D u_paint_ids;
uniform vec2 u_paint_size;  // metres the textures span, centred on the field
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_id;

// Signed paint distances (negative on the paint), as in field/field_model.cpp: straight
// lines are rectangles reaching half a width past their ends, arcs bands around their
// centerline.
float segmentPaint(vec2 p, vec4 s) {
  vec2 ab = s.zw - s.xy;
  float len = length(ab);
  vec2 dir = ab / len;
  vec2 d = p - 0.5 * (s.xy + s.zw);
  vec2 q = vec2(abs(dot(d, dir)) - 0.5 * len - u_half_width, abs(d.x * dir.y - d.y * dir.x) - u_half_width);
  return length(max(q, 0.0)) + min(max(q.x, q.y), 0.0);
}
float arcPaint(vec2 p, vec4 arc, vec2 angles) {
  vec2 d = p - arc.xy;
  float centerline = abs(length(d) - arc.z);
  // Only a part of a circle needs the angle (beyond its ends: the nearer end); a whole
  // one skips the arctangent, and llvmpipe skips a branch no sample of a block takes.
  if (angles.y < 6.2831853) {
    float phi = atan(d.y, d.x) - angles.x;
    phi -= 6.283185307179586 * floor(phi / 6.283185307179586);
    if (phi > angles.y) {
      vec2 e0 = arc.xy + arc.z * vec2(cos(angles.x), sin(angles.x));
      vec2 e1 = arc.xy + arc.z * vec2(cos(angles.x + angles.y), sin(angles.x + angles.y));
      centerline = min(length(p - e0), length(p - e1));
    }
  }
  return centerline - u_half_width;
}
// The share of a cell `cell` wide, centred `signed_distance` from the paint, that a band
// of half-width `half_width` covers (box filter across the band): 1 deep inside, 1/2 on
// the edge, width / cell for a band thinner than the cell.
float coverage(float signed_distance, float half_width, float cell) {
  float c = max(signed_distance + half_width, 0.0);  // distance from the band's middle
  return clamp((min(c + 0.5 * cell, half_width) - max(c - 0.5 * cell, -half_width)) / cell, 0.0, 1.0);
}

void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec4 ray = texelFetch(u_rays, px, 0);
  if (ray.w < 0.5) {
    o_color = vec4(u_outside_color, 1.0);
    o_id = 0u;
    return;
  }
  uvec4 fixed_part = texelFetch(u_samples, px, 0);
  vec4 fl = uintBitsToFloat(fixed_part);
  if (fl.w == -1.0) {  // the camera robot's own body
    o_color = unpackUnorm4x8(fixed_part.x);
    o_id = fixed_part.y;
    return;
  }
  // Color and id are fetched only where the depth holds an object, from its texel.
  ivec3 texel = faceTexel(ray.xyz);
  float object_distance = objectDistance(ray.xyz, texel);
  bool object = object_distance < 1e8;
  vec4 object_color = object ? texelFetch(u_color, texel, 0) : vec4(0.0);
  uint object_id = object ? texelFetch(u_ids, texel, 0).r : 0u;
  if (fl.w <= 0.0 || object_distance < fl.z) {
    // An object, or nothing (the hall's walls are clutter; the clear color is the sky).
    o_color = object_id != 0u ? object_color : vec4(u_sky_color, 1.0);
    o_id = object_id;
    return;
  }
  vec2 p = vec2(u_field_r.x * fl.x - u_field_r.y * fl.y, u_field_r.y * fl.x + u_field_r.x * fl.y) + u_field_t;
#ifdef BAKED_FLOOR
  // The nearest paint covers the sample most (PaintDistanceTexture); beyond the texture,
  // its edge's distance plus the way there.
  vec2 uv = 0.5 + p / u_paint_size;
  vec2 inside = clamp(p, -0.5 * u_paint_size, 0.5 * u_paint_size);
  vec2 nearest = textureLod(u_paint_distance, uv, 0.0).rg;
  float covered = coverage(nearest.r + length(p - inside), nearest.g, fl.w);
  uint line_id = textureLod(u_paint_ids, uv, 0.0).r;
#else
  float covered = 0.0;
  uint line_id = 0u;
  uvec2 candidates = uvec2(0xffffffffu);
  if (0.5 * fl.w <= u_grid_margin) {
    ivec2 cell = ivec2(floor((p - u_grid_origin) / u_grid_cell));
    ivec2 size = textureSize(u_grid, 0);
    candidates = all(greaterThanEqual(cell, ivec2(0))) && all(lessThan(cell, size))
                     ? texelFetch(u_grid, cell, 0).rg : uvec2(0u);
  }
  int num_arc_end = u_num_segments + u_num_arcs;
  int num_end = num_arc_end + u_num_disks;
  for (int word = 0; word < 2; ++word) {
    uint bits = candidates[word];
    while (bits != 0u) {
      int i = 32 * word + findLSB(bits);
      bits &= bits - 1u;
      if (i >= num_end) break;
      float c;
      uint id;
      if (i < u_num_segments) {
        c = coverage(segmentPaint(p, u_segments[i]), u_half_width, fl.w);
        id = u_segment_ids[i];
      } else if (i < num_arc_end) {
        int k = i - u_num_segments;
        c = coverage(arcPaint(p, u_arcs[k], u_arc_angles[k]), u_half_width, fl.w);
        id = u_arc_ids[k];
      } else {
        int k = i - num_arc_end;
        c = coverage(length(p - u_disks[k].xy) - u_disks[k].z, u_disks[k].z, fl.w);
        id = u_disk_ids[k];
      }
      if (c > covered) { covered = c; line_id = id; }
    }
  }
#endif
  bool on_carpet = abs(p.x) <= u_carpet_end.x && abs(p.y) <= u_carpet_end.y;
  vec3 floor_look = on_carpet ? u_carpet_offset + u_carpet_scale *
                                  texture(u_carpet_texture, 0.5 + 0.5 * p / u_carpet_half).rgb
                              : vec3(1.0);
  vec3 base = on_carpet ? u_carpet_color * floor_look.r : u_hall_color;
  covered *= floor_look.b;
  o_color = vec4(floor_look.g * mix(base, u_line_color, covered), 1.0);
  // A sample shows a line when paint covers a visible share of its cell: 2 % is 2-3 grey
  // levels of contrast. (Near the horizon a cell spans hundreds of metres and holds some
  // paint, but none of it shows.)
  o_id = covered >= 0.02 ? line_id : (on_carpet ? u_carpet_id : 0u);
}
)";
}

}  // namespace omnipitch::shaders
