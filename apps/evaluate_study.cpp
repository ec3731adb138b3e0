// EvaluationStudy (evaluate_study.hpp): a study loaded and its runs, each a pure function of the
// study and its index.
#include "apps/evaluate_study.hpp"

#include "apps/closed_loop.hpp"
#include "config/netcdf_forecast.hpp"
#include "config/problem_builder.hpp"
#include "config/study_config.hpp"
#include "domain/error_field.hpp"
#include "domain/geo_mapping.hpp"
#include "domain/glider_sim.hpp"
#include "domain/planner.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <streambuf>

namespace meander::app {

namespace {

using Fields = std::vector<std::shared_ptr<const CurrentField>>;

/// Swallows the closed-loop runner's event log (the study keeps only its results).
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return c == EOF ? 0 : c; }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

struct Level {
  std::string label;       ///< "0.05 m/s", "10 %", "hindcast.nc"
  double rms = 0.0;        ///< velocity units (error_field)
  double given = 0.0;      ///< as the study wrote it
  bool files = false;
};

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// The study's missions: listed, or drawn in the sample boxes where the forecast has water at
/// the departure and outside the graph.forbidden rectangles.
std::vector<StudyMission> draw_missions(const StudyConfig& s, const PlanningProblem& base, const Fields& forecast) {
  if (!s.sample) return s.missions;
  const StudySample& sm = *s.sample;
  StudyRng rng(sm.seed);
  auto water = [&](const Vec2& p) {
    if (!s.mission.domain.contains(p)) return false;
    for (const Rect& r : s.mission.forbidden)
      if (r.contains(p)) return false;
    for (const auto& f : forecast) {
      Vec2 c;
      if (f->velocity(p.x(), p.y(), base.depart_time, c) != FieldStatus::ok) return false;
    }
    return true;
  };
  std::vector<StudyMission> out;
  const long long max_draws = 1000LL * sm.count;
  for (long long d = 0; d < max_draws && static_cast<int>(out.size()) < sm.count; ++d) {
    StudyMission m;
    m.start = {rng.uniform(sm.start_box.x_min, sm.start_box.x_max), rng.uniform(sm.start_box.y_min, sm.start_box.y_max)};
    m.goal = {rng.uniform(sm.goal_box.x_min, sm.goal_box.x_max), rng.uniform(sm.goal_box.y_min, sm.goal_box.y_max)};
    if ((m.goal - m.start).norm() < sm.min_distance || !water(m.start) || !water(m.goal)) continue;
    m.name = "m" + std::to_string(out.size());
    out.push_back(m);
  }
  if (static_cast<int>(out.size()) < sm.count)
    throw ConfigError(s.source, "sample", "only " + std::to_string(out.size()) + " of " + std::to_string(sm.count) +
                                              " start/goal pairs found in water, inside the domain and at least "
                                              "min_distance apart after " + std::to_string(max_draws) + " draws");
  return out;
}

class Study {
 public:
  Study(const StudyConfig& s, std::vector<StudyMission> missions, PlanningProblem base, Fields forecast,
        std::vector<Level> levels, Fields file_truth, double idle_timeout_s)
      : s_(s),
        missions_(std::move(missions)),
        base_(std::move(base)),
        forecast_(std::move(forecast)),
        levels_(std::move(levels)),
        file_truth_(std::move(file_truth)),
        idle_timeout_s_(idle_timeout_s) {
    for (std::size_t i = 0; i < missions_.size(); ++i)
      scenarios_.push_back(study_scenario(s_, missions_[i], Strategy::nominal_replan, i));
  }

  const std::vector<StudyMission>& missions() const { return missions_; }
  const std::vector<Level>& levels() const { return levels_; }
  int realisations() const { return levels_.size() == 1 && levels_[0].files ? 1 : s_.truth.realisations; }

  /// The truth of (mission, level, realisation): the same for every strategy, and for every
  /// level the same error pattern scaled (common random numbers across levels and strategies).
  Fields truth(std::size_t mission, std::size_t level, std::size_t realisation) const {
    const Level& l = levels_[level];
    if (l.files) return file_truth_;
    if (l.rms == 0.0) return forecast_;
    ErrorFieldSpec spec;
    spec.component_rms = l.rms;
    spec.length_scale = s_.truth.length_scale;
    spec.time_scale = s_.truth.time_scale;
    spec.seed = derive_seed(s_.truth.seed, mission, realisation);
    spec.divergence_free = s_.truth.divergence_free;
    Fields out;
    for (const auto& f : forecast_) out.push_back(std::make_shared<RandomErrorField>(f, spec));
    return out;
  }

