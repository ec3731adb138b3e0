#include "paper_problem.hpp"

#include <memory>

namespace meander {

const std::array<PaperStart, 5>& paper_starts() noexcept {
  static const std::array<PaperStart, 5> starts = {{{"SP1", {1.0, -3.0}},
                                                    {"SP2", {1.0, 1.0}},
                                                    {"SP3", {4.0, -2.0}},
                                                    {"SP4", {5.5, 3.0}},
                                                    {"SP5", {8.0, -1.0}}}};
  return starts;
}

Vec2 paper_goal() noexcept { return {9.0, 3.0}; }

PlanningProblem paper_problem(const PaperProblemOptions& o) {
  PlanningProblem p;
  p.field = std::make_shared<const MeanderingJet>(o.jet);
  p.graph = std::make_shared<const GridGraph>(Rect{0, 10, -4, 4}, o.spacing, o.connectivity);
  p.vehicle_speed = 0.5;
  ErrorBounds b;
  b.current_u = b.current_v = b.speed = o.variance;
  p.uncertainty = UncertaintyModel(b, {});
  p.search.algorithm = o.algorithm;
  p.start = o.start;
  p.goal = paper_goal();
  p.depart_time = 0.0;
  return p;
}

PlanningProblem paper_problem(Algorithm algorithm, const Vec2& start, double variance,
                              double spacing, int connectivity) {
  PaperProblemOptions o;
  o.algorithm = algorithm;
  o.start = start;
  o.variance = variance;
  o.spacing = spacing;
  o.connectivity = connectivity;
  return paper_problem(o);
}

}  // namespace meander
