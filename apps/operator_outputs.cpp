#include "apps/operator_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>
#include <stdexcept>

namespace meander {

std::string slocum_coordinate(double deg) {
  if (!std::isfinite(deg)) throw std::invalid_argument("slocum coordinate: not finite");
  const double total_min = std::round(std::abs(deg) * 60.0 * 1e4) / 1e4;
  const double whole = std::floor(total_min / 60.0 + 1e-12);
  double minutes = total_min - whole * 60.0;
  if (minutes < 0.0) minutes = 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%.4f", deg < 0.0 && total_min > 0.0 ? "-" : "",
                whole * 100.0 + minutes);
  return buf;
}

std::string slocum_goto(const std::vector<GeoWaypoint>& waypoints, const GotoOptions& o,
                        const std::string& comment) {
  if (waypoints.empty()) throw std::invalid_argument("goto file: no waypoints");
  if (waypoints.size() > o.max_waypoints)
    throw std::invalid_argument("goto file: " + std::to_string(waypoints.size()) +
                                " waypoints exceed the cap of " + std::to_string(o.max_waypoints));
  std::ostringstream s;
  s << "behavior_name=goto_list\n";
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) s << "# " << line << "\n";
  char buf[512];
  s << "<start:b_arg>\n";
  std::snprintf(buf, sizeof buf,
                "    b_arg: num_legs_to_run(nodim) %d    # -2 traverse once, -1 loop\n"
                "    b_arg: start_when(enum) %d          # 0 BAW_IMMEDIATELY\n"
                "    b_arg: list_stop_when(enum) %d      # 7 BAW_WHEN_WPT_DIST\n"
                "    b_arg: list_when_wpt_dist(m) %.0f\n"
                "    b_arg: initial_wpt(enum) %d         # 0..N-1, -1 after last achieved, -2 closest\n"
                "    b_arg: num_waypoints(nodim) %zu\n",
                o.num_legs_to_run, o.start_when, o.list_stop_when, o.list_when_wpt_dist_m,
                o.initial_wpt, waypoints.size());
  s << buf << "<end:b_arg>\n<start:waypoints>\n";
  for (const auto& w : waypoints)
    s << slocum_coordinate(w.lon_deg) << " " << slocum_coordinate(w.lat_deg) << "\n";
  s << "<end:waypoints>\n";
  return s.str();
}

std::vector<std::size_t> thin_route(const std::vector<Vec2>& xy, std::size_t max_points,
                                    double tolerance_m, const ShortcutClear& clear) {
  const std::size_t n = xy.size();
  auto is_clear = [&](std::size_t a, std::size_t b) { return b == a + 1 || !clear || clear(a, b); };
  if (n <= 2 || max_points >= n) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  if (max_points < 2) throw std::invalid_argument("thin_route: max_points must be >= 2");
  std::vector<bool> keep(n, false);
  keep.front() = keep.back() = true;
  std::size_t kept = 2;
  auto dist_to_segment = [&](std::size_t i, std::size_t a, std::size_t b) {
    const Vec2 ab = xy[b] - xy[a];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((xy[i] - xy[a]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (xy[i] - (xy[a] + t * ab)).norm();
  };
  // Clearance of each kept shortcut, by its start index (tested once per shortcut).
  std::vector<signed char> shortcut_clear(n, -1);
  for (;;) {
    // The point farthest from the segment of kept points that brackets it, over every kept
    // shortcut and over the ones that are not clear.
    double best = -1.0, best_blocked = -1.0;
    std::size_t best_i = 0, best_blocked_i = 0;
    std::size_t a = 0;
    for (std::size_t b = 1; b < n; ++b) {
      if (!keep[b]) continue;
      if (b > a + 1) {
        if (shortcut_clear[a] < 0) shortcut_clear[a] = is_clear(a, b) ? 1 : 0;
        for (std::size_t i = a + 1; i < b; ++i) {
          const double d = dist_to_segment(i, a, b);
          if (d > best) {
            best = d;
            best_i = i;
          }
          if (shortcut_clear[a] == 0 && d > best_blocked) {
            best_blocked = d;
            best_blocked_i = i;
          }
        }
      }
      a = b;
    }
    std::size_t add = 0;
    if (best_blocked >= 0.0) {
      add = best_blocked_i;
    } else if (kept < max_points && best > tolerance_m) {
      add = best_i;
    } else {
      break;
    }
    // The shortcut around `add` is split: both halves are new shortcuts.
    std::size_t before = add;
    while (!keep[--before]) {
    }
    shortcut_clear[before] = -1;
    shortcut_clear[add] = -1;
    keep[add] = true;
    ++kept;
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(i);
  if (out.size() <= max_points) return out;

  // The greedy splits need more than the cap: the fewest points with every shortcut clear
  // (breadth-first, each level reaching as far as it can), then the cap holds or cannot.
  std::vector<std::size_t> parent(n, n);
  std::vector<std::size_t> level{0};
  parent[0] = 0;
  while (parent[n - 1] == n && !level.empty()) {
    std::vector<std::size_t> next;
    for (const std::size_t i : level) {
      for (std::size_t j = n - 1; j > i; --j) {
        if (parent[j] != n || !is_clear(i, j)) continue;
        parent[j] = i;
        next.push_back(j);
      }
    }
    level = std::move(next);
  }
  std::vector<std::size_t> fewest;
  for (std::size_t v = n - 1;; v = parent[v]) {
    fewest.push_back(v);
    if (v == 0) break;
  }
  std::reverse(fewest.begin(), fewest.end());
  if (fewest.size() > max_points) {
    throw std::runtime_error("thinning to " + std::to_string(max_points) +
                             " points: no shortcut set that keeps clear of land and keep-out zones has fewer than " +
                             std::to_string(fewest.size()) + " points");
  }
  return fewest;
}

std::vector<std::size_t> thin_route_clear_of_land(const std::vector<Waypoint>& path,
                                                  const std::vector<const CurrentField*>& fields,
                                                  std::size_t max_points,
                                                  const KeepOutSet* keep_out) {
  std::vector<Vec2> xy;
  for (const auto& w : path) xy.push_back(w.position);
  auto clear = [&](std::size_t i, std::size_t j) {
    if (keep_out != nullptr &&
        !keep_out->segment_open(xy[i], xy[j], path[i].arrival.lo, path[j].arrival.hi))
      return false;
    for (std::size_t k = i + 1; k <= j; ++k) {
      const int p = path[k].profile;
      if (p >= 0 && static_cast<std::size_t>(p) < fields.size()) {
        if (!fields[p]->segment_clear(xy[i], xy[j])) return false;
      } else {
        for (const auto* f : fields)
          if (!f->segment_clear(xy[i], xy[j])) return false;
      }
    }
    return true;
  };
  return thin_route(xy, max_points, 0.0, clear);
}

std::string moos_points(const std::vector<Vec2>& xy) {
  std::ostringstream s;
  s << "points=";
  char buf[64];
  for (std::size_t i = 0; i < xy.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.1f,%.1f", i ? ":" : "", xy[i].x(), xy[i].y());
    s << buf;
  }
  return s.str();
}

}  // namespace meander
