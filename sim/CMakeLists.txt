omnipitch_library(sim INSTALL
  SOURCES src/gl.cpp src/gl_context.cpp src/mesh.cpp src/scene.cpp src/omni_renderer.cpp src/sensor.cpp
          src/sample_tables.cpp src/floor_tables.cpp src/scene_objects.cpp
          src/cube_pass.cpp src/warp_pass.cpp
          src/ground_truth.cpp
          src/stress_scene.cpp src/lab_scene.cpp src/motion_sensors.cpp
  PUBLIC_DEPS omnipitch::field omnipitch::mirror opencv_core
  PRIVATE_DEPS fmt::fmt ${CMAKE_DL_LIBS} glm::glm TinyGLTF::TinyGLTF opencv_imgproc)
# On its own: its Impl holds types of its anonymous namespace, which g++ refuses
# (-Wsubobject-linkage) once the file is included into a batch.
set_source_files_properties(src/omni_renderer.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(omnipitch_sim PRIVATE ${OMNIPITCH_OSMESA_INCLUDE} ${OMNIPITCH_EGL_INCLUDE}
                                                 ${OMNIPITCH_GLCOREARB_INCLUDE})
