# `cmake --install`: the libraries built (each a component), their headers, the CLI, and a
# package config so that another project can
#   find_package(omnipitch REQUIRED COMPONENTS localizer calib)
#   target_link_libraries(robot PRIVATE omnipitch::localizer omnipitch::calib)
include(CMakePackageConfigHelpers)

get_property(OMNIPITCH_INSTALLED_COMPONENTS GLOBAL PROPERTY OMNIPITCH_COMPONENTS)
configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/omnipitchConfig.cmake.in
  ${PROJECT_BINARY_DIR}/omnipitchConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omnipitch)
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/omnipitchConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/omnipitchConfig.cmake
              ${PROJECT_BINARY_DIR}/omnipitchConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omnipitch)
