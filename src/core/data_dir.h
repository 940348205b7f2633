#pragma once
/// @file
/// Where formica finds what it ships (worlds/, models/, scripts/, docs/), with no
/// source-tree path compiled in: `$FORMICA_DATA_DIR` if set, else `share/formica` beside
/// the running executable's folder (`<prefix>/bin/formica` -> `<prefix>/share/formica`, as
/// `cmake --install` lays it out; a build tree has `build/share/formica` linking to the
/// source tree's folders). Shipped worlds and parameter files can then be named
/// (`--world iant`, `--params example`) from any folder.

#include <string>
#include <vector>

namespace formica {

/// The data folder, or "" if there is none.
std::string DataDir();

/// Where a program that embeds formica found the data folder (the Python module: the
/// `share/formica` above its own file), taken after `$FORMICA_DATA_DIR` and before the
/// executable's (which is then python3's). Empty: none. Call it before any other thread runs.
void SetEmbeddedDataDir(std::string dir);

/// A world file argument: a file that exists, or anything with a '/' or ending in
/// ".yaml", is a path and returned as it is; a bare name is a shipped world
/// (DataDir()/worlds/NAME.yaml). An unknown name throws ConfigError(`option`, ...) with the
/// names that exist (and those it is a prefix of).
std::string ResolveWorldArgument(const std::string& arg, const std::string& option = "--world");

/// The same for a parameter file: a bare name is DataDir()/worlds/params/NAME.yaml.
std::string ResolveParamsArgument(const std::string& arg, const std::string& option = "--params");

/// Where a robot model's `package://NAME/...` is looked for: each folder of
/// `$FORMICA_MODEL_PATH` (colon-separated), then DataDir()/models.
std::vector<std::string> ModelSearchPath();

}  // namespace formica
