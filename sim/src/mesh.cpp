#include "omnipitch/sim/mesh.hpp"

#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <vector>

#include "omnipitch/common/json_reader.hpp"

namespace omnipitch {
namespace {

std::array<float, 3> f3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

void appendTriangle(Mesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const Eigen::Vector3d& c, const Eigen::Vector3d& color) {
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  for (const Eigen::Vector3d* p : {&a, &b, &c}) mesh.vertices.push_back({f3(*p), f3(n), f3(color)});
}

void appendQuad(Mesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                const Eigen::Vector3d& c, const Eigen::Vector3d& d, const Eigen::Vector3d& color) {
  appendTriangle(mesh, a, b, c, color);
  appendTriangle(mesh, a, c, d, color);
}

}  // namespace

void appendBox(Mesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
               const Eigen::Vector3d& color) {
  const auto corner = [&](int i) {
    return Eigen::Vector3d(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                           i & 4 ? hi.z() : lo.z());
  };
  // Faces wound counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    appendQuad(mesh, corner(f[0]), corner(f[1]), corner(f[2]), corner(f[3]), color);
}

void appendPrism(Mesh& mesh, int sides, const Eigen::Vector2d& center, double radius, double z0,
                 double z1, const Eigen::Vector3d& color) {
  const auto corner = [&](int k, double z) {
    const double a = 2 * M_PI * (k + 0.5) / sides;
    return Eigen::Vector3d(center.x() + radius * std::cos(a), center.y() + radius * std::sin(a), z);
  };
  const Eigen::Vector3d bottom(center.x(), center.y(), z0), top(center.x(), center.y(), z1);
  for (int k = 0; k < sides; ++k) {
    const Eigen::Vector3d a0 = corner(k, z0), b0 = corner(k + 1, z0), a1 = corner(k, z1),
                          b1 = corner(k + 1, z1);
    appendQuad(mesh, a0, b0, b1, a1, color);
    appendTriangle(mesh, top, a1, b1, color);
    appendTriangle(mesh, bottom, b0, a0, color);
  }
}

const char* postureName(Posture posture) {
  switch (posture) {
    case Posture::kStanding:
      return "standing";
    case Posture::kSitting:
      return "sitting";
    case Posture::kKneeling:
      return "kneeling";
  }
  return "unknown";
}

std::optional<Posture> parsePosture(const std::string& name) {
  for (const Posture p : {Posture::kStanding, Posture::kSitting, Posture::kKneeling})
    if (name == postureName(p)) return p;
  return std::nullopt;
}

void appendPerson(Mesh& mesh, Posture posture, const Eigen::Vector3d& size,
                  const Eigen::Vector3d& clothes) {
  const double X = size.x(), Y = size.y(), H = size.z();
  const double R = std::min(Y, 1.5 * X);  // the limbs' and the head's radii scale with it
  const Eigen::Vector3d legs = 0.45 * clothes, skin(0.62, 0.45, 0.36), chair(0.12, 0.12, 0.13);
  // A box in fractions of the person's box (x, y in -0.5 .. 0.5, z in 0 .. 1), a limb
  // (a prism) at such a place with its radius in fractions of R.
  const auto box = [&](double x0, double x1, double y0, double y1, double z0, double z1,
                       const Eigen::Vector3d& color) {
    appendBox(mesh, {x0 * X, y0 * Y, z0 * H}, {x1 * X, y1 * Y, z1 * H}, color);
  };
  const auto limb = [&](double x, double y, double radius, double z0, double z1,
                        const Eigen::Vector3d& color) {
    appendPrism(mesh, 8, {x * X, y * Y}, radius * R, z0 * H, z1 * H, color);
  };
  const auto head = [&](double x, double neck_z, double chin_z) {
    limb(x, 0, 0.1, neck_z, chin_z, skin);
    appendPrism(mesh, 12, {x * X, 0}, 0.2 * R, chin_z * H, H, skin);
  };
  switch (posture) {
    case Posture::kStanding:  // 0.3 x 0.5 x 1.75 m, say
      for (const double side : {-1.0, 1.0}) {
        limb(0, 0.2 * side, 0.15, 0, 0.5, legs);
        limb(0, 0.4 * side, 0.09, 0.47, 0.81, clothes);
      }
      box(-0.4, 0.4, -0.3, 0.3, 0.5, 0.82, clothes);
      head(0, 0.82, 0.86);
      break;
    case Posture::kSitting:  // on a chair, 0.6 x 0.5 x 1.3 m
      for (const double side : {-1.0, 1.0}) {
        for (const double x : {-0.47, 0.2})
          box(x, x + 0.05, 0.4 * side - 0.03, 0.4 * side + 0.03, 0, 0.33, chair);
        limb(0.32, 0.18 * side, 0.12, 0, 0.42, legs);
        box(-0.3, 0.46, 0.18 * side - 0.13, 0.18 * side + 0.13, 0.36, 0.46, legs);
        limb(-0.1, 0.4 * side, 0.09, 0.5, 0.83, clothes);
      }
      box(-0.5, 0.25, -0.45, 0.45, 0.33, 0.36, chair);
      box(-0.5, -0.44, -0.45, 0.45, 0.36, 0.75, chair);
      box(-0.38, 0.05, -0.3, 0.3, 0.46, 0.85, clothes);
      head(-0.15, 0.85, 0.88);
      break;
    case Posture::kKneeling:  // 0.7 x 0.5 x 1.2 m, reaching forward
      for (const double side : {-1.0, 1.0}) {
        box(-0.5, 0.1, 0.18 * side - 0.13, 0.18 * side + 0.13, 0, 0.1, legs);
        box(-0.05, 0.2, 0.18 * side - 0.13, 0.18 * side + 0.13, 0.1, 0.45, legs);
        box(0.1, 0.5, 0.4 * side - 0.08, 0.4 * side + 0.08, 0.5, 0.6, clothes);
      }
      box(-0.05, 0.35, -0.3, 0.3, 0.45, 0.8, clothes);
      head(0.15, 0.8, 0.83);
      break;
  }
}

namespace {

// Element `i` of the glTF array `what` (nodes, meshes, accessors, ...), or an error naming
// the file, the array and the index.
template <typename T>
const T& element(const std::vector<T>& items, int i, const char* what, const std::string& path) {
  if (i < 0 || static_cast<std::size_t>(i) >= items.size())
    throw SpecError(
        fmt::format("{}: {} index {} out of range (the file has {})", path, what, i, items.size()));
  return items[static_cast<std::size_t>(i)];
}

// The byte offset of element `i` of an accessor: `width` bytes from it must lie in its
// buffer. Computed without overflow, whatever the file's offsets and counts.
std::size_t elementOffset(const tinygltf::Model& model, const tinygltf::Accessor& acc,
                          std::size_t i, std::size_t stride, std::size_t width,
                          const std::string& path, const std::vector<unsigned char>** data) {
  const tinygltf::BufferView& view = element(model.bufferViews, acc.bufferView, "bufferView", path);
  const tinygltf::Buffer& buf = element(model.buffers, view.buffer, "buffer", path);
  const std::size_t size = buf.data.size();
  const bool fits = view.byteOffset <= size && acc.byteOffset <= size - view.byteOffset &&
                    width <= size - view.byteOffset - acc.byteOffset &&
                    i <= (size - view.byteOffset - acc.byteOffset - width) / stride;
  if (!fits) throw SpecError(path + ": accessor '" + acc.name + "' reads past its buffer");
  *data = &buf.data;
  return view.byteOffset + acc.byteOffset + i * stride;
}

// Reads element i of a float VEC3 accessor.
Eigen::Vector3d readVec3(const tinygltf::Model& model, const tinygltf::Accessor& acc, std::size_t i,
                         const std::string& path) {
  if (acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || acc.type != TINYGLTF_TYPE_VEC3) {
    throw SpecError(path + ": accessor '" + acc.name + "' must be float VEC3");
  }
  const int view_stride = element(model.bufferViews, acc.bufferView, "bufferView", path).byteStride;
  const std::size_t stride =
      view_stride > 0 ? static_cast<std::size_t>(view_stride) : 3 * sizeof(float);
  const std::vector<unsigned char>* data = nullptr;
  const std::size_t offset = elementOffset(model, acc, i, stride, 3 * sizeof(float), path, &data);
  float v[3];
  std::memcpy(v, data->data() + offset, sizeof v);
  return {v[0], v[1], v[2]};
}

std::size_t readIndex(const tinygltf::Model& model, const tinygltf::Accessor& acc, std::size_t i,
                      const std::string& path) {
  std::size_t width = 0;
  switch (acc.componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      width = 1;
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      width = 2;
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      width = 4;
      break;
    default:
      throw SpecError(path + ": index accessor of unsupported component type");
  }
  const std::vector<unsigned char>* data = nullptr;
  const std::size_t offset = elementOffset(model, acc, i, width, width, path, &data);
  std::uint32_t v = 0;
  if (width == 1) return (*data)[offset];
  if (width == 2) {
    std::uint16_t s;
    std::memcpy(&s, data->data() + offset, 2);
    return s;
  }
  std::memcpy(&v, data->data() + offset, 4);
  return v;
}

Eigen::Matrix4d nodeTransform(const tinygltf::Node& node) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (node.matrix.size() == 16) {
    for (int i = 0; i < 16; ++i)
      m(i % 4, i / 4) = node.matrix[static_cast<std::size_t>(i)];  // column-major
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (node.translation.size() == 3)
    t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4) {
    t.rotate(
        Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
  }
  if (node.scale.size() == 3) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  return t.matrix();
}

}  // namespace

Mesh loadGltfMesh(const std::string& path) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool binary = path.size() > 4 && path.compare(path.size() - 4, 4, ".glb") == 0;
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok)
    throw SpecError(path + ": cannot load glTF (" + (err.empty() ? "unknown error" : err) + ")");

  Mesh out;
  // A node on the path from the scene's root down to the one visited: a node that lists one
  // of them among its children makes a cycle, which would be drawn without end.
  std::vector<bool> on_path(model.nodes.size(), false);
  const std::function<void(int, const Eigen::Matrix4d&)> visit =
      [&](int node_index, const Eigen::Matrix4d& parent) {
        const tinygltf::Node& node = element(model.nodes, node_index, "node", path);
        if (on_path[static_cast<std::size_t>(node_index)])
          throw SpecError(
              fmt::format("{}: node {} is its own ancestor (a cycle in the nodes' children)", path,
                          node_index));
        on_path[static_cast<std::size_t>(node_index)] = true;
        const Eigen::Matrix4d world = parent * nodeTransform(node);
        if (node.mesh >= 0 || node.mesh < -1) {
          for (const tinygltf::Primitive& prim :
               element(model.meshes, node.mesh, "mesh", path).primitives) {
            if (prim.mode != TINYGLTF_MODE_TRIANGLES) continue;
            const auto pos_it = prim.attributes.find("POSITION");
            if (pos_it == prim.attributes.end())
              throw SpecError(path + ": primitive without POSITION");
            const tinygltf::Accessor& pos =
                element(model.accessors, pos_it->second, "accessor", path);
            Eigen::Vector3d color(0.8, 0.8, 0.8);
            if (prim.material >= 0 || prim.material < -1) {
              const std::vector<double>& f =
                  element(model.materials, prim.material, "material", path)
                      .pbrMetallicRoughness.baseColorFactor;
              if (f.size() < 3)
                throw SpecError(path + ": material " + std::to_string(prim.material) +
                                ": baseColorFactor needs 4 numbers");
              color = {f[0], f[1], f[2]};
            }
            const tinygltf::Accessor* indices =
                prim.indices == -1 ? nullptr
                                   : &element(model.accessors, prim.indices, "accessor", path);
            const std::size_t count = indices ? indices->count : pos.count;
            if (count / 3 > kMaxTriangles - out.vertices.size() / 3)
              throw SpecError(fmt::format("{}: more than {} triangles", path, kMaxTriangles));
            for (std::size_t t = 0; t + 2 < count; t += 3) {
              Eigen::Vector3d p[3];
              for (int k = 0; k < 3; ++k) {
                const std::size_t idx = indices ? readIndex(model, *indices, t + k, path) : t + k;
                if (idx >= pos.count) throw SpecError(path + ": index out of range of POSITION");
                p[k] = (world * readVec3(model, pos, idx, path).homogeneous()).head<3>();
              }
              appendTriangle(out, p[0], p[1], p[2], color);
            }
          }
        }
        for (int child : node.children) visit(child, world);
        on_path[static_cast<std::size_t>(node_index)] = false;
      };
  const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
  if (model.scenes.empty()) throw SpecError(path + ": glTF has no scene");
  for (int n : element(model.scenes, scene, "scene", path).nodes)
    visit(n, Eigen::Matrix4d::Identity());
  if (out.vertices.empty()) throw SpecError(path + ": glTF holds no triangles");
  return out;
}

}  // namespace omnipitch
