// route.json, route.csv and plot.svg as OutputWriters (the text itself: report.cpp).
#include "apps/output_writer.hpp"

namespace meander {

namespace {

class RouteJsonWriter final : public OutputWriter {
 public:
  std::string file_name(const PlanOutputContext&) const override { return "route.json"; }
  bool applies(const PlanOutputContext&) const override { return true; }
  std::string render(const PlanOutputContext& ctx) const override {
    return route_json(ctx.problem, ctx.result, ctx.wall_time_s, ctx.geographic(),
                      ctx.publication ? &*ctx.publication : nullptr);
  }
};

class RouteCsvWriter final : public OutputWriter {
 public:
  std::string file_name(const PlanOutputContext&) const override { return "route.csv"; }
  bool applies(const PlanOutputContext&) const override { return true; }
  std::string render(const PlanOutputContext& ctx) const override { return route_csv(ctx.problem, ctx.result, ctx.geo); }
};

class PlotSvgWriter final : public OutputWriter {
 public:
  std::string file_name(const PlanOutputContext&) const override { return "plot.svg"; }
  bool applies(const PlanOutputContext& ctx) const override { return ctx.field_is_plans; }
  std::string render(const PlanOutputContext& ctx) const override {
    return plot_svg(ctx.problem, ctx.result, ctx.geographic());
  }
};

}  // namespace

std::unique_ptr<const OutputWriter> make_route_json_writer() { return std::make_unique<RouteJsonWriter>(); }
std::unique_ptr<const OutputWriter> make_route_csv_writer() { return std::make_unique<RouteCsvWriter>(); }
std::unique_ptr<const OutputWriter> make_plot_svg_writer() { return std::make_unique<PlotSvgWriter>(); }

}  // namespace meander
