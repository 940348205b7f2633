#pragma once
/// @file
/// The plug-ins built into formica, registered into a registry made by the caller.

#include "core/registry.h"

namespace formica {

/// Registers every built-in engine, controller and layout.
void RegisterBuiltins(Registry& registry);

/// A registry holding the built-ins.
Registry BuiltinRegistry();

}  // namespace formica
