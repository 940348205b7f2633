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
  // What a world runs when it names no controller or layout: the study's.
  registry.SetDefaults("formica.cpfa", "power_law");
}

Registry BuiltinRegistry() {
  Registry r;
  RegisterBuiltins(r);
  return r;
}

}  // namespace formica
