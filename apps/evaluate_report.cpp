// The outputs of `meander evaluate` (evaluate_report.hpp).
#include "apps/evaluate_report.hpp"

#include "apps/report.hpp"
#include "apps/svg_canvas.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace meander::app {

namespace {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

std::string num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
std::string pct(double v) { return std::isfinite(v) ? num(100.0 * v, 1) + " %" : "-"; }
std::string opt(const std::optional<double>& v, int digits = 4) { return v ? num(*v, digits) : ""; }
std::string opt(const std::optional<bool>& v) { return v ? (*v ? "1" : "0") : ""; }
json jopt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
json jopt(const std::optional<bool>& v) { return v ? json(*v) : json(nullptr); }
json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

const char* const kColours[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#444444"};
const char* colour(Strategy s) { return kColours[static_cast<int>(s) % 6]; }
bool robust(Strategy s) { return s == Strategy::robust_replan || s == Strategy::robust_static; }

json aggregate_json(const Aggregate& a) {
  json j;
  j["runs"] = a.runs;
  j["successes"] = a.successes;
  j["success_rate"] = jnum(a.success_rate);
  j["arrival_ratio_median"] = jnum(a.arrival_ratio_median);
  j["arrival_ratio_mean"] = jnum(a.arrival_ratio_mean);
  j["arrival_ratio_p90"] = jnum(a.arrival_ratio_p90);
  j["interval_judged"] = a.interval_judged;
  j["interval_covered"] = a.interval_covered;
  j["interval_coverage"] = jnum(a.interval_coverage);
  j["interval_width_median"] = jnum(a.interval_width_median);
  j["position_judged"] = a.position_judged;
  j["position_covered"] = a.position_covered;
  j["position_coverage"] = jnum(a.position_coverage);
  j["energy_used_mean_wh"] = jnum(a.energy_used_mean_wh);
  j["replans_mean"] = jnum(a.replans_mean);
  return j;
}

void put(const std::string& dir, const std::string& name, const std::string& text) {
  write_file_atomic((fs::path(dir) / name).string(), text);
}

}  // namespace

Aggregate aggregate_of(const EvaluationData& d, Strategy s, std::size_t level) {
  std::vector<RunOutcome> runs;
  std::vector<RunMeasures> measures;
  for (const EvaluationRun& r : d.runs)
    if (r.strategy == s && r.level == level && r.error.empty()) {
      runs.push_back(r.outcome);
      measures.push_back(r.measures);
    }
  return aggregate(runs, measures);
}

std::string evaluation_table(const EvaluationData& d) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "  %-12s %-15s %5s %8s %9s %9s %9s %9s %7s\n", "error", "strategy", "runs",
                "success", "ratio med", "ratio p90", "interval", "position", "width");
  o << line;
  for (std::size_t l = 0; l < d.levels.size(); ++l)
    for (Strategy s : d.strategies) {
      const Aggregate a = aggregate_of(d, s, l);
      std::snprintf(line, sizeof line, "  %-12s %-15s %5zu %8s %9s %9s %9s %9s %7s\n", d.levels[l].c_str(), to_string(s),
                    a.runs, pct(a.success_rate).c_str(),
                    std::isfinite(a.arrival_ratio_median) ? num(a.arrival_ratio_median, 3).c_str() : "-",
                    std::isfinite(a.arrival_ratio_p90) ? num(a.arrival_ratio_p90, 3).c_str() : "-",
                    pct(a.interval_coverage).c_str(), pct(a.position_coverage).c_str(),
                    pct(a.interval_width_median).c_str());
      o << line;
    }
  return o.str();
}

