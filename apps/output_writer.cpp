// The list of a plan's outputs and the one function that writes them into a folder.
#include "apps/output_writer.hpp"

#include <system_error>

namespace meander {

const std::vector<std::unique_ptr<const OutputWriter>>& output_writers() {
  static const std::vector<std::unique_ptr<const OutputWriter>> writers = [] {
    std::vector<std::unique_ptr<const OutputWriter>> w;
    w.push_back(make_route_json_writer());
    w.push_back(make_route_csv_writer());
    w.push_back(make_plot_svg_writer());
    w.push_back(make_geojson_writer());
    w.push_back(make_slocum_goto_writer());
    w.push_back(make_moos_points_writer());
    return w;
  }();
  return writers;
}

WrittenOutputs write_plan_outputs(const std::filesystem::path& dir, const PlanOutputContext& ctx) {
  const auto& writers = output_writers();
  WrittenOutputs out;
  std::vector<bool> applies(writers.size());
  for (std::size_t k = 0; k < writers.size(); ++k) {
    applies[k] = writers[k]->applies(ctx);
    if (applies[k]) continue;
    const std::filesystem::path path = dir / writers[k]->file_name(ctx);
    std::error_code ec;  // a file that cannot be removed is reported by the next write, if any
    if (std::filesystem::remove(path, ec)) out.removed.push_back(path.string());
  }
  std::vector<std::string> written(writers.size());
  for (std::size_t k = writers.size(); k-- > 0;) {
    if (!applies[k]) continue;
    written[k] = (dir / writers[k]->file_name(ctx)).string();
    write_file_atomic(written[k], writers[k]->render(ctx));
  }
  for (std::size_t k = 0; k < writers.size(); ++k)
    if (applies[k]) out.written.push_back(std::move(written[k]));
  return out;
}

}  // namespace meander
