#pragma once
// Private: GLSL sources of the renderer (GLSL 4.50 core).

namespace omnipitch::shaders {

// Scene geometry into one cube face: color and surface id.
inline constexpr const char* kSceneVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
uniform mat4 u_clip_from_model;
uniform mat4 u_field_from_model;
out vec3 v_field_position;
out vec3 v_normal;
out vec3 v_color;
void main() {
  gl_Position = u_clip_from_model * vec4(a_position, 1.0);
  v_field_position = (u_field_from_model * vec4(a_position, 1.0)).xyz;
  v_normal = mat3(u_field_from_model) * a_normal;
  v_color = a_color;
}
)";

inline constexpr const char* kSceneFragment = R"(#version 450 core
in vec3 v_field_position;
in vec3 v_normal;
in vec3 v_color;
uniform uint u_id;
uniform int u_shading;        // 0 flat floor paint, 1 carpet texture, 2 lit solid
uniform float u_texture_amount;
uniform uint u_seed;
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_id;

// Integer hash (a few rounds of xorshift-multiply): the same bits on every platform.
uint hash(uvec3 v) {
  uint h = v.x * 0x8da6b343u ^ v.y * 0xd8163841u ^ v.z * 0xcb1ab31fu;
  h ^= h >> 16; h *= 0x7feb352du; h ^= h >> 15; h *= 0x846ca68bu; h ^= h >> 16;
  return h;
}
float lattice(ivec2 c) { return float(hash(uvec3(uvec2(c), u_seed)) & 0xffffu) / 65535.0; }
// Value noise on a 3 cm lattice plus a 20 cm one: the carpet's texture.
float carpetNoise(vec2 p) {
  float n = 0.0;
  for (int octave = 0; octave < 2; ++octave) {
    float cell = octave == 0 ? 0.03 : 0.2;
    vec2 q = p / cell;
    ivec2 i = ivec2(floor(q));
    vec2 f = q - vec2(i);
    f = f * f * (3.0 - 2.0 * f);
    float a = mix(lattice(i), lattice(i + ivec2(1, 0)), f.x);
    float b = mix(lattice(i + ivec2(0, 1)), lattice(i + ivec2(1, 1)), f.x);
    n += (octave == 0 ? 0.6 : 0.4) * (mix(a, b, f.y) - 0.5) * 2.0;
  }
  return n;
}
void main() {
  vec3 c = v_color;
  if (u_shading == 1) {
    c *= 1.0 + u_texture_amount * carpetNoise(v_field_position.xy);
  } else if (u_shading == 2) {
    vec3 light = normalize(vec3(0.3, 0.2, 1.0));
    c *= 0.55 + 0.45 * abs(dot(normalize(v_normal), light));
  }
  o_color = vec4(c, 1.0);
  o_id = u_id;
}
)";

// A full-screen triangle.
inline constexpr const char* kWarpVertex = R"(#version 450 core
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

// Each output sample: its ray from the table, the cubemap's color and id along it.
inline constexpr const char* kWarpFragment = R"(#version 450 core
uniform sampler2D u_rays;       // xyz: ray direction (robot frame), w: 1 where the mirror is seen
uniform samplerCube u_color;
uniform usamplerCube u_ids;
uniform vec3 u_outside_color;
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_id;
void main() {
  vec4 ray = texelFetch(u_rays, ivec2(gl_FragCoord.xy), 0);
  // Sample unconditionally so that the implicit derivatives (mip level) stay defined.
  vec3 dir = ray.w > 0.5 ? ray.xyz : vec3(0.0, 0.0, -1.0);
  vec4 c = texture(u_color, dir);
  uint id = texture(u_ids, dir).r;
  o_color = ray.w > 0.5 ? c : vec4(u_outside_color, 1.0);
  o_id = ray.w > 0.5 ? id : 0u;
}
)";

}  // namespace omnipitch::shaders