std::string plot_rate_svg(const EvaluationData& d, const std::string& what) {
  constexpr double W = 760, H = 440, x0 = 70, x1 = 560, y0 = 60, y1 = 370;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << " " << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const std::string title = what == "success" ? "Success rate against forecast error"
                            : what == "interval" ? "Arrival inside the first plan's interval"
                                                 : "Position inside the predicted box";
  o << "<text x=\"" << x0 << "\" y=\"28\" font-size=\"16\" font-weight=\"bold\">" << svg::xml_escape(title) << "</text>\n";
  o << "<text x=\"" << x0 << "\" y=\"46\" fill=\"#555\">" << svg::xml_escape(d.study) << "</text>\n";
  const std::size_t n = d.levels.size();
  auto X = [&](std::size_t i) { return n <= 1 ? 0.5 * (x0 + x1) : x0 + (x1 - x0) * static_cast<double>(i) / static_cast<double>(n - 1); };
  auto Y = [&](double v) { return y1 - (y1 - y0) * v; };
  for (int k = 0; k <= 5; ++k) {
    const double v = 0.2 * k;
    o << "<line x1=\"" << x0 << "\" x2=\"" << x1 << "\" y1=\"" << svg::px(Y(v)) << "\" y2=\"" << svg::px(Y(v))
      << "\" stroke=\"#ddd\"/>\n";
    o << "<text x=\"" << x0 - 8 << "\" y=\"" << svg::px(Y(v) + 4) << "\" text-anchor=\"end\">" << k * 20 << " %</text>\n";
  }
  for (std::size_t i = 0; i < n; ++i)
    o << "<text x=\"" << svg::px(X(i)) << "\" y=\"" << y1 + 20 << "\" text-anchor=\"middle\">"
      << svg::xml_escape(d.levels[i]) << "</text>\n";
  o << "<text x=\"" << 0.5 * (x0 + x1) << "\" y=\"" << y1 + 42 << "\" text-anchor=\"middle\">forecast error (RMS per component)</text>\n";
  o << "<line x1=\"" << x0 << "\" x2=\"" << x0 << "\" y1=\"" << y0 << "\" y2=\"" << y1 << "\" stroke=\"#333\"/>\n";
  o << "<line x1=\"" << x0 << "\" x2=\"" << x1 << "\" y1=\"" << y1 << "\" y2=\"" << y1 << "\" stroke=\"#333\"/>\n";
  double ly = y0 + 10;
  for (Strategy s : d.strategies) {
    if (what != "success" && s == Strategy::straight) continue;  // no promise to judge
    std::string pts;
    std::ostringstream dots;
    for (std::size_t i = 0; i < n; ++i) {
      const Aggregate a = aggregate_of(d, s, i);
      const double v = what == "success" ? a.success_rate : what == "interval" ? a.interval_coverage : a.position_coverage;
      if (!std::isfinite(v)) continue;
      pts += svg::px(X(i)) + "," + svg::px(Y(v)) + " ";
      dots << "<circle cx=\"" << svg::px(X(i)) << "\" cy=\"" << svg::px(Y(v)) << "\" r=\"3.5\" fill=\"" << colour(s) << "\"/>\n";
    }
    if (!pts.empty())
      o << "<polyline points=\"" << pts << "\" fill=\"none\" stroke=\"" << colour(s) << "\" stroke-width=\"2\"/>\n"
        << dots.str();
    o << "<line x1=\"580\" x2=\"604\" y1=\"" << ly << "\" y2=\"" << ly << "\" stroke=\"" << colour(s)
      << "\" stroke-width=\"3\"/><text x=\"610\" y=\"" << ly + 4 << "\">" << to_string(s) << "</text>\n";
    ly += 20;
  }
  o << "</svg>\n";
  return o.str();
}

