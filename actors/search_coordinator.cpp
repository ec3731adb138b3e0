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

  // The expansion the search is waiting for (open between next_expansion and completion).
  Expansion current;
  std::vector<EdgeCost> costs;  // of `current`, in its edge order
  CostCounters work;            // of `current`

  // The round in flight: batch[0] is `current`, the rest speculative look-ahead expansions.
  std::shared_ptr<std::vector<Expansion>> batch;
  std::vector<EdgeCost> batch_costs;        // flat over the batch's edges
  std::vector<CostCounters> batch_counters;  // per edge
  std::size_t pending = 0;  // requests of the round not yet answered
  std::size_t slice_done = 0;

  // Look-ahead costs not used yet, at most lookahead_expansions of them.
  struct Speculated {
    Expansion x;
    std::vector<EdgeCost> costs;
    std::vector<CostCounters> counters;
  };
  std::vector<Speculated> speculated;
  std::vector<Expansion> peeked;  // scratch

  coordinator_status counters;
  static inline const char* name = "meander.search_coordinator";
};

using coordinator_pointer = search_coordinator_actor::stateful_pointer<coordinator_state>;

void drive(coordinator_pointer self);

void drop_search(coordinator_state& st) {
  st.search.reset();
  st.context.reset();
  st.batch.reset();
  st.pending = 0;
  st.counters.speculation_misses += st.speculated.size();
  st.speculated.clear();
}

void publish(coordinator_pointer self, SearchResult r) {
  auto& st = self->state;
  plan_result out;
  out.forecast_version = st.search_version;
  out.generation = st.generation;
  out.result = std::move(r);
  drop_search(st);
  ++st.counters.plans_published;
  self->send(st.subscriber, std::move(out));
}

