// Writes the glTF 2.0 assets of scenes/assets/ (run by hand when an asset changes; the
// files are committed). Every asset has its origin on the floor, z up, metres.
//
//   build/bin/make_assets scenes/assets

#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "omnipitch/sim/mesh.hpp"

namespace {

using omnipitch::Mesh;

struct Part {
  std::string name;
  Mesh mesh;
  Eigen::Vector3d color;
};

Part part(const std::string& name, const Eigen::Vector3d& color) { return {name, Mesh{}, color}; }

void write(const std::string& path, const std::string& asset_name, const std::vector<Part>& parts) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "omnipitch tools/make_assets";
  tinygltf::Buffer buffer;
  tinygltf::Mesh mesh;
  mesh.name = asset_name;
  for (const Part& p : parts) {
    std::vector<float> pos, nrm;
    std::vector<double> lo(3, 1e9), hi(3, -1e9);
    for (const auto& v : p.mesh.vertices) {
      for (int k = 0; k < 3; ++k) {
        pos.push_back(v.position[k]);
        nrm.push_back(v.normal[k]);
        lo[k] = std::min(lo[k], double(v.position[k]));
        hi[k] = std::max(hi[k], double(v.position[k]));
      }
    }
    const auto addView = [&](const std::vector<float>& data) {
      tinygltf::BufferView view;
      view.buffer = 0;
      view.byteOffset = buffer.data.size();
      view.byteLength = data.size() * sizeof(float);
      view.target = TINYGLTF_TARGET_ARRAY_BUFFER;
      const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
      buffer.data.insert(buffer.data.end(), bytes, bytes + view.byteLength);
      model.bufferViews.push_back(view);
      return static_cast<int>(model.bufferViews.size()) - 1;
    };
    const auto addAccessor = [&](int view, std::size_t count, const std::vector<double>& mn,
                                 const std::vector<double>& mx) {
      tinygltf::Accessor acc;
      acc.bufferView = view;
      acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
      acc.type = TINYGLTF_TYPE_VEC3;
      acc.count = count;
      acc.minValues = mn;
      acc.maxValues = mx;
      model.accessors.push_back(acc);
      return static_cast<int>(model.accessors.size()) - 1;
    };
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = addAccessor(addView(pos), p.mesh.vertices.size(), lo, hi);
    prim.attributes["NORMAL"] = addAccessor(addView(nrm), p.mesh.vertices.size(), {}, {});
    tinygltf::Material mat;
    mat.name = p.name;
    mat.pbrMetallicRoughness.baseColorFactor = {p.color.x(), p.color.y(), p.color.z(), 1.0};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = 0.8;
    model.materials.push_back(mat);
    prim.material = static_cast<int>(model.materials.size()) - 1;
    mesh.primitives.push_back(prim);
  }
  model.buffers.push_back(buffer);
  model.meshes.push_back(mesh);
  tinygltf::Node node;
  node.name = asset_name;
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&model, path, true, true, true, false)) {
    throw std::runtime_error(path + ": cannot write");
  }
  std::cout << "wrote " << path << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_assets OUT_DIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  const Eigen::Vector3d black(0.03, 0.03, 0.03), dark(0.12, 0.12, 0.12), white(0.9, 0.9, 0.9),
      net(0.6, 0.6, 0.6);
  try {
    // An MSL robot inside the rulebook's 52 x 52 x 80 cm box: an octagonal black body, a
    // dark top plate and a camera mast.
    {
      Part body = part("body", black), top = part("top", dark), mast = part("mast", black);
      omnipitch::appendPrism(body.mesh, 8, {0, 0}, 0.25, 0.0, 0.62, body.color);
      omnipitch::appendPrism(top.mesh, 8, {0, 0}, 0.23, 0.62, 0.64, top.color);
      omnipitch::appendBox(mast.mesh, {-0.04, -0.04, 0.64}, {0.04, 0.04, 0.78}, mast.color);
      write(dir + "/msl_robot.gltf", "msl_robot", {body, top, mast});
    }
    // The camera robot's own body as its mirror sees it (robot frame, origin on the floor
    // under the viewpoint): the body below 0.45 m, the mast, and the camera just under
    // the mirror.
    {
      Part body = part("body", black), top = part("top", dark), mast = part("mast", black),
           cam = part("camera", dark);
      omnipitch::appendPrism(body.mesh, 8, {0, 0}, 0.24, 0.0, 0.43, body.color);
      omnipitch::appendPrism(top.mesh, 8, {0, 0}, 0.22, 0.43, 0.45, top.color);
      omnipitch::appendBox(mast.mesh, {-0.03, -0.03, 0.45}, {0.03, 0.03, 0.70}, mast.color);
      omnipitch::appendPrism(cam.mesh, 12, {0, 0}, 0.022, 0.70, 0.725, cam.color);
      write(dir + "/camera_robot_body.gltf", "camera_robot_body", {body, top, mast, cam});
    }
    // A goal: origin at the middle of the goal line, mouth towards +x, 2.4 m wide and
    // 1 m high inside, 0.6 m deep; white posts and crossbar, grey net panels.
    {
      Part frame = part("frame", white), panels = part("net", net);
      const double w = 1.2, p = 0.0625, h = 1.0, d = 0.6;
      omnipitch::appendBox(frame.mesh, {-p, w, 0}, {p, w + 2 * p, h + 2 * p}, frame.color);
      omnipitch::appendBox(frame.mesh, {-p, -w - 2 * p, 0}, {p, -w, h + 2 * p}, frame.color);
      omnipitch::appendBox(frame.mesh, {-p, -w - 2 * p, h}, {p, w + 2 * p, h + 2 * p}, frame.color);
      omnipitch::appendBox(panels.mesh, {-d - 0.01, -w, 0}, {-d, w, h}, panels.color);  // back
      omnipitch::appendBox(panels.mesh, {-d, w + p, 0}, {-p, w + p + 0.01, h},
                           panels.color);  // sides
      omnipitch::appendBox(panels.mesh, {-d, -w - p - 0.01, 0}, {-p, -w - p, h}, panels.color);
      omnipitch::appendBox(panels.mesh, {-d, -w, h}, {-p, w, h + 0.01}, panels.color);  // roof
      write(dir + "/goal.gltf", "goal", {frame, panels});
    }
  } catch (const std::exception& e) {
    std::cerr << "make_assets: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