  EvaluationJobResult run(const EvaluationJob& j) const {
    const auto t0 = std::chrono::steady_clock::now();
    EvaluationJobResult out;
    try {
      const Fields truth = this->truth(j.mission, j.level, j.realisation);
      switch (j.strategy) {
        case Strategy::straight: out.run = fly_direct(j, truth); break;
        case Strategy::hindsight: out.run = fly_hindsight(j, truth); break;
        default: out.run = fly_closed_loop(j, truth); break;
      }
    } catch (const std::exception& e) {
      out.error = e.what();
    }
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }

 private:
  const ScenarioConfig& scenario(std::size_t mission) const { return scenarios_[mission]; }
  double probe_time() const { return base_.depart_time + s_.position_after; }

  GliderSimSettings sim_settings(const ScenarioConfig& sc) const {
    GliderSimSettings gs;
    gs.speed = sc.mission.vehicle_speed;
    gs.max_step = sc.simulation.step;
    gs.arrival_tolerance = sc.simulation.arrival_tolerance;
    return gs;
  }

  /// Energy and the reserve: used, and whether the reserve was kept, over [depart, t_end].
  void account_energy(const ScenarioConfig& sc, double t_end, RunOutcome& r) const {
    if (!sc.mission.energy.enabled || !sc.simulation.battery_wh) return;
    const BatteryDrain d = drain_battery(sc.mission.energy.model, *sc.simulation.battery_wh, r.depart, t_end);
    r.energy_used_wh = *sc.simulation.battery_wh - d.remaining_wh;
    if (d.remaining_wh < sc.mission.energy.model.reserve_wh) r.success = false;
  }

  /// Flies `track` through the truth from the mission's start, recording the probe.
  void fly_track(const ScenarioConfig& sc, const Fields& truth, GliderTrack track, RunOutcome& r) const {
    GliderSimulator sim(truth, sim_settings(sc), r.depart, sc.mission.start);
    sim.follow(std::move(track));
    const double end = sc.simulation.end_time;
    SimResult res;
    if (probe_time() <= end) {
      res = sim.advance(std::max(probe_time(), r.depart));
      if (res.status != SimStatus::field_unavailable) r.probe_position = sim.position();
    }
    if (res.status != SimStatus::goal_reached && res.status != SimStatus::field_unavailable) res = sim.advance(end);
    r.outcome = res.status == SimStatus::goal_reached ? "goal"
                : res.status == SimStatus::field_unavailable ? "left_field"
                                                             : "end_time";
    if (res.status == SimStatus::goal_reached) {
      r.arrived = true;
      for (const SimEvent& e : res.events)
        if (e.kind == SimEvent::Kind::goal_reached) r.arrival = e.time;
      if (!r.arrival) r.arrival = sim.time();
    }
    r.success = r.arrived;
    account_energy(sc, r.arrival.value_or(sim.time()), r);
  }

  RunOutcome fly_direct(const EvaluationJob& j, const Fields& truth) const {
    const ScenarioConfig& sc = scenario(j.mission);
    RunOutcome r;
    r.depart = sc.start_time();
    GliderTrack track;
    track.waypoints.push_back(sc.mission.goal);
    fly_track(sc, truth, track, r);
    return r;
  }

  RunOutcome fly_hindsight(const EvaluationJob& j, const Fields& truth) const {
    const ScenarioConfig& sc = scenario(j.mission);
    PlanningProblem p = base_;
    p.start = sc.mission.start;
    p.goal = sc.mission.goal;
    p.search.algorithm = nominal_counterpart(base_.search.algorithm);
    if (p.dive_profiles.empty()) {
      p.field = truth.front();
    } else {
      p.dive_profiles = truth;
      p.field = truth.front();
    }
    const SearchResult plan = solve(p);
    RunOutcome r;
    r.depart = p.depart_time;
    if (plan.status != SearchStatus::found) {
      r.outcome = "no_route";
      return r;
    }
    r.promised = plan.arrival;
    r.predicted_box = predicted_position_box(plan.path, probe_time(), s_.position_margin);
    fly_track(sc, truth, track_from_plan(plan, p.goal, sc.simulation.arrival_tolerance), r);
    return r;
  }

