# formica_vision: tag images (tag36h11 from the apriltag library's family data) and
# the detector wrapper (libapriltag; apriltag-utils for its image helpers).
add_library(formica_vision tag_family.cc tag_detector.cc)
target_link_libraries(formica_vision
  PUBLIC formica_core Eigen3::Eigen
  PRIVATE PkgConfig::APRILTAG ${FORMICA_LIB_APRILTAG_UTILS})
