// The list of a plan's outputs and the one function that writes them into a folder.
#include "apps/output_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace meander {

const std::vector<std::unique_ptr<const OutputWriter>>& output_writers() {
  static const std::vector<std::unique_ptr<const OutputWriter>> writers = [] {
    std::vector<std::unique_ptr<const OutputWriter>> w;
    w.push_back(make_route_json_writer());
    w.push_back(make_route_csv_writer());
    w.push_back(make_plot_svg_writer());
    w.push_back(make_geojson_writer());
    w.push_back(make_route_waypoints_geojson_writer());
    w.push_back(make_goto_geojson_writer());
    w.push_back(make_gpx_writer());
    w.push_back(make_kml_writer());
    w.push_back(make_slocum_goto_writer());
    w.push_back(make_moos_points_writer());
    return w;
  }();
  return writers;
}

namespace {

/// The text of errno `err`, for messages.
std::string error_text(int err) { return std::strerror(err); }


}  // namespace

WrittenOutputs write_plan_outputs(const std::filesystem::path& dir, const PlanOutputContext& ctx) {
  const auto& writers = output_writers();
  WrittenOutputs out;
  std::vector<bool> applies(writers.size());
  std::vector<std::string> written(writers.size()), staged(writers.size());
  for (std::size_t k = 0; k < writers.size(); ++k) {
    applies[k] = writers[k]->applies(ctx);
    if (applies[k]) written[k] = (dir / writers[k]->file_name(ctx)).string();
  }
  // Every file goes to a temporary first; only when all of them are on disk does any replace
  // its old version. A full disk or a read-only folder half-way through a plan therefore leaves
  // the previous plan's files as they were, all of them, and no temporary behind.
  const std::string suffix = ".tmp." + std::to_string(static_cast<long>(::getpid()));
  auto discard = [&] {
    for (const auto& t : staged)
      if (!t.empty()) ::unlink(t.c_str());
  };
  for (std::size_t k = writers.size(); k-- > 0;) {
    if (!applies[k]) continue;
    try {
      const std::string content = writers[k]->render(ctx);
      write_temporary_file(written[k] + suffix, written[k], content);
    } catch (...) {
      discard();
      throw;
    }
    staged[k] = written[k] + suffix;
  }
  for (std::size_t k = 0; k < writers.size(); ++k) {
    if (applies[k]) continue;
    const std::filesystem::path path = dir / writers[k]->file_name(ctx);
    std::error_code ec;  // a file that cannot be removed is reported by the next write, if any
    if (std::filesystem::remove(path, ec)) out.removed.push_back(path.string());
  }
  // The renames, route.json (which readers poll) last so it finds its companions in place.
  for (std::size_t k = writers.size(); k-- > 0;) {
    if (!applies[k]) continue;
    if (::rename(staged[k].c_str(), written[k].c_str()) != 0) {
      const int err = errno;
      discard();  // the temporaries not renamed yet (a rename needs no space: this is rare)
      throw std::runtime_error("cannot write " + written[k] + ": " + error_text(err));
    }
    staged[k].clear();
  }
  // Make the renames durable; a failure here leaves complete files, so it is not an error.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  for (std::size_t k = 0; k < writers.size(); ++k)
    if (applies[k]) out.written.push_back(std::move(written[k]));
  return out;
}

}  // namespace meander