  RunOutcome fly_closed_loop(const EvaluationJob& j, const Fields& truth) const {
    const ScenarioConfig sc = study_scenario(s_, missions_[j.mission], j.strategy, j.mission);
    NullBuffer nb;
    std::ostream log(&nb);
    ClosedLoopOptions o;
    o.idle_timeout_s = idle_timeout_s_;
    o.probe_times = {probe_time()};
    o.keep_track_on_no_route = true;
    const ClosedLoopResult res = run_closed_loop(sc, truth, log, o);
    RunOutcome r;
    r.depart = sc.start_time();
    r.outcome = res.summary["outcome"].get<std::string>();
    r.arrived = r.outcome == "goal";
    if (r.arrived) r.arrival = res.summary["arrival_time"].get<double>();
    r.success = r.arrived;
    r.replans = res.summary["replans"].get<std::uint64_t>();
    if (res.first_plan && res.first_plan->status == SearchStatus::found) {
      r.promised = res.first_plan->arrival;
      r.predicted_box = predicted_position_box(res.first_plan->path, probe_time(), s_.position_margin);
    }
    if (!res.probes.empty()) r.probe_position = res.probes.front();
    if (sc.mission.energy.enabled && sc.simulation.battery_wh && !res.summary["energy_left_wh"].is_null()) {
      const double left = res.summary["energy_left_wh"].get<double>();
      r.energy_used_wh = *sc.simulation.battery_wh - left;
      if (left < sc.mission.energy.model.reserve_wh) r.success = false;
    }
    return r;
  }

