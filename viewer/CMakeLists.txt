# alm::viewer — the live window (GLFW + OpenGL + Dear ImGui 1.86). It only reads run records.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
find_package(OpenGL REQUIRED)
add_library(alm_viewer src/view.cpp)
add_library(alm::viewer ALIAS alm_viewer)
target_include_directories(alm_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(alm_viewer PUBLIC alm::experiment PRIVATE PkgConfig::IMGUI PkgConfig::GLFW OpenGL::GL alm_warnings)
