#include "actors/protocol.hpp"

#include <caf/actor_system_config.hpp>

namespace meander::actors {

void register_meander_types(caf::actor_system_config& cfg) {
  cfg.add_message_types<caf::id_block::meander>();
}

}  // namespace meander::actors
