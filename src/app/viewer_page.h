#pragma once
/// @file
/// The replay viewer's page template (src/app/viewer/viewer.html, compiled in): three
/// places, @FORMICA_TITLE@, @FORMICA_THREE@ and @FORMICA_TRACE@, that `formica view` fills.
#include <string>
namespace formica::app {
const std::string& ViewerPage();
}  // namespace formica::app
