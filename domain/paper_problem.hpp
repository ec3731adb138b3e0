#pragma once
/// The benchmark problem of Eichhorn & Kremer (issue 2) as one pure fixture, shared by
/// `meander bench`, the domain and actor tests: the meandering jet (dimensionless units) on
/// [0, 10] x [-4, 4], vehicle speed 0.5, goal (9, 3), departure 0, start points SP1..SP5,
/// the same relative error bound on u, v and V.

#include "fields.hpp"
#include "search.hpp"

#include <array>

namespace meander {

/// A named start point of the paper's benchmark (dimensionless planning frame).
struct PaperStart {
  const char* name;  ///< "SP1" .. "SP5"
  Vec2 position;
};

/// SP1 (1, -3), SP2 (1, 1), SP3 (4, -2), SP4 (5.5, 3), SP5 (8, -1), in that order.
const std::array<PaperStart, 5>& paper_starts() noexcept;

/// The goal (9, 3).
Vec2 paper_goal() noexcept;

/// What can vary about the benchmark problem; the defaults are the paper's.
struct PaperProblemOptions {
  Algorithm algorithm = Algorithm::rzastar_tve;
  Vec2 start{1.0, -3.0};      ///< SP1
  /// Relative error bound on u, v and V (0.05 is the paper's 5 %); >= 0.
  double variance = 0.0;
  double spacing = 0.1;       ///< grid spacing (dimensionless length); the paper's 101 x 81 grid
  int connectivity = 16;      ///< 8, 16 or 32 neighbours
  MeanderingJetParams jet{};  ///< the jet's parameters (defaults are the paper's)
};

/// A fresh problem (its own field and graph, shared with nobody). Throws std::invalid_argument
/// for options the field, graph or uncertainty model reject.
PlanningProblem paper_problem(const PaperProblemOptions& options);

/// The benchmark problem for `algorithm` from `start` with relative bound `variance`.
PlanningProblem paper_problem(Algorithm algorithm, const Vec2& start, double variance,
                              double spacing = 0.1, int connectivity = 16);

}  // namespace meander
