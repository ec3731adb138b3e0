// The analytic field sources of planar missions: meandering_jet, uniform, linear
// (registered in field_sources.cpp).
#include "config/field_sources.hpp"

#include <algorithm>
#include <sstream>

namespace meander {

namespace {

/// The planar mission's grid with its land rectangles.
std::shared_ptr<const GridGraph> planar_graph(const MissionConfig& m) {
  auto graph = std::make_shared<GridGraph>(m.domain, m.spacing, m.connectivity);
  if (!m.forbidden.empty())
    graph->mark_land([&](const Vec2& centre) {
      return std::any_of(m.forbidden.begin(), m.forbidden.end(),
                         [&](const Rect& land) { return land.contains(centre); });
    });
  return graph;
}

/// An analytic field's snapshot: the field on its own and the planar grid.
ForecastSnapshot analytic_snapshot(const MissionConfig& m, const FieldConfig& f) {
  const FieldSource* source = find_field_source(f.kind);
  ForecastSnapshot s;
  s.field = source->make_field(f);
  s.graph = planar_graph(m);
  return s;
}

std::ostringstream describer() {
  std::ostringstream os;
  os.precision(6);
  return os;
}

}  // namespace

FieldSource meandering_jet_field_source() {
  FieldSource s{FieldConfig::Kind::meandering_jet, "meandering_jet",
                {"kind", "B0", "epsilon", "omega", "theta", "k", "c"}};
  s.read = [](const yaml::Reader&, const yaml::Section& in, FieldConfig& f) {
    MeanderingJetParams& p = f.jet;
    p.B0 = in.number("B0", p.B0);
    p.epsilon = in.number("epsilon", p.epsilon);
    p.omega = in.number("omega", p.omega);
    p.theta = in.number("theta", p.theta);
    p.k = in.number("k", p.k);
    p.c = in.number("c", p.c);
  };
  s.make_field = [](const FieldConfig& f) -> std::shared_ptr<const CurrentField> {
    return std::make_shared<MeanderingJet>(f.jet);
  };
  s.mission_snapshot = analytic_snapshot;
  s.describe = [](const FieldConfig& f) {
    auto os = describer();
    os << "meandering jet (B0=" << f.jet.B0 << ", epsilon=" << f.jet.epsilon << ", omega=" << f.jet.omega
       << ", theta=" << f.jet.theta << ", k=" << f.jet.k << ", c=" << f.jet.c << ")";
    return os.str();
  };
  return s;
}

FieldSource uniform_field_source() {
  FieldSource s{FieldConfig::Kind::uniform, "uniform", {"kind", "u", "v"}};
  s.read = [](const yaml::Reader&, const yaml::Section& in, FieldConfig& f) {
    f.velocity = Vec2(in.required_number("u", "eastward current, velocity units"),
                      in.required_number("v", "northward current, velocity units"));
  };
  s.make_field = [](const FieldConfig& f) -> std::shared_ptr<const CurrentField> {
    return std::make_shared<UniformField>(f.velocity);
  };
  s.mission_snapshot = analytic_snapshot;
  s.describe = [](const FieldConfig& f) {
    auto os = describer();
    os << "uniform (u=" << f.velocity.x() << ", v=" << f.velocity.y() << ")";
    return os.str();
  };
  return s;
}

FieldSource linear_field_source() {
  FieldSource s{FieldConfig::Kind::linear, "linear",
                {"kind", "u0", "v0", "du_dx", "du_dy", "dv_dx", "dv_dy", "origin"}};
  s.read = [](const yaml::Reader& r, const yaml::Section& in, FieldConfig& f) {
    f.velocity = Vec2(in.number("u0", 0.0), in.number("v0", 0.0));
    f.gradient << in.number("du_dx", 0.0), in.number("du_dy", 0.0), in.number("dv_dx", 0.0),
        in.number("dv_dy", 0.0);
    if (in.has("origin")) {
      const auto o = r.numbers(in.find("origin"), "field.origin", 2, "[x, y]");
      f.origin = Vec2(o[0], o[1]);
    } else {
      f.origin = Vec2(0.0, 0.0);
    }
  };
  s.make_field = [](const FieldConfig& f) -> std::shared_ptr<const CurrentField> {
    return std::make_shared<LinearField>(f.velocity, f.gradient, f.origin, f.bounds);
  };
  s.mission_snapshot = analytic_snapshot;
  s.describe = [](const FieldConfig& f) {
    auto os = describer();
    os << "linear (u0=" << f.velocity.x() << ", v0=" << f.velocity.y() << ")";
    return os.str();
  };
  return s;
}

}  // namespace meander
