#pragma once
// Rendering tests skip, saying why, where no off-screen OpenGL context can be made.

#include <string>

#include <gtest/gtest.h>

#include "render/gl.h"

#define REQUIRE_OFFSCREEN()                                                                      \
  do {                                                                                           \
    std::string why;                                                                             \
    if (!::formica::render::OffscreenAvailable(&why)) GTEST_SKIP() << "no off-screen OpenGL context here: " << why; \
  } while (0)
