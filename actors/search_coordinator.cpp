// The search coordinator (see search_coordinator.hpp for the behaviour).

#include "actors/search_coordinator.hpp"

#include <caf/actor_system.hpp>
#include <caf/stateful_actor.hpp>
#include <caf/typed_event_based_actor.hpp>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace meander::actors {

namespace {

struct coordinator_state {
  CoordinatorSettings settings;
  costing_pool_actor pool;
  plan_subscriber_actor subscriber;

  // The latest data; the next search is built from it.
  std::optional<PlanningProblem> problem;
  std::uint64_t forecast_version = 0;
  bool restart_scheduled = false;

  // The running search (empty when none) and its costing context.
  std::uint64_t generation = 0;
  std::optional<Search> search;
  std::shared_ptr<const CostContext> context;
  std::uint64_t search_version = 0;  // forecast version the running search was built on

  // The expansion being costed.
  std::shared_ptr<Expansion> expansion;
  std::vector<EdgeCost> costs;
  CostCounters work;
  std::size_t pending = 0;
  std::size_t slice_done = 0;

  coordinator_status counters;
  static inline const char* name = "meander.search_coordinator";
};

using coordinator_pointer = search_coordinator_actor::stateful_pointer<coordinator_state>;

void drive(coordinator_pointer self);

void publish(coordinator_pointer self, SearchResult r) {
  auto& st = self->state;
  plan_result out;
  out.forecast_version = st.search_version;
  out.generation = st.generation;
  out.result = std::move(r);
  st.search.reset();
  st.context.reset();
  st.expansion.reset();
  ++st.counters.plans_published;
  self->send(st.subscriber, std::move(out));
}

// New data arrived: drop the running search now and start one on the latest state once the
// mailbox has drained up to the restart message (so a burst coalesces into one search).
void invalidate(coordinator_pointer self) {
  auto& st = self->state;
  if (st.search) {
    ++st.counters.searches_abandoned;
    st.search.reset();
    st.context.reset();
    st.expansion.reset();
  }
  ++st.generation;  // stale replies and continue messages of the old search are dropped
  if (!st.problem || st.restart_scheduled) return;
  st.restart_scheduled = true;
  self->send(self, restart_atom::value);
}

void start_search(coordinator_pointer self) {
  auto& st = self->state;
  st.restart_scheduled = false;
  if (!st.problem) return;
  ++st.generation;
  ++st.counters.searches_started;
  st.search_version = st.forecast_version;
  try {
    st.context = make_cost_context(*st.problem);
    st.search.emplace(*st.problem);
  } catch (const std::invalid_argument& e) {
    // A malformed problem is the sender's mistake; say so in the plan instead of dying.
    SearchResult r;
    r.status = SearchStatus::cancelled;
    r.algorithm = st.problem->search.algorithm;
    r.depart_time = st.problem->depart_time;
    r.message = std::string("invalid problem: ") + e.what();
    st.search.reset();
    publish(self, std::move(r));
    return;
  }
  st.slice_done = 0;
  drive(self);
}

void send_range(coordinator_pointer self, std::size_t begin, std::size_t end, int attempt);

void on_reply(coordinator_pointer self, std::uint64_t gen, cost_reply& r) {
  auto& st = self->state;
  if (gen != st.generation || !st.search) {
    ++st.counters.stale_replies;
    return;
  }
  std::copy(r.costs.begin(), r.costs.end(),
            st.costs.begin() + static_cast<std::ptrdiff_t>(r.begin));
  st.work += r.counters;
  if (--st.pending > 0) return;
  st.search->complete_expansion(*st.expansion, st.costs.data(), st.work);
  drive(self);
}

void on_error(coordinator_pointer self, std::uint64_t gen, std::size_t begin, std::size_t end,
              int attempt, const caf::error& err) {
  auto& st = self->state;
  if (gen != st.generation || !st.search) {
    ++st.counters.stale_replies;
    return;
  }
  if (attempt < st.settings.max_costing_retries) {
    ++st.counters.costing_retries;
    send_range(self, begin, end, attempt + 1);
    return;
  }
  st.search->cancel_search();
  SearchResult r = st.search->result();
  r.message = "edge costing failed: " + self->system().render(err);
  publish(self, std::move(r));
}

void send_range(coordinator_pointer self, std::size_t begin, std::size_t end, int attempt) {
  auto& st = self->state;
  const std::uint64_t gen = st.generation;
  cost_request req{gen, st.context, st.expansion, begin, end};
  self->request(st.pool, caf::infinite, std::move(req))
      .then([self, gen](cost_reply& r) { on_reply(self, gen, r); },
            [self, gen, begin, end, attempt](caf::error& err) {
              on_error(self, gen, begin, end, attempt, err);
            });
}

// Expands until one expansion is out for costing, the slice is used up, or the search ends.
void drive(coordinator_pointer self) {
  auto& st = self->state;
  for (;;) {
    if (st.slice_done >= st.settings.slice_expansions) {
      st.slice_done = 0;
      self->send(self, continue_atom::value, st.generation);
      return;
    }
    // Requests still in a worker's hands share the last expansion: never refill a shared one.
    if (!st.expansion || st.expansion.use_count() > 1) st.expansion = std::make_shared<Expansion>();
    if (!st.search->next_expansion(*st.expansion)) {
      publish(self, st.search->result());
      return;
    }
    ++st.slice_done;
    const std::size_t n = st.expansion->edges.size();
    if (n == 0) {
      st.search->complete_expansion(*st.expansion, nullptr, CostCounters{});
      continue;
    }
    st.costs.assign(n, EdgeCost{});
    st.work = CostCounters{};
    const std::size_t chunk = (n + st.settings.ranges - 1) / st.settings.ranges;
    st.pending = (n + chunk - 1) / chunk;
    for (std::size_t b = 0; b < n; b += chunk) send_range(self, b, std::min(n, b + chunk), 0);
    return;
  }
}

search_coordinator_actor::behavior_type coordinator(coordinator_pointer self,
                                                    CoordinatorSettings settings,
                                                    costing_pool_actor pool,
                                                    plan_subscriber_actor subscriber) {
  auto& st = self->state;
  st.settings = settings;
  st.pool = std::move(pool);
  st.subscriber = std::move(subscriber);
  return {
      [self](plan_request& r) {
        self->state.problem = std::move(r.problem);
        self->state.forecast_version = r.forecast_version;
        invalidate(self);
      },
      [self](forecast_update& f) {
        auto& s = self->state;
        // Before the first plan_request there is nothing to plan (a plan_request brings its
        // own field); an old or repeated version is ignored.
        if (!s.problem || f.version <= s.forecast_version) return;
        s.forecast_version = f.version;
        s.problem->field = std::move(f.field);
        s.problem->dive_profiles = std::move(f.dive_profiles);
        if (f.graph) s.problem->graph = std::move(f.graph);  // this forecast's land mask
        invalidate(self);
      },
      [self](const position_update& p) {
        if (!self->state.problem) return;
        self->state.problem->start = p.position;
        self->state.problem->depart_time = p.time;
        invalidate(self);
      },
      [self](const goal_update& g) {
        if (!self->state.problem) return;
        self->state.problem->goal = g.goal;
        invalidate(self);
      },
      [self](continue_atom, std::uint64_t gen) {
        auto& s = self->state;
        if (gen != s.generation || !s.search || s.pending > 0) return;  // superseded
        drive(self);
      },
      [self](restart_atom) { start_search(self); },
      [self](get_atom) -> coordinator_status {
        coordinator_status out = self->state.counters;
        out.generation = self->state.generation;
        out.forecast_version = self->state.forecast_version;
        out.running = self->state.search.has_value();
        return out;
      },
  };
}

}  // namespace

search_coordinator_actor spawn_search_coordinator(caf::actor_system& sys,
                                                  const CoordinatorSettings& settings,
                                                  costing_pool_actor pool,
                                                  plan_subscriber_actor subscriber) {
  if (settings.slice_expansions == 0)
    throw std::invalid_argument("search coordinator: slice_expansions must be at least 1");
  if (settings.ranges == 0)
    throw std::invalid_argument("search coordinator: ranges must be at least 1");
  return sys.spawn(coordinator, settings, std::move(pool), std::move(subscriber));
}

}  // namespace meander::actors
