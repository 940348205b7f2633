# formica_render: the OSMesa context, the scene (meshes, primitives, tag textures),
# cameras, PNG and MP4 writers (docs/model.md §7). Knows nothing of Bullet: the physics
# world hands it value types (src/render/scene.h).
add_library(formica_render image.cc video_writer.cc mesh.cc gl.cc camera.cc renderer.cc exposure.cc)
target_link_libraries(formica_render
  PUBLIC formica_core Eigen3::Eigen
  PRIVATE formica_vision PkgConfig::PNG PkgConfig::LIBAV PkgConfig::ASSIMP ${CMAKE_DL_LIBS})
# OSMesa's headers only: gl.cc opens the library itself (CMakeLists.txt says why).
target_include_directories(formica_render PRIVATE ${OSMESA_INCLUDE_DIRS})
target_compile_options(formica_render PRIVATE ${OSMESA_CFLAGS_OTHER})
target_compile_definitions(formica_render PRIVATE FORMICA_OSMESA_SONAME="${FORMICA_OSMESA_SONAME}")
