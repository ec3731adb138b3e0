#include "zermelo.hpp"

#include "search.hpp"  // zermelo_heading_rate

#include <algorithm>
#include <cmath>

namespace meander {

namespace {

struct Rate {
  bool ok = false;
  double dx = 0.0, dy = 0.0, dth = 0.0;
};

Rate rate(const CurrentField& f, double speed, double x, double y, double t, double th,
          std::uint64_t& cmc) {
  Vec2 c;
  FlowGradient g;
  unsigned long long evals = 0;
  const FieldStatus s = f.velocity_gradient(x, y, t, c, g, evals);
  cmc += evals;
  Rate r;
  if (s != FieldStatus::ok) return r;
  r.ok = true;
  r.dx = speed * std::cos(th) + c.x();
  r.dy = speed * std::sin(th) + c.y();
  r.dth = zermelo_heading_rate(th, g);
  return r;
}

}  // namespace

ZermeloShot zermelo_shot(const CurrentField& field, double speed, const Vec2& start,
                         double depart, double heading_rad, const Vec2& goal, double dt,
                         double t_max, std::uint64_t& cmc) {
  ZermeloShot shot;
  ZermeloSample s{depart, start, heading_rad};
  shot.track.push_back(s);
  double best = (start - goal).norm();
  shot.closest_distance = best;
  shot.closest_time = depart;
  shot.closest_point = start;
  bool receding = false;  // the distance has grown for a while past the best so far
  while (s.t < t_max) {
    const double x = s.p.x(), y = s.p.y(), th = s.heading_rad, t = s.t;
    const Rate k1 = rate(field, speed, x, y, t, th, cmc);
    if (!k1.ok) return shot;
    const Rate k2 = rate(field, speed, x + 0.5 * dt * k1.dx, y + 0.5 * dt * k1.dy, t + 0.5 * dt,
                         th + 0.5 * dt * k1.dth, cmc);
    if (!k2.ok) return shot;
    const Rate k3 = rate(field, speed, x + 0.5 * dt * k2.dx, y + 0.5 * dt * k2.dy, t + 0.5 * dt,
                         th + 0.5 * dt * k2.dth, cmc);
    if (!k3.ok) return shot;
    const Rate k4 = rate(field, speed, x + dt * k3.dx, y + dt * k3.dy, t + dt, th + dt * k3.dth,
                         cmc);
    if (!k4.ok) return shot;
    ZermeloSample n;
    n.t = t + dt;
    n.p = {x + dt / 6.0 * (k1.dx + 2.0 * k2.dx + 2.0 * k3.dx + k4.dx),
           y + dt / 6.0 * (k1.dy + 2.0 * k2.dy + 2.0 * k3.dy + k4.dy)};
    n.heading_rad = th + dt / 6.0 * (k1.dth + 2.0 * k2.dth + 2.0 * k3.dth + k4.dth);
    // Closest approach within this step (the step taken as straight).
    const Vec2 seg = n.p - s.p;
    const double len2 = seg.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((goal - s.p).dot(seg) / len2, 0.0, 1.0) : 0.0;
    const Vec2 q = s.p + u * seg;
    const double d = (goal - q).norm();
    if (d < best) {
      best = d;
      shot.closest_distance = d;
      shot.closest_time = s.t + u * dt;
      shot.closest_point = q;
      shot.closest_step = shot.track.size() - 1;
      shot.miss = cross(seg, goal - q) >= 0.0 ? d : -d;
      receding = false;
    } else if ((n.p - goal).norm() > best + 4.0 * std::sqrt(len2) + 0.5 * (start - goal).norm()) {
      receding = true;
    }
    shot.track.push_back(n);
    s = n;
    if (receding) break;
  }
  shot.valid = true;
  return shot;
}

std::optional<ZermeloShot> zermelo_extremal(const CurrentField& field, double speed,
                                            const Vec2& start, double depart, const Vec2& goal,
                                            double seed_heading_rad, double dt, double t_max,
                                            double tolerance, int max_shots, std::uint64_t& cmc) {
  int shots = 0;
  auto fire = [&](double th) {
    ++shots;
    ZermeloShot z = zermelo_shot(field, speed, start, depart, th, goal, dt, t_max, cmc);
    return z;
  };
  const double trip = (goal - start).norm();
  // Shots sorted by heading. A sign change of the miss between neighbours is a bracket only
  // when both pass the goal on the same pass (closest times within a quarter of the trip
  // time) and near it (within half the start's distance): else the miss jumps there (the
  // closest approach moved to another pass) and there is no root to close.
  struct Pt {
    double th;
    ZermeloShot s;
  };
  std::vector<Pt> pts;
  auto same_pass = [&](const ZermeloShot& a, const ZermeloShot& b) {
    const double ta = a.closest_time - depart, tb = b.closest_time - depart;
    return std::abs(ta - tb) <= 0.25 * std::max(ta, tb) && a.closest_distance < 0.5 * trip &&
           b.closest_distance < 0.5 * trip;
  };
  auto add = [&](double th) -> const ZermeloShot* {
    ZermeloShot s = fire(th);
    if (!s.valid) return nullptr;
    if (s.closest_distance <= tolerance) {
      pts.clear();
      pts.push_back({th, std::move(s)});
      return &pts.back().s;
    }
    auto it = std::lower_bound(pts.begin(), pts.end(), th,
                               [](const Pt& p, double x) { return p.th < x; });
    pts.insert(it, Pt{th, std::move(s)});
    return nullptr;
  };
  // Sign changes between neighbours, both shots passing near the goal.
  auto bracket = [&](std::size_t& i) {
    for (i = 0; i + 1 < pts.size(); ++i)
      if ((pts[i].s.miss > 0.0) != (pts[i + 1].s.miss > 0.0) &&
          pts[i].s.closest_distance < 0.5 * trip && pts[i + 1].s.closest_distance < 0.5 * trip)
        return true;
    return false;
  };
  if (add(seed_heading_rad)) return pts.front().s;
  std::size_t i = 0;
  bool found = false;
  for (double step = 0.005; step < 1.6 && shots + 2 <= max_shots; step *= 2.0) {
    if (add(seed_heading_rad + step)) return pts.front().s;
    if (add(seed_heading_rad - step)) return pts.front().s;
    if ((found = bracket(i))) break;
  }
  if (!found) return std::nullopt;
  // Close the bracket: Illinois (modified regula falsi) steps while the shots pass the goal
  // the same way and the bracket halves at least every other step, else bisection (the miss
  // may jump where the closest approach moves to another pass: then the bracket closes on
  // the jump and there is no hit).
  double a = pts[i].th, fa = pts[i].s.miss, b = pts[i + 1].th, fb = pts[i + 1].s.miss;
  ZermeloShot sa = pts[i].s, sb = pts[i + 1].s;
  int side = 0;
  bool bisect = false;
  while (shots < max_shots && std::abs(b - a) > 1e-12) {
    const double width = std::abs(b - a);
    const double c = bisect || !same_pass(sa, sb) ? 0.5 * (a + b) : (a * fb - b * fa) / (fb - fa);
    ZermeloShot sc = fire(c);
    if (!sc.valid) return std::nullopt;
    if (sc.closest_distance <= tolerance) return sc;
    if ((sc.miss > 0.0) == (fb > 0.0)) {
      b = c;
      fb = sc.miss;
      sb = std::move(sc);
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = sc.miss;
      sa = std::move(sc);
      if (side == 1) fb *= 0.5;
      side = 1;
    }
    bisect = std::abs(b - a) > 0.5 * width;
  }
  return std::nullopt;
}

}  // namespace meander