  const StudyConfig& s_;
  std::vector<StudyMission> missions_;
  PlanningProblem base_;
  Fields forecast_;
  std::vector<Level> levels_;
  Fields file_truth_;
  double idle_timeout_s_;
  std::vector<ScenarioConfig> scenarios_;  // per mission, nominal replan (settings, start, goal)
};

Fields profile_fields_of(const PlanningProblem& p) {
  return p.dive_profiles.empty() ? Fields{p.field} : p.dive_profiles;
}


/// FNV-1a, 64 bits.
std::uint64_t fnv1a(const std::string& s, std::uint64_t h = 1469598103934665603ULL) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

struct EvaluationStudy::Impl {
  StudyConfig s;
  std::vector<Level> levels;
  std::unique_ptr<Study> study;
  std::vector<EvaluationJob> jobs;
  std::uint64_t fingerprint = 0;
};

EvaluationStudy::EvaluationStudy(const std::string& study_path, double idle_timeout_s) : impl_(std::make_unique<Impl>()) {
  StudyConfig& s = impl_->s;
  std::vector<Level>& levels = impl_->levels;
  std::vector<StudyMission> missions;
  PlanningProblem base;
  Fields forecast, file_truth;
    s = load_study_config(study_path);
    base = make_problem(s.mission);
    forecast = profile_fields_of(base);
    missions = draw_missions(s, base, forecast);
    if (s.truth.kind == StudyTruth::Kind::files) {
      MissionConfig m = s.mission;
      m.field.forecast.files = s.truth.files;
      const PlanningProblem tp = make_problem(m);
      file_truth = profile_fields_of(tp);
      if (file_truth.size() != forecast.size())
        throw ConfigError(s.source, "truth.files", "the truth has " + std::to_string(file_truth.size()) +
                                                      " dive profiles, the forecast " + std::to_string(forecast.size()));
      levels.push_back({s.truth.files_label, 0.0, 0.0, true});
    } else {
      double vmax = 0.0;
      for (const auto& f : forecast) vmax = std::max(vmax, f->max_speed());
      for (double v : s.truth.rms) {
        Level l;
        l.given = v;
        l.rms = s.truth.rms_relative ? v * vmax : v;
        l.label = s.truth.rms_relative ? fixed(100.0 * v, v * 100.0 == std::floor(v * 100.0) ? 0 : 1) + " %"
                                       : fixed(v, std::abs(v * 100.0 - std::round(v * 100.0)) < 1e-9 ? 2 : 3) +
                                             (s.mission.geo.enabled ? " m/s" : "");
        levels.push_back(l);
      }
    }
  impl_->study = std::make_unique<Study>(s, missions, base, forecast, levels, file_truth, idle_timeout_s);
  const Study& st = *impl_->study;
  for (std::size_t m = 0; m < st.missions().size(); ++m)
    for (std::size_t l = 0; l < levels.size(); ++l)
      for (int k = 0; k < st.realisations(); ++k) {
        std::vector<Strategy> list = s.strategies;
        if (std::find(list.begin(), list.end(), Strategy::hindsight) == list.end()) list.push_back(Strategy::hindsight);
        for (Strategy x : list) impl_->jobs.push_back({m, l, static_cast<std::size_t>(k), x});
      }
  std::ifstream in(study_path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  std::uint64_t h = fnv1a(text.str());
  h = fnv1a(std::to_string(impl_->jobs.size()), h);
  for (const StudyMission& m : st.missions()) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g;", m.start.x(), m.start.y(), m.goal.x(), m.goal.y());
    h = fnv1a(buf, h);
  }
  impl_->fingerprint = h;
}

EvaluationStudy::~EvaluationStudy() = default;

const std::vector<EvaluationJob>& EvaluationStudy::jobs() const noexcept { return impl_->jobs; }
const std::string& EvaluationStudy::name() const noexcept { return impl_->s.name; }
std::uint64_t EvaluationStudy::fingerprint() const noexcept { return impl_->fingerprint; }

EvaluationJobResult EvaluationStudy::run(std::size_t index) const noexcept {
  if (index >= impl_->jobs.size()) {
    EvaluationJobResult r;
    r.error = "no run " + std::to_string(index) + " (the study has " + std::to_string(impl_->jobs.size()) + ")";
    return r;
  }
  return impl_->study->run(impl_->jobs[index]);
}

std::string EvaluationStudy::describe() const {
  const Study& st = *impl_->study;
  const std::size_t cells = st.missions().size() * impl_->levels.size() * static_cast<std::size_t>(st.realisations());
  return std::to_string(st.missions().size()) + " missions x " + std::to_string(impl_->levels.size()) +
         " error levels x " + std::to_string(st.realisations()) + " truths x " +
         std::to_string(cells == 0 ? 0 : impl_->jobs.size() / cells) + " strategies = " +
         std::to_string(impl_->jobs.size()) + " runs";
}

EvaluationData EvaluationStudy::assemble(const std::vector<EvaluationJobResult>& results, double wall_s, int workers,
                                         int& failures) const {
  const StudyConfig& s = impl_->s;
  const Study& st = *impl_->study;
  const std::vector<EvaluationJob>& jobs = impl_->jobs;
  if (results.size() != jobs.size()) throw std::invalid_argument("assemble: one result per run is needed");
  EvaluationData data;
  data.study = s.name;
  data.source = s.source;
  data.geographic = s.mission.geo.enabled;
  data.time_unit_s = s.mission.geo.enabled ? 3600.0 : 1.0;
  for (const Level& l : impl_->levels) data.levels.push_back(l.label);
  for (const StudyMission& m : st.missions()) {
    data.missions.push_back(m.name);
    std::string note;
    if (s.mission.geo.enabled) {
      double lon0 = 0, lat0 = 0, lon1 = 0, lat1 = 0;
      s.mission.geo.mapping->to_geographic(m.start.x(), m.start.y(), lon0, lat0);
      s.mission.geo.mapping->to_geographic(m.goal.x(), m.goal.y(), lon1, lat1);
      note = "(lon " + fixed(lon0, 4) + ", lat " + fixed(lat0, 4) + ") -> (lon " + fixed(lon1, 4) + ", lat " +
             fixed(lat1, 4) + "), " + fixed((m.goal - m.start).norm() / 1000.0, 1) + " km";
    } else {
      note = "(" + fixed(m.start.x(), 3) + ", " + fixed(m.start.y(), 3) + ") -> (" + fixed(m.goal.x(), 3) + ", " +
             fixed(m.goal.y(), 3) + "), " + fixed((m.goal - m.start).norm(), 3);
    }
    data.mission_notes.push_back(note);
  }
  data.strategies = s.strategies;
  failures = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const EvaluationJob& j = jobs[i];
    std::optional<double> optimum;
    for (std::size_t h = 0; h < jobs.size(); ++h)
      if (jobs[h].strategy == Strategy::hindsight && jobs[h].mission == j.mission && jobs[h].level == j.level &&
          jobs[h].realisation == j.realisation)
        optimum = results[h].run.arrival;
    if (!results[i].error.empty()) {
      ++failures;
      std::cerr << "meander: evaluate: run " << i << " (" << st.missions()[j.mission].name << ", "
                << impl_->levels[j.level].label << ", truth " << j.realisation << ", " << to_string(j.strategy)
                << ") failed: " << results[i].error << "\n";
    }
    if (std::find(s.strategies.begin(), s.strategies.end(), j.strategy) == s.strategies.end()) continue;
    EvaluationRun r;
    r.mission = j.mission;
    r.level = j.level;
    r.realisation = j.realisation;
    r.strategy = j.strategy;
    r.outcome = results[i].run;
    r.measures = measure(results[i].run, optimum);
    r.optimum = optimum;
    r.wall_s = results[i].wall_s;
    r.node = results[i].node;
    r.error = results[i].error;
    data.runs.push_back(std::move(r));
  }
  data.wall_s = wall_s;
  data.workers = workers;
  const DataUncertaintyConfig& du = s.mission.data_uncertainty;
  if (du.source == DataUncertaintyConfig::Source::calibrated) {
    data.uncertainty = du.derived.text;
    data.coverage_target = du.calibration.coverage;
  }
  return data;
}

