# A program outside crossray's build that uses an installed crossray as a package:
# tests/install/install_test.cmake configures it with CMAKE_PREFIX_PATH set to the install.
cmake_minimum_required(VERSION 3.25)
project(crossray_consumer LANGUAGES CXX)

find_package(crossray 0.1 CONFIG REQUIRED)
add_executable(render_scene render_scene.cpp)
target_link_libraries(render_scene PRIVATE crossray::trace crossray::image)
