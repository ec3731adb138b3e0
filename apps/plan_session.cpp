#include "config/problem_builder.hpp"
#include "apps/plan_session.hpp"

#include "apps/output_writer.hpp"
#include "apps/plan_outputs.hpp"

#include <system_error>
#include <utility>

namespace meander::app {

namespace fs = std::filesystem;

PlanSession::PlanSession(MissionConfig mission, SessionOutputs outputs)
    : outputs_(std::move(outputs)), frame_(geo_frame(mission)) {
  // route.json's "problem" block: the mission's settings; the field, profiles and land-masked
  // grid come with each plan's snapshot.
  summary_ = mission_settings(mission);
  runtime_ = std::make_unique<PlannerRuntime>(std::move(mission));
}

PlanSession::~PlanSession() = default;

std::size_t PlanSession::drain(SessionListener& listener, std::chrono::milliseconds wait) {
  std::size_t n = 0;
  for (auto e = runtime_->next_event(wait); e; e = runtime_->next_event(std::chrono::milliseconds(0))) {
    handle(*e, listener);
    ++n;
  }
  return n;
}

bool PlanSession::wait_idle_and_drain(SessionListener& listener, std::chrono::milliseconds timeout) {
  const bool idle = runtime_->wait_idle(timeout);
  drain(listener);
  return idle;
}

void PlanSession::stop(SessionListener& listener) {
  runtime_->stop();
  drain(listener);
}

std::optional<PublishedPlan> PlanSession::rewrite_last_good() {
  if (!state_.last_good_plan || outputs_.dir.empty()) return std::nullopt;
  PublishedPlan p = *state_.last_good_plan;
  p.written = false;
  p.written_number = 0;
  p.files.clear();
  p.write_error.clear();
  publish(p);
  if (p.written) {
    if (state_.last_plan && state_.last_plan->number == p.number) state_.last_plan = p;
    state_.last_good_plan = p;
  }
  return p;
}

void PlanSession::handle(const RuntimeEvent& e, SessionListener& listener) {
  if (e.has_energy) {
    state_.has_energy = true;
    state_.energy = e.energy;
  }
  switch (e.kind) {
    case RuntimeEvent::Kind::forecast_loaded:
      ++state_.forecasts_loaded;
      state_.forecast = e.forecast;
      listener.forecast_loaded(e);
      return;
    case RuntimeEvent::Kind::forecast_rejected:
      ++state_.forecasts_rejected;
      state_.last_rejected = e;
      listener.forecast_rejected(e);
      return;
    case RuntimeEvent::Kind::fallback_triggered:
      ++state_.fallbacks;
      state_.fallback_goal = e.fallback_goal;
      listener.fallback_triggered(e);
      return;
    case RuntimeEvent::Kind::plan: {
      PublishedPlan p;
      p.number = ++state_.plans;
      p.event = e;
      if (e.plan.status == SearchStatus::found && !outputs_.dir.empty()) publish(p);
      if (e.plan.status == SearchStatus::found) state_.last_good_plan = p;
      state_.last_plan = p;
      listener.plan(p);
      return;
    }
  }
}

void PlanSession::publish(PublishedPlan& p) {
  const RuntimeEvent& e = p.event;
  const SearchResult& r = e.plan;
  const MissionConfig& m = runtime_->mission();
  PlanningProblem problem = summary_;
  if (!r.path.empty()) problem.start = r.path.front().position;
  problem.goal = e.goal;
  problem.depart_time = r.depart_time;
  // The snapshot the plan was made on (the event carries it): its field, dive profiles and
  // land-masked grid make route.json's problem block and plot.svg what `meander plan` would
  // write, whatever forecasts came since.
  const bool from_snapshot = e.snapshot && e.snapshot->field && e.snapshot->graph;
  if (from_snapshot) {
    problem.field = e.snapshot->field;
    problem.dive_profiles = e.snapshot->dive_profiles;
    problem.graph = e.snapshot->graph;
  }
  PlanOutputContext ctx = plan_output_context(m, problem, r, &frame_);
  ctx.field_is_plans = from_snapshot;  // else plot.svg is removed, not drawn on another field
  // The operator files send the glider where this plan goes: the mission goal as the file
  // gives it, the fallback point as energy.fallback gives it, or any other goal mapped.
  ctx.goal_m = e.goal;
  if (e.goal != m.goal) {
    ctx.goal_lonlat_deg.reset();  // the writers map problem.goal
    if (ctx.geographic() && m.energy.enabled && e.goal == m.energy.fallback)
      ctx.goal_lonlat_deg = m.energy.fallback_lonlat;
  }
  p.written_number = state_.plans_written + 1;
  PublicationStamp stamp;
  stamp.forecast = e.forecast;
  stamp.to_fallback = e.to_fallback;
  if (outputs_.stamp) {
    outputs_.stamp(p, stamp);
    ctx.publication = stamp;
  }
  try {
    const WrittenOutputs w = write_plan_outputs(outputs_.dir, ctx);
    // Listed in the order they reached the disk (route.json last).
    for (auto it = w.written.rbegin(); it != w.written.rend(); ++it)
      p.files.push_back(fs::path(*it).filename().string());
    p.written = true;
    ++state_.plans_written;
  } catch (const std::exception& x) {
    p.written = false;
    p.written_number = 0;
    p.files.clear();
    p.write_error = x.what();
  }
}

}  // namespace meander::app