namespace {

nlohmann::json opt_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
std::optional<double> opt_double(const nlohmann::json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<double>();
}

}  // namespace

std::string job_result_to_json(const EvaluationJobResult& r) {
  nlohmann::json j;
  const RunOutcome& u = r.run;
  j["arrived"] = u.arrived;
  j["success"] = u.success;
  j["depart"] = u.depart;
  j["arrival"] = opt_json(u.arrival);
  j["promised"] = u.promised ? nlohmann::json::array({u.promised->lo, u.promised->hi}) : nlohmann::json(nullptr);
  j["box"] = u.predicted_box ? nlohmann::json::array({u.predicted_box->lo.x(), u.predicted_box->lo.y(),
                                                      u.predicted_box->hi.x(), u.predicted_box->hi.y()})
                             : nlohmann::json(nullptr);
  j["probe"] = u.probe_position ? nlohmann::json::array({u.probe_position->x(), u.probe_position->y()})
                                : nlohmann::json(nullptr);
  j["energy_used_wh"] = opt_json(u.energy_used_wh);
  j["replans"] = u.replans;
  j["outcome"] = u.outcome;
  j["wall_s"] = r.wall_s;
  j["error"] = r.error;
  return j.dump();
}

EvaluationJobResult job_result_from_json(const std::string& text) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    EvaluationJobResult r;
    RunOutcome& u = r.run;
    u.arrived = j.at("arrived").get<bool>();
    u.success = j.at("success").get<bool>();
    u.depart = j.at("depart").get<double>();
    u.arrival = opt_double(j.at("arrival"));
    if (const auto& p = j.at("promised"); !p.is_null()) u.promised = Interval{p.at(0).get<double>(), p.at(1).get<double>()};
    if (const auto& b = j.at("box"); !b.is_null())
      u.predicted_box = Box2{Vec2(b.at(0).get<double>(), b.at(1).get<double>()), Vec2(b.at(2).get<double>(), b.at(3).get<double>())};
    if (const auto& p = j.at("probe"); !p.is_null()) u.probe_position = Vec2(p.at(0).get<double>(), p.at(1).get<double>());
    u.energy_used_wh = opt_double(j.at("energy_used_wh"));
    u.replans = j.at("replans").get<std::uint64_t>();
    u.outcome = j.at("outcome").get<std::string>();
    r.wall_s = j.at("wall_s").get<double>();
    r.error = j.at("error").get<std::string>();
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("not a run result: ") + e.what());
  }
}

}  // namespace meander::app
