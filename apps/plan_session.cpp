#include "apps/plan_session.hpp"

#include "apps/plan_outputs.hpp"
#include "apps/report.hpp"

#include <nlohmann/json.hpp>

#include <limits>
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
  const fs::path& dir = outputs_.dir;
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
  const GeoFrame* geo = frame_.mapping ? &frame_ : nullptr;
  p.written_number = state_.plans_written + 1;
  try {
    // Operator files first, route.json last: a reader that sees the new route.json finds the
    // files that go with it. Files of an earlier plan never outlive one that has none.
    std::error_code ec;
    const MissionConfig& m = runtime_->mission();
    for (const std::string& f : {std::string("route.geojson"), m.outputs.goto_file, std::string("moos_points.txt")})
      if (!geo || r.path.size() < 2) fs::remove(dir / f, ec);
    if (geo) p.files = write_operator_outputs(dir, m, r, frame_);
    write_file_atomic((dir / "route.csv").string(), route_csv(r));
    p.files.push_back("route.csv");
    if (from_snapshot) {
      write_file_atomic((dir / "plot.svg").string(), plot_svg(problem, r, geo));
      p.files.push_back("plot.svg");
    } else {
      fs::remove(dir / "plot.svg", ec);  // a plot of an older plan must not pass for this one
    }
    std::string text = route_json(problem, r, std::numeric_limits<double>::quiet_NaN(), geo);
    if (outputs_.route_json_block) {
      nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
      j["daemon"] = nlohmann::ordered_json::parse(outputs_.route_json_block(p));
      text = j.dump(2) + "\n";
    }
    write_file_atomic((dir / "route.json").string(), text);
    p.files.push_back("route.json");
    p.written = true;
    ++state_.plans_written;
  } catch (const std::exception& x) {
    p.written = false;
    p.written_number = 0;
    p.write_error = x.what();
  }
}

}  // namespace meander::app
