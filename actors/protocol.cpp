#include "actors/protocol.hpp"

#include <caf/actor_system_config.hpp>

namespace meander::actors {

const char* to_string(coordinator_phase p) noexcept {
  switch (p) {
    case coordinator_phase::idle: return "idle";
    case coordinator_phase::searching: return "searching";
    case coordinator_phase::refining: return "refining";
  }
  return "unknown";
}

void register_meander_types(caf::actor_system_config& cfg) {
  cfg.add_message_types<caf::id_block::meander>();
}

}  // namespace meander::actors
