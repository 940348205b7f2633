# formica_render: the OSMesa context, the scene (meshes, primitives, tag textures),
# cameras, PNG and MP4 writers (docs/model.md §7). Knows nothing of Bullet: the physics
# world hands it value types (src/render/scene.h).
add_library(formica_render image.cc video_writer.cc mesh.cc gl.cc camera.cc renderer.cc exposure.cc overlay.cc)
target_link_libraries(formica_render
  PUBLIC formica_core Eigen3::Eigen
  PRIVATE formica_vision PkgConfig::PNG PkgConfig::ASSIMP ${CMAKE_DL_LIBS})
# OSMesa's and FFmpeg's headers only: gl.cc and video_writer.cc open the libraries
# themselves (CMakeLists.txt says why).
target_include_directories(formica_render PRIVATE ${OSMESA_INCLUDE_DIRS} ${LIBAV_INCLUDE_DIRS})
target_compile_options(formica_render PRIVATE ${OSMESA_CFLAGS_OTHER} ${LIBAV_CFLAGS_OTHER})
target_compile_definitions(formica_render PRIVATE
  FORMICA_OSMESA_SONAME="${FORMICA_OSMESA_SONAME}"
  FORMICA_AVFORMAT_SONAME="${FORMICA_AVFORMAT_SONAME}" FORMICA_AVCODEC_SONAME="${FORMICA_AVCODEC_SONAME}"
  FORMICA_SWSCALE_SONAME="${FORMICA_SWSCALE_SONAME}" FORMICA_AVUTIL_SONAME="${FORMICA_AVUTIL_SONAME}")
