// Registers the CPFA controller plug-in ("formica.cpfa").
#include "core/registry.h"
#include "cpfa/cpfa_controller.h"

namespace formica {
void RegisterCpfa(Registry& registry) { registry.Add(std::make_unique<cpfa::CpfaPlugin>()); }
}  // namespace formica
