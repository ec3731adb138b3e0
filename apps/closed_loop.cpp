// The closed-loop runner (closed_loop.hpp): a scenario through the actor runtime on a simulated
// clock, the simulated glider following each plan through the true field.
//
// Log: one JSON object per line, keys in a fixed order, "seq" and "t" first. Anything that
// depends on wall-clock timing (searches abandoned, search work counted by a runtime that
// speculates, elapsed time) is in the object "wall", always the last key and always flat, so
// that `sed 's/,"wall":{[^}]*}//'` leaves the part that two runs must agree on.

#include "apps/closed_loop.hpp"

#include "apps/plan_session.hpp"
#include "apps/report.hpp"
#include "domain/glider_sim.hpp"
#include "domain/utc_time.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

namespace meander::app {

namespace {


using json = nlohmann::ordered_json;
namespace fs = std::filesystem;


std::string fixed(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// One stop of the runner: a timeline event, or a periodic surfacing (event == nullptr).
struct Stop {
  double time = 0.0;
  const ScenarioEvent* event = nullptr;
};

class Runner : private SessionListener {
 public:
  Runner(const ScenarioConfig& s, std::ostream& log, const ClosedLoopOptions& o)
      : s_(s),
        m_(s.mission),
        log_(log),
        idle_timeout_(std::chrono::milliseconds(static_cast<long long>(o.idle_timeout_s * 1000.0))),
        geo_(m_.geo.enabled ? m_.geo.mapping : nullptr),
        narration_(o.narration),
        keep_track_(o.keep_track_on_no_route),
        probe_times_(o.probe_times),
        probes_(o.probe_times.size()) {
    std::sort(probe_times_.begin(), probe_times_.end());
  }

  /// Runs the whole scenario; returns the summary.
  json run(const std::vector<std::shared_ptr<const CurrentField>>& truth);
  /// What scenario.svg draws, complete after run() (its field: the truth passed to run()).
  const ScenarioPlotData& plot_data() const { return plot_; }
  const std::optional<SearchResult>& first_plan() const { return first_plan_; }
  /// The true positions at the sorted probe times.
  std::vector<std::optional<Vec2>> probes(const std::vector<double>& asked) const {
    std::vector<std::optional<Vec2>> out;
    for (double t : asked) {
      const auto k = static_cast<std::size_t>(std::lower_bound(probe_times_.begin(), probe_times_.end(), t) - probe_times_.begin());
      out.push_back(k < probes_.size() ? probes_[k] : std::nullopt);
    }
    return out;
  }

 private:
  // --- log records -------------------------------------------------------------------------
  json record(double t, const char* event) {
    json j;
    j["seq"] = seq_++;
    j["t"] = t;
    if (geo_) j["utc"] = iso8601_utc(m_.geo.depart_unix_s + t);
    j["event"] = event;
    return j;
  }
  void put_point(json& j, const char* key, const Vec2& p) const {
    json q;
    q["x"] = p.x();
    q["y"] = p.y();
    if (geo_) {
      double lon = 0.0, lat = 0.0;
      geo_->to_geographic(p.x(), p.y(), lon, lat);
      q["lon"] = lon;
      q["lat"] = lat;
    }
    j[key] = q;
  }
  void write(const json& j) {
    log_ << j.dump() << "\n";
    log_.flush();
    if (!log_) throw std::runtime_error("cannot write the event log");
  }
  void say(double t, const std::string& text) const {
    if (narration_ == nullptr) return;
    std::ostream& out = *narration_;
    out << "  t=" << std::left;
    out.width(12);
    out << (geo_ ? fixed(t / 3600.0, 2) + " h" : fixed(t)) << text << "\n";
  }
  /// A mission time for people: the time units, or for a geographic mission UTC and hours.
  std::string when(double t) const {
    if (!geo_) return "t=" + fixed(t);
    return iso8601_utc(m_.geo.depart_unix_s + t) + " (" + fixed(t / 3600.0, 2) + " h)";
  }
  std::string where(const Vec2& p) const {
    if (!geo_) return "(" + fixed(p.x()) + ", " + fixed(p.y()) + ")";
    double lon = 0.0, lat = 0.0;
    geo_->to_geographic(p.x(), p.y(), lon, lat);
    return "(lon " + fixed(lon, 4) + ", lat " + fixed(lat, 4) + ")";
  }

  // --- runtime inputs ------------------------------------------------------------------------
  void wait(const std::string& after, double t) {
    now_ = t;
    if (!session_->wait_idle_and_drain(*this, idle_timeout_))
      throw RuntimeHang("the planner runtime did not become idle within " +
                        fixed(static_cast<double>(idle_timeout_.count()) / 1000.0, 0) + " s after " + after +
                        " at t=" + fixed(t));
  }
  void post_fix(double t, const Vec2& p, const char* source) {
    json j = record(t, "position_fix");
    j["source"] = source;
    put_point(j, "position", p);
    j["waypoint"] = sim_->has_track() ? static_cast<long long>(sim_->next_waypoint()) : -1;
    j["waypoints"] = sim_->has_track() ? static_cast<long long>(sim_->track().waypoints.size()) : 0;
    j["drifting"] = sim_->drifting();
    write(j);
    runtime().position_fix(t, p);
    fix_time_ = t;
    fix_pos_ = p;
    wait("a position fix", t);
  }
  void post_battery(double t, const char* source) {
    json j = record(t, "battery_reading");
    j["source"] = source;
    j["remaining_wh"] = *battery_wh_;
    write(j);
    runtime().battery_reading(t, *battery_wh_);
    wait("a battery reading", t);
  }

  // --- the session's events (SessionListener), logged at the stop's time now_ -----------------
  void forecast_loaded(const RuntimeEvent& e) override;
  void forecast_rejected(const RuntimeEvent& e) override;
  void fallback_triggered(const RuntimeEvent& e) override;
  void plan(const PublishedPlan& p) override;
  PlannerRuntime& runtime() { return session_->runtime(); }

  // --- the run's parts -----------------------------------------------------------------------
  /// The timeline's events and the periodic surfacings, in time order (a surfacing at an
  /// event's time is that event's).
  std::vector<Stop> stops() const;
  void log_start();
  /// At a stop the glider surfaces: a fix (unless the stop is a fix itself, or it has not
  /// moved), the stop's own input, then its battery. Returns false when the scenario ended.
  bool surface(const Stop& stop);
  void post_event(double t, const ScenarioEvent& e);
  json summary(const RuntimeCounters& counters, const SessionState& st, double elapsed_s);

  // --- flying --------------------------------------------------------------------------------
  /// Flies to `t1`, recording the probes on the way; returns false when the scenario ended.
  bool fly(double t1);
  /// Flies to `t1` (no probe inside); returns false when the scenario ended on the way.
  bool fly_segment(double t1);
  /// A point of the flown track, and an event marked on the picture.
  void track_point(double t, const Vec2& p, bool jump = false) { plot_.flown.push_back({t, p, jump}); }
  void mark(double t, const Vec2& p, const char* kind, const std::string& text) {
    plot_.events.push_back({t, p, kind, text});
  }
  void end(double t, const std::string& outcome, const std::string& message) {
    outcome_ = outcome;
    outcome_message_ = message;
    track_point(t, sim_->position());
    mark(t, sim_->position(), "end", "end: " + outcome);
    json j = record(t, "end");
    j["outcome"] = outcome;
    j["message"] = message;
    put_point(j, "position", sim_->position());
    if (battery_wh_) j["battery_wh"] = *battery_wh_;
    write(j);
    say(t, "end: " + message);
  }

  const ScenarioConfig& s_;
  const MissionConfig& m_;
  std::ostream& log_;
  std::chrono::milliseconds idle_timeout_;
  std::shared_ptr<const GeoMapping> geo_;
  std::unique_ptr<PlanSession> session_;
  double now_ = 0.0;  // the stop whose inputs the runtime is handling
  std::unique_ptr<GliderSimulator> sim_;
  std::uint64_t seq_ = 0;

  std::optional<double> battery_wh_;
  double fix_time_ = 0.0;
  Vec2 fix_pos_{0.0, 0.0};
  Vec2 goal_{0.0, 0.0};         // the goal the glider is flying to (primary or fallback)
  bool to_fallback_ = false;    // the plan it follows leads to the fallback
  bool have_plan_ = false;

  std::string outcome_;
  std::string outcome_message_;
  std::optional<double> arrival_time_;
  std::uint64_t plans_followed_ = 0, waypoints_reached_ = 0;
  double ground_distance_ = 0.0, drift_duration_ = 0.0;
  std::optional<SearchResult> last_plan_;
  ScenarioPlotData plot_;
  std::shared_ptr<const GridGraph> plot_graph_;  // planar land for the picture
  std::ostream* narration_ = nullptr;
  bool keep_track_ = false;
  std::uint64_t kept_tracks_ = 0;  // replans without a route while a track was kept
  std::vector<double> probe_times_;              // sorted
  std::vector<std::optional<Vec2>> probes_;      // per probe_times_
  std::size_t next_probe_ = 0;
  std::optional<SearchResult> first_plan_;
};

void Runner::forecast_loaded(const RuntimeEvent& e) {
  const double t = now_;
  json j = record(t, "forecast_loaded");
  j["forecast_version"] = e.forecast.version;
  j["label"] = e.forecast.label;
  const ForecastId& f = e.forecast;
  // netCDF forecasts: who made it, its run and its age at the simulated time.
  std::string about;
  if (!f.files.empty()) {
    j["provider"] = f.provider.empty() ? json(nullptr) : json(f.provider);
    j["run_utc"] = std::isfinite(f.run_unix_s) ? json(iso8601_utc(f.run_unix_s)) : json(nullptr);
    const double age_h = geo_ && std::isfinite(f.run_unix_s) ? (m_.geo.depart_unix_s + t - f.run_unix_s) / 3600.0
                                                             : std::numeric_limits<double>::quiet_NaN();
    j["run_age_h"] = std::isfinite(age_h) ? json(age_h) : json(nullptr);
    if (!f.warnings.empty()) j["warnings"] = f.warnings;
    if (!f.provider.empty()) about += f.provider;
    if (std::isfinite(f.run_unix_s)) {
      char age[48] = "";
      if (std::isfinite(age_h)) std::snprintf(age, sizeof age, ", %.1f h old", age_h);
      about += (about.empty() ? "run " : "; run ") + iso8601_utc(f.run_unix_s) + age;
    }
  }
  write(j);
  say(t, "forecast v" + std::to_string(e.forecast.version) + " loaded: " + e.forecast.label +
             (about.empty() ? std::string() : " (" + about + ")"));
  for (const std::string& w : f.warnings) say(t, "warning: " + w);
  mark(t, sim_->position(), "forecast", "forecast v" + std::to_string(e.forecast.version) + " loaded");
}

void Runner::forecast_rejected(const RuntimeEvent& e) {
  const double t = now_;
  json j = record(t, "forecast_rejected");
  j["label"] = e.forecast.label;
  j["message"] = e.message;
  write(j);
  say(t, "forecast rejected (the last good one stays): " + e.message);
  mark(t, sim_->position(), "event", "forecast rejected");
}

void Runner::fallback_triggered(const RuntimeEvent& e) {
  const double t = now_;
  json j = record(t, "fallback_triggered");
  j["remaining_wh"] = e.energy.remaining_wh;
  j["needed_wh"] = e.energy.needed_wh;
  j["margin_wh"] = e.energy.margin_wh;
  put_point(j, "fallback_goal", e.fallback_goal);
  write(j);
  say(t, "battery cannot cover the plan (margin " + fixed(e.energy.margin_wh, 1) +
             " Wh): diverting to the fallback " + where(e.fallback_goal));
  mark(t, sim_->position(), "fallback",
       "battery margin " + fixed(e.energy.margin_wh, 1) + " Wh: to the fallback");
}

void Runner::plan(const PublishedPlan& p) {
  const double t = now_;
  const RuntimeEvent& e = p.event;
  const SearchResult& r = e.plan;
  json j = record(t, "plan");
  j["forecast_version"] = e.forecast.version;
  j["status"] = to_string(r.status);
  j["to"] = e.to_fallback ? "fallback" : "goal";
  put_point(j, "goal", e.goal);
  j["depart"] = r.depart_time;
  const bool found = r.status == SearchStatus::found;
  if (found) {
    j["arrival"] = {r.arrival.lo, r.arrival.hi};
    j["waypoints"] = r.path.size();
    if (r.refinement) {  // the graph route's arrival beside the refined one (route.json's block)
      json f;
      f["status"] = r.refinement->status;
      f["improved"] = r.refinement->improved;
      f["graph_arrival"] = {r.refinement->graph_arrival.lo, r.refinement->graph_arrival.hi};
      f["graph_waypoints"] = r.refinement->graph_waypoints;
      f["legs_costed"] = r.refinement->work.rcfc;
      j["refinement"] = f;
    }
  } else {
    j["message"] = r.message;
  }
  if (e.has_energy) {
    json en;
    en["remaining_wh"] = e.energy.remaining_wh;
    en["needed_wh"] = e.energy.needed_wh;
    en["margin_wh"] = e.energy.margin_wh;
    en["sufficient"] = e.energy.sufficient;
    j["energy"] = en;
  }
  json wall;
  wall["expanded"] = r.counters.expanded;
  wall["cmc"] = r.counters.cmc;
  j["wall"] = wall;
  write(j);

  std::string text = "plan on forecast v" + std::to_string(e.forecast.version) + ": " + to_string(r.status);
  if (found) {
    text += ", to the " + std::string(e.to_fallback ? "fallback" : "goal") + ", depart " +
            (geo_ ? fixed(r.depart_time / 3600.0, 2) + " h" : fixed(r.depart_time)) + ", arrival [" +
            (geo_ ? fixed(r.arrival.lo / 3600.0, 2) + ", " + fixed(r.arrival.hi / 3600.0, 2) + "] h"
                  : fixed(r.arrival.lo) + ", " + fixed(r.arrival.hi) + "]") +
            ", " + std::to_string(r.path.size()) + " waypoints";
    if (e.has_energy) text += ", margin " + fixed(e.energy.margin_wh, 1) + " Wh";
    if (r.refinement) {
      const GeoFrame frame = geo_frame(m_);
      text += "; refined: " + refinement_text(r, frame.mapping ? &frame : nullptr);
    }
  } else if (!r.message.empty()) {
    text += " (" + r.message + ")";
  }
  say(t, text);

  if (found) {
    sim_->follow(track_from_plan(r, e.goal, s_.simulation.arrival_tolerance));
    goal_ = e.goal;
    to_fallback_ = e.to_fallback;
    have_plan_ = true;
    ++plans_followed_;
    last_plan_ = r;
    if (!first_plan_) first_plan_ = r;
    ScenarioPlotData::Plan drawn;
    drawn.t = t;
    drawn.to_fallback = e.to_fallback;
    drawn.forecast_version = e.forecast.version;
    for (const Waypoint& w : r.path) drawn.path.push_back(w.position);
    plot_.plans.push_back(std::move(drawn));
    return;
  }
  if (r.status == SearchStatus::cancelled) return;  // superseded; the newer plan follows
  if (keep_track_ && have_plan_) {  // the vehicle keeps flying the route it has
    ++kept_tracks_;
    say(t, "no new route: the glider keeps the route it has");
    return;
  }
  // No route from where the glider is: the scenario cannot go on.
  sim_->clear_track();
  have_plan_ = false;
  if (outcome_.empty()) {
    outcome_ = "no_route";
    outcome_message_ = std::string("no route (") + to_string(r.status) + ")" +
                       (r.message.empty() ? "" : ": " + r.message);
  }
}

bool Runner::fly(double t1) {
  while (next_probe_ < probe_times_.size() && probe_times_[next_probe_] <= t1) {
    const double p = probe_times_[next_probe_];
    if (p > sim_->time() && !fly_segment(p)) return false;
    probes_[next_probe_++] = sim_->position();
  }
  return fly_segment(t1);
}

bool Runner::fly_segment(double t1) {
  const double t0 = sim_->time();
  double t_stop = t1;
  std::optional<BatteryDrain> drain;
  if (battery_wh_) {
    drain = drain_battery(m_.energy.model, *battery_wh_, t0, t1);
    if (drain->exhausted) t_stop = drain->exhausted_time;
  }
  const SimResult r = sim_->advance(t_stop);
  ground_distance_ += r.ground_distance;

  drift_duration_ += r.drift_duration;
  if (battery_wh_) battery_wh_ = drain_battery(m_.energy.model, *battery_wh_, t0, r.time).remaining_wh;
  for (const SimEvent& ev : r.events) {
    switch (ev.kind) {
      case SimEvent::Kind::waypoint_reached:
        ++waypoints_reached_;
        track_point(ev.time, ev.position);
        break;
      case SimEvent::Kind::drift_began:
      case SimEvent::Kind::drift_ended: {
        json j = record(ev.time, ev.kind == SimEvent::Kind::drift_began ? "drift_began" : "drift_ended");
        put_point(j, "position", ev.position);
        j["waypoint"] = ev.waypoint;
        write(j);
        track_point(ev.time, ev.position);
        mark(ev.time, ev.position, ev.kind == SimEvent::Kind::drift_began ? "drift_began" : "drift_ended",
             ev.kind == SimEvent::Kind::drift_began ? "drifting: current too strong" : "holding the track again");
        say(ev.time, ev.kind == SimEvent::Kind::drift_began
                         ? "drifting: the current is too strong to hold the track at " + where(ev.position)
                         : "holding the track again at " + where(ev.position));
        break;
      }
      case SimEvent::Kind::goal_reached: {
        ++waypoints_reached_;
        arrival_time_ = ev.time;
        track_point(ev.time, ev.position);
        json j = record(ev.time, "arrived");
        j["at"] = to_fallback_ ? "fallback" : "goal";
        put_point(j, "position", ev.position);
        put_point(j, "goal", goal_);
        if (battery_wh_) j["battery_wh"] = *battery_wh_;
        write(j);
        break;
      }
      case SimEvent::Kind::field_unavailable:
        break;  // reported by end() below
    }
  }
  track_point(r.time, r.position);  // where advance() stopped, after its events
  if (r.status == SimStatus::goal_reached) {
    end(r.time, to_fallback_ ? "fallback" : "goal",
        std::string("arrived at the ") + (to_fallback_ ? "fallback " : "goal ") + where(goal_) + " at " +
            when(r.time));
    return false;
  }
  if (r.status == SimStatus::field_unavailable) {
    const FieldStatus fs = r.events.empty() ? FieldStatus::outside_space : r.events.back().field_status;
    const char* why = fs == FieldStatus::outside_time ? "outside its times"
                      : fs == FieldStatus::land   ? "on land or missing data"
                                                  : "outside its coverage";
    end(r.time, "left_field", "the glider reached a point where the true field is " + std::string(why) + " " +
                                  where(r.position));
    return false;
  }
  if (drain && drain->exhausted) {
    end(r.time, "battery_exhausted", "the battery ran flat at " + where(r.position));
    return false;
  }
  return true;
}

json Runner::run(const std::vector<std::shared_ptr<const CurrentField>>& truth) {
  const auto wall_start = std::chrono::steady_clock::now();
  const ScenarioSimulation& sim = s_.simulation;
  GliderSimSettings gs;
  gs.speed = m_.vehicle_speed;
  gs.max_step = sim.step;
  gs.arrival_tolerance = sim.arrival_tolerance;
  sim_ = std::make_unique<GliderSimulator>(truth, gs, s_.start_time(), m_.start);
  battery_wh_ = sim.battery_wh;
  fix_time_ = s_.start_time();
  fix_pos_ = m_.start;
  goal_ = m_.goal;
  log_start();
  plot_.title = s_.name.empty() ? s_.source : s_.name;
  if (m_.geo.enabled) plot_.geo = geo_frame(m_);
  plot_.domain = m_.domain;
  plot_.field = truth.empty() ? nullptr : truth.front().get();
  plot_.field_time = s_.start_time();
  plot_.field_label = m_.geo.enabled ? "true |c| (m/s) at start" : "true |c| at start";
  plot_.start = m_.start;
  plot_.goal = m_.goal;
  if (m_.energy.enabled) plot_.fallback = m_.energy.fallback;
  if (!m_.geo.enabled) {
    try {  // an analytic mission's land, for the picture only
      plot_graph_ = make_problem(m_).graph;
      plot_.graph = plot_graph_.get();
    } catch (const std::exception&) {
      plot_.graph = nullptr;
    }
  }
  track_point(s_.start_time(), m_.start);

  session_ = std::make_unique<PlanSession>(m_, SessionOutputs{});
  bool running = true;
  for (const Stop& stop : stops()) {
    if (!fly(stop.time) || !surface(stop)) {
      running = false;
      break;
    }
  }
  if (running && fly(sim.end_time))
    end(sim.end_time, "end_time",
        "simulation.end_time reached before the glider arrived, at " + where(sim_->position()));
  if (outcome_ == "goal" || outcome_ == "fallback")  // it stays where it arrived
    for (std::size_t k = next_probe_; k < probes_.size(); ++k) probes_[k] = sim_->position();
  const RuntimeCounters counters = runtime().counters();
  const SessionState st = session_->state();
  runtime().stop();  // every input was followed by wait(): nothing is left to log
  return summary(counters, st, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
}

std::vector<Stop> Runner::stops() const {
  const ScenarioSimulation& sim = s_.simulation;
  std::vector<Stop> stops;
  for (const ScenarioEvent& e : s_.timeline) stops.push_back({e.time, &e});
  if (sim.surface_period > 0.0) {
    for (long long k = 1;; ++k) {
      const double t = s_.start_time() + static_cast<double>(k) * sim.surface_period;
      if (!(t < sim.end_time)) break;
      const bool at_event = std::any_of(s_.timeline.begin(), s_.timeline.end(), [&](const ScenarioEvent& e) {
        return std::abs(e.time - t) <= 1e-9 * std::max(1.0, std::abs(t));
      });
      if (!at_event) stops.push_back({t, nullptr});
    }
  }
  std::stable_sort(stops.begin(), stops.end(), [](const Stop& a, const Stop& b) { return a.time < b.time; });
  return stops;
}

void Runner::log_start() {
  json j = record(s_.start_time(), "start");
  j["scenario"] = s_.name;
  j["mission"] = s_.mission_file.empty() ? std::string("(inline)") : fs::path(s_.mission_file).filename().string();
  j["algorithm"] = name(m_.search.algorithm);
  j["truth"] = s_.truth.field.description;
  j["truth_scale"] = s_.truth.scale;
  j["truth_offset"] = {s_.truth.offset.x(), s_.truth.offset.y()};
  put_point(j, "start", m_.start);
  put_point(j, "goal", m_.goal);
  if (m_.energy.enabled) {
    put_point(j, "fallback", m_.energy.fallback);
    j["battery_wh"] = *battery_wh_;
    j["reserve_wh"] = m_.energy.model.reserve_wh;
  }
  j["end_time"] = s_.simulation.end_time;
  write(j);
}

bool Runner::surface(const Stop& stop) {
  const double t = stop.time;
  const ScenarioEvent* e = stop.event;
  const bool moved = t != fix_time_ || sim_->position() != fix_pos_;
  if ((e == nullptr || e->kind != ScenarioEvent::Kind::position) && moved)
    post_fix(t, sim_->position(), "simulated");
  if (e != nullptr) post_event(t, *e);
  if (battery_wh_) post_battery(t, e != nullptr && e->kind == ScenarioEvent::Kind::battery ? "timeline" : "simulated");
  if (!outcome_.empty()) {  // no route
    end(t, outcome_, outcome_message_);
    return false;
  }
  return true;
}

void Runner::post_event(double t, const ScenarioEvent& e) {
  json j = record(t, to_string(e.kind));
  j["timeline"] = e.index;
  switch (e.kind) {
    case ScenarioEvent::Kind::forecast: {
      ForecastSource src;
      src.files = e.forecast.files;
      src.analytic = e.forecast.analytic;
      src.label = e.forecast.label;
      j["label"] = e.forecast.label;
      j["source"] = e.forecast.description;
      if (!e.forecast.files.empty()) {
        json files = json::array();
        for (const auto& f : e.forecast.files) files.push_back(fs::path(f).filename().string());
        j["files"] = files;
      }
      write(j);
      say(t, "new forecast: " + (e.forecast.label.empty() ? e.forecast.description
                                                          : e.forecast.label + " (" + e.forecast.description + ")"));
      runtime().load_forecast(std::move(src));
      wait("a forecast", t);
      return;
    }
    case ScenarioEvent::Kind::position: {
      const Vec2 p = e.position.value_or(sim_->position());
      j["source"] = e.position ? "timeline" : "simulated";
      put_point(j, "position", p);
      write(j);
      if (e.position) {
        sim_->set_position(p);
        track_point(t, p, true);
        mark(t, p, "fix", "position fix (moved there)");
        say(t, "position fix " + where(p) + " (the glider is moved there)");
      }
      post_fix(t, p, e.position ? "timeline" : "simulated");
      return;
    }
    case ScenarioEvent::Kind::battery:
      j["remaining_wh"] = e.battery_wh;
      write(j);
      say(t, "battery reading " + fixed(e.battery_wh, 1) + " Wh (simulated: " +
                 fixed(battery_wh_.value_or(0.0), 1) + " Wh)");
      battery_wh_ = e.battery_wh;  // the reading is the truth from here on
      return;
    case ScenarioEvent::Kind::goal:
      put_point(j, "goal", e.goal);
      write(j);
      say(t, "new goal " + where(e.goal));
      mark(t, e.goal, "goal", "new goal");
      runtime().set_goal(e.goal);
      wait("a new goal", t);
      return;
  }
}

json Runner::summary(const RuntimeCounters& counters, const SessionState& st, double elapsed_s) {
  json summary;
  summary["scenario"] = s_.name;
  summary["source"] = s_.source;
  summary["outcome"] = outcome_;
  summary["message"] = outcome_message_;
  summary["arrival_time"] = arrival_time_ ? json(*arrival_time_) : json(nullptr);
  if (geo_ && arrival_time_) summary["arrival_utc"] = iso8601_utc(m_.geo.depart_unix_s + *arrival_time_);
  summary["end_time"] = sim_->time();
  put_point(summary, "end_position", sim_->position());
  put_point(summary, "goal", goal_);
  summary["ended_at"] = outcome_ == "goal" ? "goal" : outcome_ == "fallback" ? "fallback" : "elsewhere";
  summary["energy_left_wh"] = battery_wh_ ? json(*battery_wh_) : json(nullptr);
  summary["replans"] = plans_followed_ > 0 ? plans_followed_ - 1 : 0;
  summary["plans"] = st.plans;
  summary["fallback_decisions"] = st.fallbacks;
  summary["forecasts_loaded"] = st.forecasts_loaded;
  summary["forecasts_rejected"] = st.forecasts_rejected;
  summary["forecast_version"] = counters.forecast_version;
  summary["waypoints_reached"] = waypoints_reached_;
  summary["ground_distance"] = ground_distance_;
  summary["drift_duration"] = drift_duration_;
  summary["log_records"] = seq_;
  if (keep_track_) summary["replans_without_route"] = kept_tracks_;
  json wall;
  wall["elapsed_s"] = elapsed_s;
  wall["searches_started"] = counters.searches_started;
  wall["searches_abandoned"] = counters.searches_abandoned;
  summary["wall"] = wall;
  return summary;
}

}  // namespace

ClosedLoopResult run_closed_loop(const ScenarioConfig& s,
                                 const std::vector<std::shared_ptr<const CurrentField>>& truth,
                                 std::ostream& log, const ClosedLoopOptions& options) {
  Runner runner(s, log, options);
  ClosedLoopResult out;
  out.summary = runner.run(truth);
  out.plot = runner.plot_data();
  out.first_plan = runner.first_plan();
  out.probes = runner.probes(options.probe_times);
  return out;
}

}  // namespace meander::app
