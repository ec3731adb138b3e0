// The search coordinator (see search_coordinator.hpp for the behaviour).

#include "actors/search_coordinator.hpp"

#include "domain/route_refine.hpp"

#include <caf/actor_system.hpp>
#include <caf/stateful_actor.hpp>
#include <caf/typed_event_based_actor.hpp>

#include <algorithm>
#include <chrono>
#include <optional>
#include <unordered_map>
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

  // The running refinement of the search's route (empty when none): after a search of the
  // current generation found a route, before it is published. Its problem is `problem` (any
  // change to it drops the refinement with the generation).
  std::optional<Refinement> refinement;
  double refine_wall_s = 0.0;  // steady-clock time spent in its slices so far

  // The expansion the search is waiting for (open between next_expansion and completion);
  // `waiting` while its costs are being made.
  Expansion current;
  bool waiting = false;
  std::vector<EdgeCost> costs;  // of `current`, in its edge order
  CostCounters work;            // of `current`
  std::size_t slice_done = 0;

  // Costs in the making or made: every round sent to the pool, and for each vertex whose
  // expansion is in one, where (at most one entry per vertex).
  struct Round {
    std::shared_ptr<std::vector<Expansion>> batch;
    std::vector<std::size_t> first;           // flat index of each expansion's edge 0
    std::vector<EdgeCost> costs;              // flat over the batch's edges
    std::vector<CostCounters> counters;       // per edge
    std::size_t pending = 0;                  // requests not answered yet
  };
  struct Entry {
    std::shared_ptr<Round> round;
    std::size_t index = 0;  // in round->batch
    bool on_demand = false; // sent because the search was waiting for it (not look-ahead)
  };
  std::unordered_map<VertexId, Entry> entries;
  std::size_t rounds_in_flight = 0;
  std::vector<Expansion> peeked;  // scratch

  coordinator_status counters;
  static inline const char* name = "meander.search_coordinator";
};

using coordinator_pointer = search_coordinator_actor::stateful_pointer<coordinator_state>;

void drive(coordinator_pointer self);

