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
                      ctx.publication ? &*ctx.publication : nullptr, ctx.forecast ? &*ctx.forecast : nullptr);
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
    // The goto waypoints as the goto list has them (operator_writers.cpp's sent_route): the
    // route thinned clear of land and zones, the start dropped, the goal itself last.
    std::vector<Vec2> goto_m;
    const SearchResult& r = ctx.result;
    if (ctx.geographic() && r.status == SearchStatus::found && r.path.size() >= 2) {
      try {
        const auto keep = thin_route_clear_of_land(r.path, profile_fields(ctx.problem),
                                                   ctx.outputs.goto_options.max_waypoints + 1,
                                                   ctx.problem.keep_out.get());
        for (std::size_t k = 1; k < keep.size(); ++k) goto_m.push_back(r.path[keep[k]].position);
        if (!goto_m.empty()) goto_m.back() = ctx.goal_m ? *ctx.goal_m : ctx.problem.goal;
      } catch (const std::exception&) {
        goto_m.clear();  // the goto writer reports it; the plot just has no markers
      }
    }
    return plot_svg(ctx.problem, ctx.result, ctx.geographic(), goto_m.empty() ? nullptr : &goto_m);
  }
};

}  // namespace

std::unique_ptr<const OutputWriter> make_route_json_writer() { return std::make_unique<RouteJsonWriter>(); }
std::unique_ptr<const OutputWriter> make_route_csv_writer() { return std::make_unique<RouteCsvWriter>(); }
std::unique_ptr<const OutputWriter> make_plot_svg_writer() { return std::make_unique<PlotSvgWriter>(); }

}  // namespace meander
