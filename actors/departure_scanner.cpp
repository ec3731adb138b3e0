// The departure-time scanner and its search workers (see departure_scanner.hpp for the behaviour).

#include "actors/departure_scanner.hpp"

#include "domain/route_refine.hpp"

#include <caf/actor_system.hpp>
#include <caf/actor_system_config.hpp>
#include <caf/send.hpp>
#include <caf/stateful_actor.hpp>
#include <caf/typed_event_based_actor.hpp>
#include <caf/typed_response_promise.hpp>

#include <algorithm>
#include <deque>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace meander::actors {

namespace {

// ---------------------------------------------------------------------------------------------
// Search worker: one search at a time, in slices, so that it handles other messages in between.

struct worker_job {
  caf::typed_response_promise<ScanPoint> promise;
  std::unique_ptr<Search> search;
  PlanningProblem problem;                  // for the refinement
  std::unique_ptr<Refinement> refinement;   // after a search that found a route, if it refines
};

struct worker_state {
  std::size_t slice = 0;
  std::uint64_t refine_slice_cmc = 0;
  // Invariant: exactly one worker_slice is in the mailbox while `jobs` is not empty.
  std::deque<worker_job> jobs;
  static inline const char* name = "meander.search_worker";
};

using worker_pointer = search_worker_actor::stateful_pointer<worker_state>;

search_worker_actor::behavior_type search_worker(worker_pointer self, std::size_t slice,
                                                 std::uint64_t refine_slice_cmc) {
  self->state.slice = slice;
  self->state.refine_slice_cmc = refine_slice_cmc;
  return {
      [self](const departure_request& r) -> caf::result<ScanPoint> {
        if (!r.base)
          return caf::make_error(caf::sec::invalid_argument, "departure request without a problem");
        PlanningProblem p = *r.base;
        p.depart_time = r.depart;
        std::unique_ptr<Search> s;
        try {
          s = std::make_unique<Search>(p);
        } catch (const std::invalid_argument& e) {
          // The sender's mistake: say so in the reply instead of dying (a death would be resent).
          return caf::make_error(caf::sec::invalid_argument, std::string("invalid problem: ") + e.what());
        }
        auto& st = self->state;
        auto promise = self->make_response_promise<ScanPoint>();
        st.jobs.push_back(worker_job{promise, std::move(s), std::move(p), nullptr});
        if (st.jobs.size() == 1) self->send(self, worker_slice{});
        return promise;
      },
      [self](worker_slice) {
        auto& st = self->state;
        if (st.jobs.empty()) return;
        worker_job& j = st.jobs.front();
        if (j.refinement) {  // the search is done; refine its route, a slice at a time
          if (j.refinement->step(st.refine_slice_cmc) == RefineStatus::running) {
            self->send(self, worker_slice{});
            return;
          }
          j.promise.deliver(to_scan_point(j.refinement->result()));
        } else if (j.search->step(st.slice) == SearchStatus::running) {
          self->send(self, worker_slice{});
          return;
        } else if (j.search->status() == SearchStatus::found && j.problem.refine.enabled) {
          // As scan_departures: the found route is refined (here in slices) before the reply.
          j.refinement = std::make_unique<Refinement>(j.problem, j.search->result());
          j.search.reset();
          self->send(self, worker_slice{});
          return;
        } else {
          j.promise.deliver(to_scan_point(j.search->result()));
        }
        st.jobs.pop_front();
        if (!st.jobs.empty()) self->send(self, worker_slice{});
      },
  };
}

// ---------------------------------------------------------------------------------------------
// Scanner.

struct scan_job {
  scan_job(DepartureScan s, PlanningProblem base, caf::typed_response_promise<ScanResult> rp)
      : scan(std::move(s)), problem(std::make_shared<const PlanningProblem>(std::move(base))),
        promise(std::move(rp)) {}
  DepartureScan scan;
  std::shared_ptr<const PlanningProblem> problem;  // shared by every departure_request
  caf::typed_response_promise<ScanResult> promise;
  std::size_t round_left = 0;  // departures of the current round not yet reported
};

struct scan_task {
  std::uint64_t scan = 0;
  double depart = 0.0;
  int attempt = 0;  // 0: first send; 1: resent after its worker went down
};

struct worker_slot {
  search_worker_actor worker;
  bool busy = false;
};

struct in_flight {
  scan_task task;
  std::size_t slot = 0;
  caf::actor_addr worker;
};

struct scanner_state {
  scanner_state() = default;
  scanner_state(const scanner_state&) = delete;
  scanner_state& operator=(const scanner_state&) = delete;
  // Workers are monitored, not linked (a link would take the scanner down with a killed
  // worker): stop them here, or ~actor_system waits for them forever.
  ~scanner_state() {
    for (auto& s : slots) caf::anon_send_exit(s.worker, caf::exit_reason::user_shutdown);
  }
  ScannerSettings settings;
  std::vector<worker_slot> slots;
  std::map<std::uint64_t, scan_job> scans;  // running scans by id
  std::deque<scan_task> queue;              // departures waiting for an idle worker
  // Requests out with a worker, by request number. A departure lost with a dying worker is
  // noticed either by the request's error or by the down message, whichever comes first: the
  // first erases it here and the second finds nothing to do. A worker that dies holding a
  // response promise sends no error at all in CAF 0.17, so the down message is essential.
  std::map<std::uint64_t, in_flight> out;
  std::uint64_t next_scan = 0;
  std::uint64_t next_request = 0;
  scanner_status counters;
  static inline const char* name = "meander.departure_scanner";
};

using scanner_pointer = departure_scanner_actor::stateful_pointer<scanner_state>;

search_worker_actor spawn_monitored_worker(scanner_pointer self) {
  auto w = self->spawn(search_worker, self->state.settings.slice_expansions,
                       self->state.settings.refine_slice_cmc);
  self->monitor(w);
  return w;
}

// Replaces the worker of `slot` if it is still `dead`.
void replace_worker(scanner_pointer self, std::size_t slot, const caf::actor_addr& dead) {
  auto& s = self->state.slots[slot];
  if (s.worker.address() != dead) return;
  s.worker = spawn_monitored_worker(self);
  s.busy = false;
  ++self->state.counters.respawned;
}

void fail_scan(scanner_pointer self, std::uint64_t id, const caf::error& err) {
  auto& st = self->state;
  auto it = st.scans.find(id);
  if (it == st.scans.end()) return;
  it->second.promise.deliver(err);
  st.scans.erase(it);  // its queued tasks are skipped, its late replies dropped
  ++st.counters.scans_failed;
}

void queue_round(scan_job& job, std::uint64_t id, std::deque<scan_task>& queue) {
  job.round_left = job.scan.pending().size();
  for (double t : job.scan.pending()) queue.push_back(scan_task{id, t, 0});
}

void dispatch(scanner_pointer self);

void on_point(scanner_pointer self, std::uint64_t req, ScanPoint& p) {
  auto& st = self->state;
  auto it = st.out.find(req);
  if (it == st.out.end()) return;  // already given up as lost
  const in_flight f = it->second;
  st.out.erase(it);
  if (st.slots[f.slot].worker.address() == f.worker) st.slots[f.slot].busy = false;
  ++st.counters.searches;
  auto job = st.scans.find(f.task.scan);
  if (job != st.scans.end()) {
    scan_job& j = job->second;
    p.depart = f.task.depart;  // the worker's echo, made exact by construction
    j.scan.report(p);
    if (--j.round_left == 0) {
      if (j.scan.done()) {
        j.promise.deliver(j.scan.result());
        st.scans.erase(job);
        ++st.counters.scans_done;
      } else {
        queue_round(j, f.task.scan, st.queue);
      }
    }
  }
  dispatch(self);
}

// CAF 0.17.6 has no broken_promise: a request whose worker died is either bounced with
// request_receiver_down or (held as a response promise) answered by nobody.
bool lost_with_worker(const caf::error& err) { return err == caf::sec::request_receiver_down; }

// The request recorded in `f` (already erased from `out`) failed with `err`.
void on_lost(scanner_pointer self, const in_flight& f, const caf::error& err) {
  auto& st = self->state;
  if (lost_with_worker(err) && f.task.attempt == 0 && st.scans.count(f.task.scan) > 0) {
    replace_worker(self, f.slot, f.worker);
    ++st.counters.resent;
    scan_task again = f.task;
    again.attempt = 1;
    st.queue.push_front(again);  // the dead worker is gone, so any slot is another worker
  } else {
    if (st.slots[f.slot].worker.address() == f.worker) {
      if (lost_with_worker(err))
        replace_worker(self, f.slot, f.worker);
      else
        st.slots[f.slot].busy = false;
    }
    fail_scan(self, f.task.scan, err);
  }
  dispatch(self);
}

void on_error(scanner_pointer self, std::uint64_t req, const caf::error& err) {
  auto& st = self->state;
  auto it = st.out.find(req);
  if (it == st.out.end()) return;  // already handled through the down message
  const in_flight f = it->second;
  st.out.erase(it);
  on_lost(self, f, err);
}

void on_down(scanner_pointer self, const caf::down_msg& dm) {
  auto& st = self->state;
  for (std::size_t i = 0; i < st.slots.size(); ++i) replace_worker(self, i, dm.source);
  std::vector<in_flight> lost;
  for (auto it = st.out.begin(); it != st.out.end();) {
    if (it->second.worker == dm.source) {
      lost.push_back(it->second);
      it = st.out.erase(it);
    } else {
      ++it;
    }
  }
  for (const auto& f : lost) on_lost(self, f, caf::make_error(caf::sec::request_receiver_down));
  dispatch(self);
}

// Hands queued departures to idle workers, one each.
void dispatch(scanner_pointer self) {
  auto& st = self->state;
  for (std::size_t i = 0; i < st.slots.size(); ++i) {
    auto& slot = st.slots[i];
    if (slot.busy) continue;
    auto job = st.scans.end();
    scan_task t;
    while (job == st.scans.end() && !st.queue.empty()) {  // skip tasks of failed scans
      t = st.queue.front();
      st.queue.pop_front();
      job = st.scans.find(t.scan);
    }
    if (job == st.scans.end()) return;  // nothing left to hand out
    const std::uint64_t req = st.next_request++;
    st.out.emplace(req, in_flight{t, i, slot.worker.address()});
    slot.busy = true;
    self->request(slot.worker, caf::infinite, departure_request{job->second.problem, t.depart})
        .then([self, req](ScanPoint& p) { on_point(self, req, p); },
              [self, req](caf::error& err) { on_error(self, req, err); });
  }
}

departure_scanner_actor::behavior_type scanner(scanner_pointer self, ScannerSettings settings) {
  auto& st = self->state;
  st.settings = settings;
  for (std::size_t i = 0; i < settings.workers; ++i)
    st.slots.push_back(worker_slot{spawn_monitored_worker(self), false});
  self->set_down_handler([self](const caf::down_msg& dm) { on_down(self, dm); });
  return {
      [self](scan_request& r) -> caf::result<ScanResult> {
        auto& s = self->state;
        std::optional<DepartureScan> scan;
        try {
          scan.emplace(r.settings);
        } catch (const std::invalid_argument& e) {
          ++s.counters.scans_failed;
          return caf::make_error(caf::sec::invalid_argument,
                                 std::string("invalid scan settings: ") + e.what());
        }
        const std::uint64_t id = s.next_scan++;
        auto promise = self->make_response_promise<ScanResult>();
        auto it = s.scans.try_emplace(id, std::move(*scan), std::move(r.base), promise).first;
        queue_round(it->second, id, s.queue);
        dispatch(self);
        return promise;
      },
      [self](caf::get_atom) -> scanner_status {
        scanner_status out = self->state.counters;
        for (const auto& s : self->state.slots) out.workers.push_back(s.worker);
        return out;
      },
  };
}

}  // namespace

search_worker_actor spawn_search_worker(caf::actor_system& sys, std::size_t slice_expansions,
                                        std::uint64_t refine_slice_cmc) {
  return sys.spawn(search_worker, slice_expansions, refine_slice_cmc);
}

departure_scanner_actor spawn_departure_scanner(caf::actor_system& sys,
                                                const ScannerSettings& settings) {
  if (settings.workers == 0)
    throw std::invalid_argument("departure scanner: needs at least one worker");
  return sys.spawn(scanner, settings);
}

}  // namespace meander::actors
