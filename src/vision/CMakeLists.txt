# formica_vision: tag images (tag36h11 from the apriltag library's family data).
add_library(formica_vision tag_family.cc)
target_link_libraries(formica_vision
  PUBLIC formica_core
  PRIVATE PkgConfig::APRILTAG ${FORMICA_LIB_APRILTAG_UTILS})
