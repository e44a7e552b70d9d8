#include "omnipitch/sim/mesh.hpp"

#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <cmath>
#include <functional>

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

namespace {

// Reads element i of a float VEC3 accessor.
Eigen::Vector3d readVec3(const tinygltf::Model& model, const tinygltf::Accessor& acc, std::size_t i,
                         const std::string& path) {
  if (acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || acc.type != TINYGLTF_TYPE_VEC3) {
    throw SpecError(path + ": accessor '" + acc.name + "' must be float VEC3");
  }
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(acc.bufferView));
  const tinygltf::Buffer& buf = model.buffers.at(static_cast<std::size_t>(view.buffer));
  const std::size_t stride = view.byteStride ? view.byteStride : 3 * sizeof(float);
  const std::size_t offset = view.byteOffset + acc.byteOffset + i * stride;
  if (offset + 3 * sizeof(float) > buf.data.size())
    throw SpecError(path + ": accessor reads past its buffer");
  float v[3];
  std::memcpy(v, buf.data.data() + offset, sizeof v);
  return {v[0], v[1], v[2]};
}

std::size_t readIndex(const tinygltf::Model& model, const tinygltf::Accessor& acc, std::size_t i,
                      const std::string& path) {
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(acc.bufferView));
  const tinygltf::Buffer& buf = model.buffers.at(static_cast<std::size_t>(view.buffer));
  const unsigned char* base = buf.data.data() + view.byteOffset + acc.byteOffset;
  const std::size_t end = view.byteOffset + acc.byteOffset;
  switch (acc.componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      if (end + i + 1 > buf.data.size()) break;
      return base[i];
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      if (end + 2 * (i + 1) > buf.data.size()) break;
      std::uint16_t v;
      std::memcpy(&v, base + 2 * i, 2);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      if (end + 4 * (i + 1) > buf.data.size()) break;
      std::uint32_t v;
      std::memcpy(&v, base + 4 * i, 4);
      return v;
    }
    default:
      throw SpecError(path + ": index accessor of unsupported component type");
  }
  throw SpecError(path + ": index accessor reads past its buffer");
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
  const std::function<void(int, const Eigen::Matrix4d&)> visit =
      [&](int node_index, const Eigen::Matrix4d& parent) {
        const tinygltf::Node& node = model.nodes.at(static_cast<std::size_t>(node_index));
        const Eigen::Matrix4d world = parent * nodeTransform(node);
        if (node.mesh >= 0) {
          const Eigen::Matrix3d normal_matrix = world.topLeftCorner<3, 3>().inverse().transpose();
          for (const tinygltf::Primitive& prim :
               model.meshes.at(static_cast<std::size_t>(node.mesh)).primitives) {
            if (prim.mode != TINYGLTF_MODE_TRIANGLES) continue;
            const auto pos_it = prim.attributes.find("POSITION");
            if (pos_it == prim.attributes.end())
              throw SpecError(path + ": primitive without POSITION");
            const tinygltf::Accessor& pos =
                model.accessors.at(static_cast<std::size_t>(pos_it->second));
            Eigen::Vector3d color(0.8, 0.8, 0.8);
            if (prim.material >= 0) {
              const auto& f = model.materials.at(static_cast<std::size_t>(prim.material))
                                  .pbrMetallicRoughness.baseColorFactor;
              color = {f[0], f[1], f[2]};
            }
            const std::size_t count =
                prim.indices >= 0 ? model.accessors.at(static_cast<std::size_t>(prim.indices)).count
                                  : pos.count;
            for (std::size_t t = 0; t + 2 < count; t += 3) {
              Eigen::Vector3d p[3];
              for (int k = 0; k < 3; ++k) {
                const std::size_t idx =
                    prim.indices >= 0
                        ? readIndex(model,
                                    model.accessors.at(static_cast<std::size_t>(prim.indices)),
                                    t + k, path)
                        : t + k;
                if (idx >= pos.count) throw SpecError(path + ": index out of range of POSITION");
                p[k] = (world * readVec3(model, pos, idx, path).homogeneous()).head<3>();
              }
              (void)normal_matrix;
              appendTriangle(out, p[0], p[1], p[2], color);
            }
          }
        }
        for (int child : node.children) visit(child, world);
      };
  const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
  if (model.scenes.empty()) throw SpecError(path + ": glTF has no scene");
  for (int n : model.scenes.at(static_cast<std::size_t>(scene)).nodes)
    visit(n, Eigen::Matrix4d::Identity());
  if (out.vertices.empty()) throw SpecError(path + ": glTF holds no triangles");
  return out;
}

}  // namespace omnipitch