// New data arrived: drop the running search now and start one on the latest state once the
// mailbox has drained up to the restart message (so a burst coalesces into one search).
void invalidate(coordinator_pointer self) {
  auto& st = self->state;
  if (st.search) {
    ++st.counters.searches_abandoned;
    drop_search(st);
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

// Every reply of the round is in: keep the look-ahead costs, complete the open expansion.
void finish_round(coordinator_pointer self) {
  auto& st = self->state;
  const auto& batch = *st.batch;
  const std::size_t n = batch[0].edges.size();
  st.costs.assign(st.batch_costs.begin(), st.batch_costs.begin() + static_cast<std::ptrdiff_t>(n));
  st.work = CostCounters{};
  for (std::size_t i = 0; i < n; ++i) st.work += st.batch_counters[i];
  std::size_t first = n;
  for (std::size_t b = 1; b < batch.size(); ++b) {
    const std::size_t m = batch[b].edges.size();
    const auto lo = static_cast<std::ptrdiff_t>(first), hi = static_cast<std::ptrdiff_t>(first + m);
    st.speculated.push_back({batch[b], {st.batch_costs.begin() + lo, st.batch_costs.begin() + hi},
                             {st.batch_counters.begin() + lo, st.batch_counters.begin() + hi}});
    first += m;
  }
  st.batch.reset();
  st.search->complete_expansion(st.current, st.costs.data(), st.work);
  drive(self);
}

void on_reply(coordinator_pointer self, std::uint64_t gen, cost_reply& r) {
  auto& st = self->state;
  if (gen != st.generation || !st.search || !st.batch) {
    ++st.counters.stale_replies;
    return;
  }
  if (r.begin + r.costs.size() > st.batch_costs.size() || r.counters.size() != r.costs.size()) {
    // A worker that answers the wrong range is a bug; give the search up rather than guess.
    st.search->cancel_search();
    SearchResult res = st.search->result();
    res.message = "edge costing failed: a cost reply does not match its request";
    publish(self, std::move(res));
    return;
  }
  std::copy(r.costs.begin(), r.costs.end(),
            st.batch_costs.begin() + static_cast<std::ptrdiff_t>(r.begin));
  std::copy(r.counters.begin(), r.counters.end(),
            st.batch_counters.begin() + static_cast<std::ptrdiff_t>(r.begin));
  if (--st.pending > 0) return;
  finish_round(self);
}

void on_error(coordinator_pointer self, std::uint64_t gen, std::size_t begin, std::size_t end,
              int attempt, const caf::error& err) {
  auto& st = self->state;
  if (gen != st.generation || !st.search || !st.batch) {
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
  cost_request req{gen, st.context, st.batch, begin, end};
  self->request(st.pool, caf::infinite, std::move(req))
      .then([self, gen](cost_reply& r) { on_reply(self, gen, r); },
            [self, gen, begin, end, attempt](caf::error& err) {
              on_error(self, gen, begin, end, attempt, err);
            });
}

// Whether look-ahead costs made for `s` cover every edge of `x` (same vertex, same departure
// interval, each target among s's); fills `costs` and `work` in x's edge order if so.
bool reuse(const coordinator_state::Speculated& s, const Expansion& x, std::vector<EdgeCost>& costs,
           CostCounters& work) {
  if (!same_inputs(s.x, x)) return false;
  costs.resize(x.edges.size());
  work = CostCounters{};
  for (std::size_t i = 0; i < x.edges.size(); ++i) {
    const auto& edges = s.x.edges;
    const auto it = std::find_if(edges.begin(), edges.end(),
                                 [&](const Expansion::Edge& e) { return e.to == x.edges[i].to; });
    if (it == edges.end()) return false;
    const auto k = static_cast<std::size_t>(it - edges.begin());
    costs[i] = s.costs[k];
    work += s.counters[k];
  }
  return true;
}

// The open expansion is not covered by look-ahead costs: send it, with the look-ahead
// expansions not already costed, as one round split into `ranges` requests.
void send_round(coordinator_pointer self) {
  auto& st = self->state;
  st.batch = std::make_shared<std::vector<Expansion>>();
  st.batch->push_back(st.current);
  if (st.settings.lookahead_expansions > 0) {
    st.search->peek_expansions(st.settings.lookahead_expansions, st.peeked);
    std::vector<coordinator_state::Speculated> kept;
    for (Expansion& p : st.peeked) {
      if (p.edges.empty()) continue;
      const auto it = std::find_if(st.speculated.begin(), st.speculated.end(),
                                   [&](const auto& s) { return s.x.from == p.from; });
      if (it != st.speculated.end() && same_inputs(it->x, p)) {
        kept.push_back(std::move(*it));  // still current: no need to cost it again
        st.speculated.erase(it);
        continue;
      }
      st.batch->push_back(std::move(p));
    }
    st.counters.speculation_misses += st.speculated.size();  // dropped out of the window
    st.speculated = std::move(kept);
    st.counters.speculated += st.batch->size() - 1;
  }
  std::size_t total = 0;
  for (const Expansion& x : *st.batch) total += x.edges.size();
  st.batch_costs.assign(total, EdgeCost{});
  st.batch_counters.assign(total, CostCounters{});
  ++st.counters.rounds;
  const std::size_t chunk = (total + st.settings.ranges - 1) / st.settings.ranges;
  st.pending = (total + chunk - 1) / chunk;
  for (std::size_t b = 0; b < total; b += chunk) send_range(self, b, std::min(total, b + chunk), 0);
}

// Expands until a round is out for costing, the slice is used up, or the search ends.
void drive(coordinator_pointer self) {
  auto& st = self->state;
  for (;;) {
    if (st.slice_done >= st.settings.slice_expansions) {
      st.slice_done = 0;
      self->send(self, continue_atom::value, st.generation);
      return;
    }
    if (!st.search->next_expansion(st.current)) {
      publish(self, st.search->result());
      return;
    }
    ++st.slice_done;
    const auto it = std::find_if(st.speculated.begin(), st.speculated.end(),
                                 [&](const auto& s) { return s.x.from == st.current.from; });
    if (st.current.edges.empty()) {
      if (it != st.speculated.end()) st.speculated.erase(it);
      st.search->complete_expansion(st.current, nullptr, CostCounters{});
      continue;
    }
    if (it != st.speculated.end()) {
      const bool hit = reuse(*it, st.current, st.costs, st.work);
      st.speculated.erase(it);
      if (hit) {
        ++st.counters.speculation_hits;
        st.search->complete_expansion(st.current, st.costs.data(), st.work);
        continue;
      }
      ++st.counters.speculation_misses;
    }
    send_round(self);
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
        if (gen != s.generation || !s.search || s.batch) return;  // superseded or costing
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
