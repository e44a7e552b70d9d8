omnipitch_library(sim INSTALL
  SOURCES src/gl.cpp src/gl_context.cpp src/mesh.cpp src/scene.cpp src/omni_renderer.cpp
          src/stress_scene.cpp src/motion_sensors.cpp
  PUBLIC_DEPS omnipitch::field omnipitch::mirror opencv_core
  PRIVATE_DEPS fmt::fmt PkgConfig::OSMESA glm::glm TinyGLTF::TinyGLTF opencv_imgproc)