void drop_search(coordinator_state& st) {
  st.search.reset();
  st.refinement.reset();
  st.context.reset();
  st.waiting = false;
  for (const auto& [v, e] : st.entries)
    if (!e.on_demand) ++st.counters.speculation_misses;
  st.entries.clear();
  st.rounds_in_flight = 0;  // their replies carry an old generation (or find no search)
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
  } else if (st.refinement) {
    ++st.counters.refinements_abandoned;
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

using Round = coordinator_state::Round;

void send_range(coordinator_pointer self, const std::shared_ptr<Round>& round, std::size_t begin,
                std::size_t end, int attempt);

void on_reply(coordinator_pointer self, std::uint64_t gen, const std::shared_ptr<Round>& round,
              std::size_t begin, std::size_t end, cost_reply& r) {
  auto& st = self->state;
  if (gen != st.generation || !st.search) {
    ++st.counters.stale_replies;
    return;
  }
  if (r.begin != begin || r.costs.size() != end - begin || r.counters.size() != r.costs.size()) {
    // A worker that answers the wrong range is a bug; give the search up rather than guess.
    st.search->cancel_search();
    SearchResult res = st.search->result();
    res.message = "edge costing failed: a cost reply does not match its request";
    publish(self, std::move(res));
    return;
  }
  std::copy(r.costs.begin(), r.costs.end(),
            round->costs.begin() + static_cast<std::ptrdiff_t>(r.begin));
  std::copy(r.counters.begin(), r.counters.end(),
            round->counters.begin() + static_cast<std::ptrdiff_t>(r.begin));
  if (--round->pending > 0) return;
  --st.rounds_in_flight;
  if (st.waiting) drive(self);  // else the coordinator is between slices: continue_atom resumes
}

void on_error(coordinator_pointer self, std::uint64_t gen, const std::shared_ptr<Round>& round,
              std::size_t begin, std::size_t end, int attempt, const caf::error& err) {
  auto& st = self->state;
  if (gen != st.generation || !st.search) {
    ++st.counters.stale_replies;
    return;
  }
  if (attempt < st.settings.max_costing_retries) {
    ++st.counters.costing_retries;
    send_range(self, round, begin, end, attempt + 1);
    return;
  }
  st.search->cancel_search();
  SearchResult r = st.search->result();
  r.message = "edge costing failed: " + self->system().render(err);
  publish(self, std::move(r));
}

void send_range(coordinator_pointer self, const std::shared_ptr<Round>& round, std::size_t begin,
                std::size_t end, int attempt) {
  auto& st = self->state;
  const std::uint64_t gen = st.generation;
  cost_request req{gen, st.context, round->batch, begin, end};
  self->request(st.pool, caf::infinite, std::move(req))
      .then([self, gen, round, begin, end](cost_reply& r) { on_reply(self, gen, round, begin, end, r); },
            [self, gen, round, begin, end, attempt](caf::error& err) {
              on_error(self, gen, round, begin, end, attempt, err);
            });
}

// Sends `batch` as one round split into `ranges` requests and records an entry per expansion;
// the first is `on_demand` when the search is waiting for it.
void send_round(coordinator_pointer self, std::vector<Expansion> batch, bool first_on_demand) {
  auto& st = self->state;
  auto round = std::make_shared<Round>();
  std::size_t total = 0;
  for (const Expansion& x : batch) {
    round->first.push_back(total);
    total += x.edges.size();
  }
  round->batch = std::make_shared<std::vector<Expansion>>(std::move(batch));
  round->costs.assign(total, EdgeCost{});
  round->counters.assign(total, CostCounters{});
  for (std::size_t i = 0; i < round->batch->size(); ++i) {
    const bool demand = first_on_demand && i == 0;
    if (!demand) ++st.counters.speculated;
    st.entries[(*round->batch)[i].from] = {round, i, demand};
  }
  ++st.counters.rounds;
  ++st.rounds_in_flight;
  const std::size_t chunk = (total + st.settings.ranges - 1) / st.settings.ranges;
  round->pending = (total + chunk - 1) / chunk;
  for (std::size_t b = 0; b < total; b += chunk)
    send_range(self, round, b, std::min(total, b + chunk), 0);
}

// The queued vertices after those already in a round, at their current labels (an entry whose
// vertex's label has changed since is dropped and counted as a miss).
void peek_new(coordinator_state& st, std::size_t count) {
  st.search->peek_expansions(
      count, st.peeked,
      [&st](VertexId v, const Interval& depart) {
        const auto it = st.entries.find(v);
        if (it == st.entries.end()) return false;
        const Expansion& x = (*it->second.round->batch)[it->second.index];
        if (x.depart.lo == depart.lo && x.depart.hi == depart.hi) return true;
        if (!it->second.on_demand) ++st.counters.speculation_misses;
        st.entries.erase(it);
        return false;
      },
      4 * count + 16);
  st.peeked.erase(std::remove_if(st.peeked.begin(), st.peeked.end(),
                                 [](const Expansion& x) { return x.edges.empty(); }),
                  st.peeked.end());
}

// Keeps the pool busy: while fewer than two rounds are out, sends the next look-ahead round, so
// that the workers cost it while the coordinator works through the one that came back.
void top_up(coordinator_pointer self) {
  auto& st = self->state;
  const std::size_t k = st.settings.lookahead_expansions;
  // Not too far ahead of the search either: look-ahead deep in the queue is mostly wasted.
  if (k == 0 || st.rounds_in_flight >= 2 || !st.search || st.entries.size() >= 3 * k) return;
  peek_new(st, k);
  if (st.peeked.empty()) return;
  send_round(self, std::move(st.peeked), false);
  st.peeked.clear();
}

// Whether the costs of `e` cover every edge of `x` (same departure interval, each target among
// its edges); fills `costs` and `work` in x's edge order if so.
bool take_costs(const coordinator_state::Entry& e, const Expansion& x,
                std::vector<EdgeCost>& costs, CostCounters& work) {
  const Round& r = *e.round;
  const Expansion& s = (*r.batch)[e.index];
  if (!same_inputs(s, x)) return false;
  costs.resize(x.edges.size());
  work = CostCounters{};
  const std::size_t first = r.first[e.index];
  for (std::size_t i = 0; i < x.edges.size(); ++i) {
    const auto it = std::find_if(s.edges.begin(), s.edges.end(),
                                 [&](const Expansion::Edge& edge) { return edge.to == x.edges[i].to; });
    if (it == s.edges.end()) return false;
    const std::size_t k = first + static_cast<std::size_t>(it - s.edges.begin());
    costs[i] = r.costs[k];
    work += r.counters[k];
  }
  return true;
}

// One slice of the refinement (Refinement::step with refine_slice_cmc current-model calls);
// then either continue_atom with the generation or, when it is final, the refined plan.
void refine_slice(coordinator_pointer self) {
  auto& st = self->state;
  const auto t0 = std::chrono::steady_clock::now();
  const RefineStatus s = st.refinement->step(st.settings.refine_slice_cmc);
  st.refine_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++st.counters.refine_slices;
  if (s == RefineStatus::running) {
    self->send(self, continue_atom::value, st.generation);
    return;
  }
  SearchResult r = st.refinement->result();
  if (r.refinement) r.refinement->wall_s = st.refine_wall_s;
  publish(self, std::move(r));
}

// The search of the current generation ended: publish it, or, when it found a route and the
// problem refines, refine it first (its own preemptible step: a slice now, the rest through
// continue_atom, exactly as search slices are driven).
void search_done(coordinator_pointer self) {
  auto& st = self->state;
  SearchResult r = st.search->result();
  if (r.status != SearchStatus::found || !st.problem->refine.enabled) {
    publish(self, std::move(r));
    return;
  }
  // The search is over: its costing state goes; replies still out for look-ahead rounds find
  // no search and are dropped as stale (as after a publish).
  drop_search(st);
  try {
    st.refinement.emplace(*st.problem, std::move(r));
  } catch (const std::invalid_argument& e) {
    // Search accepted this problem, so this is not expected; say so rather than die.
    SearchResult bad;
    bad.status = SearchStatus::cancelled;
    bad.algorithm = st.problem->search.algorithm;
    bad.depart_time = st.problem->depart_time;
    bad.message = std::string("invalid problem for the refinement: ") + e.what();
    publish(self, std::move(bad));
    return;
  }
  st.refine_wall_s = 0.0;
  ++st.counters.refinements_started;
  refine_slice(self);
}

// Expands until the search waits for costs, the slice is used up, or the search ends.
void drive(coordinator_pointer self) {
  auto& st = self->state;
  for (;;) {
    if (!st.waiting) {
      if (st.slice_done >= st.settings.slice_expansions) {
        st.slice_done = 0;
        self->send(self, continue_atom::value, st.generation);
        return;
      }
      if (!st.search->next_expansion(st.current)) {
        search_done(self);
        return;
      }
      ++st.slice_done;
      if (st.current.edges.empty()) {
        if (const auto it = st.entries.find(st.current.from); it != st.entries.end()) {
          if (!it->second.on_demand) ++st.counters.speculation_misses;  // costed, not needed
          st.entries.erase(it);
        }
        st.search->complete_expansion(st.current, nullptr, CostCounters{});
        continue;
      }
      st.waiting = true;
    }
    auto it = st.entries.find(st.current.from);
    if (it != st.entries.end() && it->second.round->pending == 0 &&
        !take_costs(it->second, st.current, st.costs, st.work)) {
      if (!it->second.on_demand) ++st.counters.speculation_misses;
      st.entries.erase(it);
      it = st.entries.end();
    } else if (it != st.entries.end() && !same_inputs((*it->second.round->batch)[it->second.index],
                                                      st.current)) {
      if (!it->second.on_demand) ++st.counters.speculation_misses;  // label changed meanwhile
      st.entries.erase(it);
      it = st.entries.end();
    }
    if (it == st.entries.end()) {
      // Not in any round: cost it now, with the look-ahead not costed yet.
      std::vector<Expansion> batch{st.current};
      if (st.settings.lookahead_expansions > 0) {
        peek_new(st, st.settings.lookahead_expansions);
        for (Expansion& x : st.peeked) batch.push_back(std::move(x));
        st.peeked.clear();
      }
      send_round(self, std::move(batch), true);
      top_up(self);
      return;
    }
    if (it->second.round->pending > 0) {  // in a round still out: wait for it
      top_up(self);
      return;
    }
    if (!it->second.on_demand) ++st.counters.speculation_hits;
    st.entries.erase(it);
    st.waiting = false;
    st.search->complete_expansion(st.current, st.costs.data(), st.work);
    top_up(self);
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
        if (gen != s.generation) return;  // superseded
        if (s.refinement) {
          refine_slice(self);
          return;
        }
        if (!s.search || s.waiting) return;  // no search, or costing
        drive(self);
      },
      [self](restart_atom) { start_search(self); },
      [self](get_atom) -> coordinator_status {
        coordinator_status out = self->state.counters;
        out.generation = self->state.generation;
        out.forecast_version = self->state.forecast_version;
        out.running = self->state.search.has_value() || self->state.refinement.has_value();
        out.phase = self->state.search        ? coordinator_phase::searching
                    : self->state.refinement ? coordinator_phase::refining
                                             : coordinator_phase::idle;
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
