// The costing worker and pool, the shared costing context, and the type announcements.

#include "actors/costing_pool.hpp"

#include <caf/actor_system.hpp>
#include <caf/actor_system_config.hpp>
#include <caf/event_based_actor.hpp>
#include <caf/stateful_actor.hpp>
#include <caf/send.hpp>
#include <caf/typed_event_based_actor.hpp>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace meander::actors {

// Built exactly as Search builds its own model and uncertainty (the same domain functions).
CostContext::CostContext(PlanningProblem p)
    : problem(std::move(p)),
      uncertainty(search_uncertainty(problem)),
      model(profile_fields(problem), problem.vehicle_speed, problem.cost, problem.robust,
            problem.keep_out) {}

std::shared_ptr<const CostContext> make_cost_context(const PlanningProblem& p) {
  return std::make_shared<const CostContext>(p);
}

void configure_scheduler(caf::actor_system_config& cfg, std::size_t threads) {
  if (threads == 0) throw std::invalid_argument("scheduler: needs at least one thread");
  using integer = caf::config_value::integer;
  cfg.set("scheduler.max-threads", static_cast<integer>(threads));
  // CAF's defaults poll 100 times, stealing every 10th, then nap 50 us 500 times, stealing
  // every 5th nap. Steal at every attempt instead: a costing request waiting in a busy
  // thread's queue is then picked up by an idle thread within one nap.
  cfg.set("work-stealing.aggressive-steal-interval", static_cast<integer>(1));
  cfg.set("work-stealing.moderate-steal-interval", static_cast<integer>(1));
}

namespace {

costing_worker_actor::behavior_type costing_worker(costing_worker_actor::pointer) {
  return {
      [](const cost_request& r) -> caf::result<cost_reply> {
        if (!r.context || !r.batch || r.begin > r.end)
          return caf::make_error(caf::sec::invalid_argument);
        std::size_t total = 0;
        for (const Expansion& x : *r.batch) total += x.edges.size();
        if (r.end > total) return caf::make_error(caf::sec::invalid_argument);
        cost_reply out;
        out.generation = r.generation;
        out.begin = r.begin;
        out.costs.resize(r.end - r.begin);
        out.counters.resize(r.end - r.begin);
        // Walk the batch's expansions, costing the part of each that falls in [begin, end),
        // one edge at a time so that each edge's work is known on its own.
        std::size_t first = 0;  // flat index of the current expansion's edge 0
        for (const Expansion& x : *r.batch) {
          const std::size_t n = x.edges.size();
          const std::size_t lo = std::max(r.begin, first), hi = std::min(r.end, first + n);
          for (std::size_t k = lo; k < hi; ++k)
            out.costs[k - r.begin] = cost_edge(r.context->model, r.context->uncertainty, x,
                                               k - first, out.counters[k - r.begin]);
          first += n;
          if (first >= r.end) break;
        }
        return out;
      },
  };
}

struct pool_state {
  pool_state() = default;
  pool_state(const pool_state&) = delete;
  pool_state& operator=(const pool_state&) = delete;
  // Workers are monitored, not linked (a link would take the pool down with a killed worker):
  // stop them here, when the pool's state goes, or ~actor_system waits for them forever.
  ~pool_state() {
    for (auto& w : workers) caf::anon_send_exit(w, caf::exit_reason::user_shutdown);
  }
  std::vector<costing_worker_actor> workers;
  std::size_t next = 0;
  std::uint64_t respawned = 0;
  static inline const char* name = "meander.costing_pool";
};

using pool_pointer = costing_pool_actor::stateful_pointer<pool_state>;

costing_worker_actor spawn_monitored_worker(pool_pointer self) {
  auto w = self->spawn(costing_worker);
  self->monitor(w);
  return w;
}

costing_pool_actor::behavior_type costing_pool(pool_pointer self, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) self->state.workers.push_back(spawn_monitored_worker(self));
  self->set_down_handler([self](const caf::down_msg& dm) {
    auto& ws = self->state.workers;
    auto it = std::find_if(ws.begin(), ws.end(),
                           [&](const costing_worker_actor& w) { return w.address() == dm.source; });
    if (it == ws.end()) return;
    *it = spawn_monitored_worker(self);
    ++self->state.respawned;
  });
  return {
      [self](cost_request& r) -> caf::delegated<cost_reply> {
        auto& ws = self->state.workers;
        const auto& w = ws[self->state.next++ % ws.size()];
        return self->delegate(w, std::move(r));
      },
      [self](get_atom) -> pool_status {
        return {self->state.workers, self->state.respawned};
      },
  };
}

}  // namespace

costing_worker_actor spawn_costing_worker(caf::actor_system& sys) {
  return sys.spawn(costing_worker);
}

costing_pool_actor spawn_costing_pool(caf::actor_system& sys, std::size_t workers) {
  if (workers == 0) throw std::invalid_argument("costing pool: needs at least one worker");
  return sys.spawn(costing_pool, workers);
}

}  // namespace meander::actors
