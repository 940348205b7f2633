#include "app/builtins.h"

namespace formica {

// Each plug-in's register.cc defines one of these.
void RegisterGridEngine(Registry& registry);
void RegisterPhysicsEngine(Registry& registry);
void RegisterCpfa(Registry& registry);
void RegisterForaging(Registry& registry);
void RegisterRandomWalk(Registry& registry);

void RegisterBuiltins(Registry& registry) {
  RegisterGridEngine(registry);
  RegisterPhysicsEngine(registry);
  RegisterCpfa(registry);
  RegisterForaging(registry);
  RegisterRandomWalk(registry);
}

Registry BuiltinRegistry() {
  Registry r;
  RegisterBuiltins(r);
  return r;
}

}  // namespace formica
