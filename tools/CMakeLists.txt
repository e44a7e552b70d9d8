add_executable(make_assets make_assets.cpp)
target_link_libraries(make_assets PRIVATE omnipitch::sim TinyGLTF::TinyGLTF)
omnipitch_configure_target(make_assets)