std::string plot_ratio_svg(const EvaluationData& d) {
  constexpr double W = 760, H = 440, x0 = 70, x1 = 560, y0 = 60, y1 = 370;
  // The range of the ratios (5th to 95th percentile of all, at least [1, 1.1]).
  std::vector<double> all;
  for (const EvaluationRun& r : d.runs)
    if (r.measures.arrival_ratio) all.push_back(*r.measures.arrival_ratio);
  double lo = 1.0, hi = 1.1;
  if (!all.empty()) {
    lo = std::min(lo, quantile(all, 0.0));
    hi = std::max(hi, quantile(all, 1.0));
  }
  hi = lo + (hi - lo) * 1.05;
  const svg::Ticks ticks = svg::nice_ticks(lo, hi, 6);
  auto Y = [&](double v) { return y1 - (y1 - y0) * (v - lo) / (hi - lo); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << " " << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << x0 << "\" y=\"28\" font-size=\"16\" font-weight=\"bold\">Arrival / hindsight optimum (runs that arrived)</text>\n";
  o << "<text x=\"" << x0 << "\" y=\"46\" fill=\"#555\">" << svg::xml_escape(d.study)
    << ": box 25-75 %, whiskers min-max, line median</text>\n";
  for (double v : ticks.values) {
    if (v < lo || v > hi) continue;
    o << "<line x1=\"" << x0 << "\" x2=\"" << x1 << "\" y1=\"" << svg::px(Y(v)) << "\" y2=\"" << svg::px(Y(v))
      << "\" stroke=\"#ddd\"/><text x=\"" << x0 - 8 << "\" y=\"" << svg::px(Y(v) + 4) << "\" text-anchor=\"end\">"
      << svg::tick_label(v, ticks) << "</text>\n";
  }
  const std::size_t n = d.levels.size();
  const double group = (x1 - x0) / static_cast<double>(std::max<std::size_t>(1, n));
  std::vector<Strategy> shown;
  for (Strategy s : d.strategies)
    if (s != Strategy::hindsight) shown.push_back(s);
  const double bw = group / static_cast<double>(shown.size() + 1);
  for (std::size_t l = 0; l < n; ++l) {
    o << "<text x=\"" << svg::px(x0 + group * (static_cast<double>(l) + 0.5)) << "\" y=\"" << y1 + 20
      << "\" text-anchor=\"middle\">" << svg::xml_escape(d.levels[l]) << "</text>\n";
    for (std::size_t k = 0; k < shown.size(); ++k) {
      std::vector<double> v;
      for (const EvaluationRun& r : d.runs)
        if (r.level == l && r.strategy == shown[k] && r.measures.arrival_ratio) v.push_back(*r.measures.arrival_ratio);
      if (v.empty()) continue;
      const double cx = x0 + group * static_cast<double>(l) + bw * (static_cast<double>(k) + 1.0);
      const double q0 = quantile(v, 0.0), q1 = quantile(v, 0.25), q2 = quantile(v, 0.5), q3 = quantile(v, 0.75),
                   q4 = quantile(v, 1.0);
      const char* c = colour(shown[k]);
      o << "<line x1=\"" << svg::px(cx) << "\" x2=\"" << svg::px(cx) << "\" y1=\"" << svg::px(Y(q0)) << "\" y2=\""
        << svg::px(Y(q4)) << "\" stroke=\"" << c << "\"/>\n";
      o << "<rect x=\"" << svg::px(cx - 0.35 * bw) << "\" y=\"" << svg::px(Y(q3)) << "\" width=\"" << svg::px(0.7 * bw)
        << "\" height=\"" << svg::px(std::max(1.0, Y(q1) - Y(q3))) << "\" fill=\"" << c << "\" fill-opacity=\"0.35\" stroke=\"" << c << "\"/>\n";
      o << "<line x1=\"" << svg::px(cx - 0.35 * bw) << "\" x2=\"" << svg::px(cx + 0.35 * bw) << "\" y1=\"" << svg::px(Y(q2))
        << "\" y2=\"" << svg::px(Y(q2)) << "\" stroke=\"" << c << "\" stroke-width=\"2\"/>\n";
    }
  }
  o << "<line x1=\"" << x0 << "\" x2=\"" << x0 << "\" y1=\"" << y0 << "\" y2=\"" << y1 << "\" stroke=\"#333\"/>\n";
  o << "<line x1=\"" << x0 << "\" x2=\"" << x1 << "\" y1=\"" << y1 << "\" y2=\"" << y1 << "\" stroke=\"#333\"/>\n";
  double ly = y0 + 10;
  for (Strategy s : shown) {
    o << "<rect x=\"580\" y=\"" << ly - 6 << "\" width=\"22\" height=\"12\" fill=\"" << colour(s)
      << "\" fill-opacity=\"0.5\"/><text x=\"610\" y=\"" << ly + 4 << "\">" << to_string(s) << "</text>\n";
    ly += 20;
  }
  o << "</svg>\n";
  return o.str();
}

void write_evaluation(const EvaluationData& d, const std::string& dir) {
  const double tu = d.time_unit_s;
  // results.json
  json j;
  j["study"] = d.study;
  j["source"] = fs::path(d.source).filename().string();
  j["time_unit"] = d.geographic ? "h" : "time units";
  j["levels"] = d.levels;
  if (!d.uncertainty.empty()) j["uncertainty"] = d.uncertainty;
  j["interval_coverage_target"] = jopt(d.coverage_target);
  json ms = json::array();
  for (std::size_t i = 0; i < d.missions.size(); ++i) {
    json x;
    x["name"] = d.missions[i];
    x["route"] = i < d.mission_notes.size() ? d.mission_notes[i] : "";
    ms.push_back(x);
  }
  j["missions"] = ms;
  json st = json::array();
  for (Strategy s : d.strategies) st.push_back(to_string(s));
  j["strategies"] = st;
  json agg = json::array();
  for (std::size_t l = 0; l < d.levels.size(); ++l)
    for (Strategy s : d.strategies) {
      json a = aggregate_json(aggregate_of(d, s, l));
      json row;
      row["level"] = d.levels[l];
      row["strategy"] = to_string(s);
      row.update(a);
      agg.push_back(row);
    }
  j["aggregates"] = agg;
  json runs = json::array();
  for (const EvaluationRun& r : d.runs) {
    json x;
    x["mission"] = d.missions[r.mission];
    x["level"] = d.levels[r.level];
    x["truth"] = r.realisation;
    x["strategy"] = to_string(r.strategy);
    x["outcome"] = r.error.empty() ? r.outcome.outcome : "error";
    x["success"] = r.outcome.success;
    x["travel"] = r.outcome.arrival ? json((*r.outcome.arrival - r.outcome.depart) / tu) : json(nullptr);
    x["optimum_travel"] = r.optimum ? json((*r.optimum - r.outcome.depart) / tu) : json(nullptr);
    x["arrival_ratio"] = jopt(r.measures.arrival_ratio);
    if (r.outcome.promised) {
      x["promised_travel"] = {(r.outcome.promised->lo - r.outcome.depart) / tu, (r.outcome.promised->hi - r.outcome.depart) / tu};
    } else {
      x["promised_travel"] = nullptr;
    }
    x["interval_covered"] = jopt(r.measures.interval_covered);
    x["interval_width_fraction"] = jopt(r.measures.interval_width_fraction);
    x["position_covered"] = jopt(r.measures.position_covered);
    x["energy_used_wh"] = jopt(r.outcome.energy_used_wh);
    x["replans"] = r.outcome.replans;
    if (!r.error.empty()) x["error"] = r.error;
    runs.push_back(x);
  }
  j["runs"] = runs;
  put(dir, "results.json", j.dump(2) + "\n");

  // runs.csv
  std::ostringstream c;
  c << "mission,level,truth,strategy,outcome,success,travel,optimum_travel,arrival_ratio,promised_lo,promised_hi,"
       "interval_covered,interval_width_fraction,position_covered,energy_used_wh,replans\n";
  for (const EvaluationRun& r : d.runs) {
    const RunOutcome& u = r.outcome;
    c << d.missions[r.mission] << "," << d.levels[r.level] << "," << r.realisation << "," << to_string(r.strategy) << ","
      << (r.error.empty() ? u.outcome : "error") << "," << (u.success ? 1 : 0) << ","
      << (u.arrival ? num((*u.arrival - u.depart) / tu, 6) : "") << ","
      << (r.optimum ? num((*r.optimum - u.depart) / tu, 6) : "") << "," << opt(r.measures.arrival_ratio, 6) << ","
      << (u.promised ? num((u.promised->lo - u.depart) / tu, 6) : "") << ","
      << (u.promised ? num((u.promised->hi - u.depart) / tu, 6) : "") << "," << opt(r.measures.interval_covered) << ","
      << opt(r.measures.interval_width_fraction, 6) << "," << opt(r.measures.position_covered) << ","
      << opt(u.energy_used_wh, 3) << "," << u.replans << "\n";
  }
  put(dir, "runs.csv", c.str());

  // summary.csv
  std::ostringstream sc;
  sc << "level,strategy,runs,success_rate,arrival_ratio_median,arrival_ratio_mean,arrival_ratio_p90,interval_coverage,"
        "interval_width_median,position_coverage,energy_used_mean_wh,replans_mean,interval_coverage_target\n";
  for (std::size_t l = 0; l < d.levels.size(); ++l)
    for (Strategy s : d.strategies) {
      const Aggregate a = aggregate_of(d, s, l);
      sc << d.levels[l] << "," << to_string(s) << "," << a.runs << "," << num(a.success_rate) << ","
         << num(a.arrival_ratio_median) << "," << num(a.arrival_ratio_mean) << "," << num(a.arrival_ratio_p90) << ","
         << num(a.interval_coverage) << "," << num(a.interval_width_median) << "," << num(a.position_coverage) << ","
         << num(a.energy_used_mean_wh, 2) << "," << num(a.replans_mean, 2) << ","
         << (robust(s) ? opt(d.coverage_target) : std::string()) << "\n";
    }
  put(dir, "summary.csv", sc.str());

  // plots
  put(dir, "success.svg", plot_rate_svg(d, "success"));
  put(dir, "interval_coverage.svg", plot_rate_svg(d, "interval"));
  put(dir, "position_coverage.svg", plot_rate_svg(d, "position"));
  put(dir, "arrival_ratio.svg", plot_ratio_svg(d));

  // report.md
  std::ostringstream m;
  m << "# " << d.study << "\n\n";
  m << "Study `" << fs::path(d.source).filename().string() << "`: " << d.missions.size() << " missions, "
    << d.levels.size() << " error levels, " << d.strategies.size() << " strategies, " << d.runs.size()
    << " runs. How to read it: docs/evaluation.md.\n\n";
  m << "Missions:\n\n";
  for (std::size_t i = 0; i < d.missions.size(); ++i)
    m << "- " << d.missions[i] << ": " << (i < d.mission_notes.size() ? d.mission_notes[i] : "") << "\n";
  m << "\n";
  if (!d.uncertainty.empty()) m << "Uncertainty as planned: " << d.uncertainty << ".\n\n";
  if (d.coverage_target) {
    // The promise judged against its target: every robust strategy's first intervals, per level.
    m << "Interval coverage against the target of " << pct(*d.coverage_target)
      << " (the bounds were calibrated for it; the truths are held out: none was calibrated on):\n\n";
    m << "| error | strategy | target | achieved | arrivals inside / judged | interval width / trip (median) | "
         "width <= 10 % |\n|---|---|---:|---:|---:|---:|---|\n";
    for (std::size_t l = 0; l < d.levels.size(); ++l)
      for (Strategy s : d.strategies) {
        if (!robust(s)) continue;
        const Aggregate a = aggregate_of(d, s, l);
        const bool met = a.interval_judged > 0 && a.interval_coverage >= *d.coverage_target;
        m << "| " << d.levels[l] << " | " << to_string(s) << " | " << pct(*d.coverage_target) << " | "
          << pct(a.interval_coverage) << (a.interval_judged == 0 ? "" : met ? " (met)" : " (not met)") << " | "
          << a.interval_covered << "/" << a.interval_judged << " | " << pct(a.interval_width_median) << " | "
          << (std::isfinite(a.interval_width_median) ? (a.interval_width_median <= 0.1 ? "yes" : "no") : "-") << " |\n";
      }
    m << "\n";
  }
  m << "| error | strategy | runs | success | arrival / optimum (median) | (90th pct) | arrival in interval | "
       "position in box | interval width / trip (median) | replans |\n";
  m << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t l = 0; l < d.levels.size(); ++l)
    for (Strategy s : d.strategies) {
      const Aggregate a = aggregate_of(d, s, l);
      auto cov = [](std::size_t k, std::size_t n, double r) {
        return n == 0 ? std::string("-") : pct(r) + " (" + std::to_string(k) + "/" + std::to_string(n) + ")";
      };
      m << "| " << d.levels[l] << " | " << to_string(s) << " | " << a.runs << " | "
        << cov(a.successes, a.runs, a.success_rate) << " | "
        << (std::isfinite(a.arrival_ratio_median) ? num(a.arrival_ratio_median, 3) : "-") << " | "
        << (std::isfinite(a.arrival_ratio_p90) ? num(a.arrival_ratio_p90, 3) : "-") << " | "
        << cov(a.interval_covered, a.interval_judged, a.interval_coverage) << " | "
        << cov(a.position_covered, a.position_judged, a.position_coverage) << " | " << pct(a.interval_width_median)
        << " | " << (std::isfinite(a.replans_mean) ? num(a.replans_mean, 1) : "-") << " |\n";
    }
  m << "\n![success](success.svg)\n\n![interval coverage](interval_coverage.svg)\n\n"
       "![position coverage](position_coverage.svg)\n\n![arrival ratio](arrival_ratio.svg)\n";
  put(dir, "report.md", m.str());

  // timing.csv: wall clock (not reproducible)
  std::ostringstream t;
  t << "# wall clock: " << num(d.wall_s, 3) << " s on " << d.workers << " workers\n";
  t << "mission,level,truth,strategy,wall_s,node\n";
  for (const EvaluationRun& r : d.runs)
    t << d.missions[r.mission] << "," << d.levels[r.level] << "," << r.realisation << "," << to_string(r.strategy) << ","
      << num(r.wall_s, 4) << "," << (r.node.empty() ? "local" : r.node) << "\n";
  put(dir, "timing.csv", t.str());
}

}  // namespace meander::app
