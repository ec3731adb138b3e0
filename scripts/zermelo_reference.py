#!/usr/bin/python3
"""Independent continuous time-optimal (Zermelo) references for the Eichhorn & Kremer benchmark.

Nothing here reads or imports Meander's C++ code or outputs: the meandering jet is written
out again from the paper's stream function (its velocities and gradients are checked against
central differences of the stream function at start-up), and the optimum is found by

  * Zermelo shooting: state (x, y, th), x' = V cos th + u, y' = V sin th + v,
    th' = sin^2 th v_x + sin th cos th (u_x - v_y) - cos^2 th u_y.
    A fine scan of the initial heading (all headings integrated together), every pass of every
    extremal near the goal is bracketed by the sign change of its signed miss distance, refined
    by Brent's method on single trajectories (DOP853, rtol 1e-12), and the earliest arrival
    over all extremals is taken;
  * an independent cross-check: the minimum-time front by the level-set equation
    phi_t + V |grad phi| + w . grad phi = 0 (ENO2 + Heun, Godunov/upwind Hamiltonian) on a
    padded grid, arrival = first time phi(goal) <= 0, at two grid spacings.

  --robust-bound R  a lower bound on the worst-case arrival d+ of ANY route in the robust
           problem with relative bounds R on u, v and V (the paper's 5 %: R = 0.05): a route's
           d+ is at least the arrival of every single parameter set flying it (robust edge
           costs take the latest start and the slowest set, and a track-keeping leg is FIFO),
           and that is at least the set's own continuous optimum. So max over the sets of
           their Zermelo optima bounds d+ from below. Only the sets with the slowest vehicle
           are shot (a faster vehicle is never later). Adds "robust_lower_bound" to the JSON
           (the rest of it is kept) and cross-checks the worst set by the level set.

  --shear  closed-form references (uniform current, steady linear shear u = s y) solved by
           root finding of the closed forms and cross-checked by shooting.

Usage:
  /usr/bin/python3 scripts/zermelo_reference.py            # jet + shear, writes the JSON
  /usr/bin/python3 scripts/zermelo_reference.py --shear    # only the closed-form cases
  options: --nscan N (headings, default 3600), --horizon T, --levelset-h H1,H2, --no-levelset,
           --json PATH, --starts SP1,SP3, --jobs N
"""

import argparse
import json
import math
import multiprocessing as mp
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, fsolve, minimize_scalar

V_DEFAULT = 0.5
GOAL = (9.0, 3.0)
DOMAIN = (0.0, 10.0, -4.0, 4.0)
STARTS = [("SP1", (1.0, -3.0)), ("SP2", (1.0, 1.0)), ("SP3", (4.0, -2.0)),
          ("SP4", (5.5, 3.0)), ("SP5", (8.0, -1.0))]
JET = dict(B0=1.2, eps=0.3, omega=0.4, theta=math.pi / 2, k=0.84, c=0.12)


# ----------------------------------------------------------------------------------------------
# Fields: each returns u, v, u_x, u_y, v_x, v_y (numpy-broadcast over x, y; scalar t)
# ----------------------------------------------------------------------------------------------
class Jet:
    name = "meandering_jet"

    def __init__(self, B0, eps, omega, theta, k, c):
        self.B0, self.eps, self.omega, self.theta, self.k, self.c = B0, eps, omega, theta, k, c

    def params(self):
        return dict(B0=self.B0, eps=self.eps, omega=self.omega, theta=self.theta, k=self.k,
                    c=self.c)

    def B(self, t):
        return self.B0 + self.eps * np.cos(self.omega * t + self.theta)

    def stream(self, x, y, t):
        B, k = self.B(t), self.k
        xi = k * (x - self.c * t)
        return 1.0 - np.tanh((y - B * np.cos(xi)) / np.sqrt(1.0 + k * k * B * B * np.sin(xi) ** 2))

    def uv(self, x, y, t):
        B, k = self.B(t), self.k
        xi = k * (x - self.c * t)
        s, c = np.sin(xi), np.cos(xi)
        D = np.sqrt(1.0 + (k * B * s) ** 2)
        N = y - B * c
        eta = N / D
        S = 1.0 / np.cosh(eta) ** 2
        Nx = k * B * s
        Dx = k ** 3 * B * B * s * c / D
        eta_x = Nx / D - N * Dx / D ** 2
        return S / D, -S * eta_x

    def all(self, x, y, t):
        B, k = self.B(t), self.k
        xi = k * (x - self.c * t)
        s, c = np.sin(xi), np.cos(xi)
        D = np.sqrt(1.0 + (k * B * s) ** 2)
        N = y - B * c
        eta = N / D
        S = 1.0 / np.cosh(eta) ** 2          # sech^2(eta)
        Sp = -2.0 * S * np.tanh(eta)         # d sech^2 / d eta
        Nx = k * B * s
        Nxx = k * k * B * c
        Dx = k ** 3 * B * B * s * c / D
        Dxx = (k ** 4 * B * B * (c * c - s * s) - Dx * Dx) / D
        eta_x = Nx / D - N * Dx / D ** 2
        eta_y = 1.0 / D
        eta_xx = Nxx / D - 2.0 * Nx * Dx / D ** 2 - N * Dxx / D ** 2 + 2.0 * N * Dx ** 2 / D ** 3
        eta_xy = -Dx / D ** 2
        u = S * eta_y
        v = -S * eta_x
        u_x = Sp * eta_x / D - S * Dx / D ** 2
        u_y = Sp * eta_y / D
        v_x = -(Sp * eta_x ** 2 + S * eta_xx)
        v_y = -(Sp * eta_y * eta_x + S * eta_xy)
        return u, v, u_x, u_y, v_x, v_y


class Uniform:
    name = "uniform"

    def __init__(self, cu, cv):
        self.cu, self.cv = cu, cv

    def params(self):
        return dict(u=self.cu, v=self.cv)

    def all(self, x, y, t):
        z = np.zeros_like(np.asarray(x, dtype=float) + np.asarray(y, dtype=float))
        return z + self.cu, z + self.cv, z, z, z, z


class Shear:
    name = "linear_shear"

    def __init__(self, s):
        self.s = s

    def params(self):
        return dict(s=self.s, u="s*y", v=0.0)

    def all(self, x, y, t):
        z = np.zeros_like(np.asarray(x, dtype=float) + np.asarray(y, dtype=float))
        return self.s * (z + y), z, z, z + self.s, z, z


class ParameterSet:
    """One corner of the paper's uncertainty box: u' = u + a_u |u|, v' = v + a_v |v| (the
    paper's relative bounds). |.| is smoothed as sqrt(w^2 + E^2) with E = 1e-4 so that the
    extremals' adaptive integration does not stall at the kinks; the smoothed current differs
    from the exact one by at most |a| E <= 5e-6 for a 5 % box."""
    E = 1e-4

    def __init__(self, field, a_u, a_v):
        self.field, self.a_u, self.a_v = field, a_u, a_v

    def all(self, x, y, t):
        u, v, ux, uy, vx, vy = self.field.all(x, y, t)
        au, av = np.sqrt(u * u + self.E ** 2), np.sqrt(v * v + self.E ** 2)
        fu, fv = 1.0 + self.a_u * u / au, 1.0 + self.a_v * v / av
        return u + self.a_u * au, v + self.a_v * av, fu * ux, fu * uy, fv * vx, fv * vy


def check_jet_derivatives(jet):
    """Velocities against central differences of the stream function, gradients against
    central differences of the velocities (random points, several times)."""
    rng = np.random.default_rng(1)
    x = rng.uniform(-1, 11, 400)
    y = rng.uniform(-5, 5, 400)
    worst = 0.0
    for t in (0.0, 1.3, 4.7, 9.9, 15.2):
        h = 1e-5
        u, v, ux, uy, vx, vy = jet.all(x, y, t)
        u_fd = -(jet.stream(x, y + h, t) - jet.stream(x, y - h, t)) / (2 * h)
        v_fd = (jet.stream(x + h, y, t) - jet.stream(x - h, y, t)) / (2 * h)
        up, vp = jet.uv(x + h, y, t)
        um, vm = jet.uv(x - h, y, t)
        uq, vq = jet.uv(x, y + h, t)
        un, vn = jet.uv(x, y - h, t)
        errs = [u - u_fd, v - v_fd, ux - (up - um) / (2 * h), vx - (vp - vm) / (2 * h),
                uy - (uq - un) / (2 * h), vy - (vq - vn) / (2 * h), ux + vy]
        worst = max(worst, max(float(np.max(np.abs(e))) for e in errs))
    if worst > 1e-6:
        raise SystemExit("jet derivatives disagree with finite differences: %g" % worst)
    return worst


# ----------------------------------------------------------------------------------------------
# Zermelo shooting
# ----------------------------------------------------------------------------------------------
def make_rhs(field, V):
    def rhs(t, z):
        n = z.size // 3
        x, y, th = z[:n], z[n:2 * n], z[2 * n:]
        u, v, ux, uy, vx, vy = field.all(x, y, t)
        s, c = np.sin(th), np.cos(th)
        return np.concatenate([V * c + u, V * s + v,
                               s * s * vx + s * c * (ux - vy) - c * c * uy])
    return rhs


def integrate_one(field, V, start, th0, t_end, rtol=1e-12, atol=1e-13):
    return solve_ivp(make_rhs(field, V), (0.0, t_end), [start[0], start[1], th0],
                     method="DOP853", rtol=rtol, atol=atol, dense_output=True)


def scan(field, V, start, goal, nscan, horizon, dt_sample=0.02):
    """Integrate nscan headings together; return the list of candidate brackets
    (th_a, th_b, t_approx) where the signed miss distance of a pass changes sign."""
    ths = np.linspace(-math.pi, math.pi, nscan, endpoint=False)
    n = nscan
    z0 = np.concatenate([np.full(n, start[0]), np.full(n, start[1]), ths])
    t_eval = np.arange(0.0, horizon + 1e-12, dt_sample)
    sol = solve_ivp(make_rhs(field, V), (0.0, horizon), z0, method="DOP853", rtol=1e-10,
                    atol=1e-12, t_eval=t_eval)
    X, Y, TH = sol.y[:n], sol.y[n:2 * n], sol.y[2 * n:]
    dx, dy = X - goal[0], Y - goal[1]
    dist = np.hypot(dx, dy)
    passes = []  # per heading: list of (t, signed offset)
    for i in range(n):
        d = dist[i]
        idx = np.nonzero((d[1:-1] <= d[:-2]) & (d[1:-1] < d[2:]))[0] + 1
        lst = []
        for j in idx:
            if d[j] > 0.6:
                continue
            t = t_eval[j]
            u, v, *_ = field.all(np.array([X[i, j]]), np.array([Y[i, j]]), t)
            gx = V * math.cos(TH[i, j]) + float(u[0])
            gy = V * math.sin(TH[i, j]) + float(v[0])
            off = (gx * dy[i, j] - gy * dx[i, j]) / math.hypot(gx, gy)
            lst.append((t, off))
        passes.append(lst)
    brackets = []
    for i in range(n):
        k = (i + 1) % n
        for (ta, oa) in passes[i]:
            best = None
            for (tb, ob) in passes[k]:
                if abs(tb - ta) < 0.3 and (best is None or abs(tb - ta) < abs(best[0] - ta)):
                    best = (tb, ob)
            if best is None:
                continue
            tb, ob = best
            if oa * ob <= 0.0 and abs(oa - ob) < 0.4:
                thb = ths[k] if k != 0 else ths[0] + 2 * math.pi
                brackets.append((float(ths[i]), float(thb), 0.5 * (ta + tb)))
    min_dist = float(dist.min())
    return brackets, min_dist, sol.nfev


def closest_pass(field, V, start, goal, th0, t_guess, window=0.35):
    """Signed miss distance and time of the closest approach to the goal near t_guess."""
    sol = integrate_one(field, V, start, th0, t_guess + window + 0.05)
    lo, hi = max(0.0, t_guess - window), t_guess + window

    def dist(t):
        p = sol.sol(t)
        return math.hypot(p[0] - goal[0], p[1] - goal[1])

    ts = np.linspace(lo, hi, 141)
    ds = [dist(t) for t in ts]
    j = int(np.argmin(ds))
    a, b = ts[max(j - 1, 0)], ts[min(j + 1, len(ts) - 1)]
    r = minimize_scalar(dist, bounds=(a, b), method="bounded",
                        options=dict(xatol=1e-13, maxiter=500))
    t = float(r.x)
    p = sol.sol(t)
    u, v, *_ = field.all(np.array([p[0]]), np.array([p[1]]), t)
    gx, gy = V * math.cos(p[2]) + float(u[0]), V * math.sin(p[2]) + float(v[0])
    off = (gx * (p[1] - goal[1]) - gy * (p[0] - goal[0])) / math.hypot(gx, gy)
    return off, t


def refine(field, V, start, goal, th_a, th_b, t_guess):
    f = lambda th: closest_pass(field, V, start, goal, th, t_guess)[0]
    fa, fb = f(th_a), f(th_b)
    if fa * fb > 0:
        return None
    th = brentq(f, th_a, th_b, xtol=1e-14, rtol=1e-15, maxiter=200)
    _, t = closest_pass(field, V, start, goal, th, t_guess)

    # polish (th0, T) so that the trajectory hits the goal exactly (2-D Newton)
    def F(q):
        s = integrate_one(field, V, start, q[0], q[1])
        return [s.y[0, -1] - goal[0], s.y[1, -1] - goal[1]]

    miss = math.hypot(*F([th, t]))
    q, info, ier, _ = fsolve(F, [th, t], xtol=1e-13, full_output=True)
    if abs(q[1] - t) < 1e-3 and abs(q[0] - th) < 1e-3:
        m2 = math.hypot(*F(q))
        if m2 < miss:
            th, t, miss = float(q[0]), float(q[1]), m2
    return dict(heading=th, time=t, miss=miss)


def shoot(field, V, start, goal, nscan, horizon, verbose=True, label=""):
    t0 = time.time()
    brackets, min_dist, nfev = scan(field, V, start, goal, nscan, horizon)
    if not brackets:
        return dict(optimal_time=None, extremals=[], scan_min_dist=min_dist)
    brackets.sort(key=lambda b: b[2])
    t_first = brackets[0][2]
    cands = []
    for (a, b, tg) in brackets:
        if tg > t_first + 1.0:   # later passes cannot be the earliest arrival
            continue
        r = refine(field, V, start, goal, a, b, tg)
        if r is not None and r["miss"] < 1e-8:
            cands.append(r)
    cands.sort(key=lambda r: r["time"])
    best = cands[0]
    sol = integrate_one(field, V, start, best["heading"], best["time"])
    if verbose:
        print("  %s shooting: %d headings, %d brackets, %d extremals refined, best T = %.10f "
              "(heading %.10f rad, miss %.1e) [%.1f s]" % (label, nscan, len(brackets),
                                                          len(cands), best["time"],
                                                          best["heading"], best["miss"],
                                                          time.time() - t0), flush=True)
    return dict(optimal_time=best["time"], initial_heading_rad=best["heading"],
                miss=best["miss"], extremals=[(r["time"], r["heading"]) for r in cands],
                sol=sol, nbrackets=len(brackets))


def path_sample(sol, T, dt=0.1):
    ts = list(np.arange(0.0, T, dt)) + [T]
    if len(ts) > 1 and ts[-1] - ts[-2] < 1e-9:
        ts.pop(-2)
    out = []
    for t in ts:
        p = sol.sol(t)
        out.append([round(float(t), 6), round(float(p[0]), 9), round(float(p[1]), 9)])
    return out


def stays_in_domain(sol, T, dom=DOMAIN):
    ts = np.linspace(0.0, T, 20001)
    p = sol.sol(ts)
    xmin, xmax, ymin, ymax = float(p[0].min()), float(p[0].max()), float(p[1].min()), float(p[1].max())
    inside = xmin >= dom[0] and xmax <= dom[1] and ymin >= dom[2] and ymax <= dom[3]
    return inside, (xmin, xmax, ymin, ymax)


# ----------------------------------------------------------------------------------------------
# Level-set cross-check: phi_t + V |grad phi| + w . grad phi = 0
# ----------------------------------------------------------------------------------------------
def _minmod(a, b):
    return np.where(a * b > 0, np.where(np.abs(a) < np.abs(b), a, b), 0.0)


def _eno2(phi, h, axis):
    """One-sided ENO2 derivatives (D-, D+) along axis; two ghost cells by linear extrapolation."""
    p = np.moveaxis(phi, axis, 0)
    g = np.empty((p.shape[0] + 4,) + p.shape[1:])
    g[2:-2] = p
    g[1] = 2 * p[0] - p[1]
    g[0] = 2 * g[1] - p[0]
    g[-2] = 2 * p[-1] - p[-2]
    g[-1] = 2 * g[-2] - p[-1]
    d1 = np.diff(g, axis=0) / h              # d1[i] = (g[i+1]-g[i])/h, length n+3
    d2 = np.diff(d1, axis=0)                 # d2[i] = (g[i+2]-2g[i+1]+g[i])/h, length n+2
    # node i (in g index i+2): D- = d1[i+1] + 0.5 m(d2[i], d2[i+1]); D+ = d1[i+2] - 0.5 m(d2[i+1], d2[i+2])
    n = p.shape[0]
    dm = d1[1:n + 1] + 0.5 * _minmod(d2[0:n], d2[1:n + 1])
    dp = d1[2:n + 2] - 0.5 * _minmod(d2[1:n + 1], d2[2:n + 2])
    return np.moveaxis(dm, 0, axis), np.moveaxis(dp, 0, axis)


def small_time_set(field, V, start, tau):
    """Reachable set at a small time tau as an ellipse, correct to O(tau^2): centre
    c(tau) = the drift of the start by the current (RK4), shape Vtau (I + tau/2 grad w) e.
    (A point start has a flat, non-negative viscosity solution inside the front, so the level
    set starts from this set instead.)"""
    c = np.array(start, float)
    n = 20
    dt = tau / n
    w = lambda p, t: np.array([float(a[0]) for a in field.all(np.array([p[0]]),
                                                               np.array([p[1]]), t)[:2]])
    for i in range(n):
        t = i * dt
        k1 = w(c, t); k2 = w(c + 0.5 * dt * k1, t + 0.5 * dt)
        k3 = w(c + 0.5 * dt * k2, t + 0.5 * dt); k4 = w(c + dt * k3, t + dt)
        c = c + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    _, _, ux, uy, vx, vy = (float(a[0]) for a in field.all(np.array([start[0]]),
                                                           np.array([start[1]]), 0.0))
    M = np.eye(2) + 0.5 * tau * np.array([[ux, uy], [vx, vy]])
    return c, np.linalg.inv(M)


def levelset_arrival(field, V, start, goal, h, box=(-1.0, 11.0, -5.0, 5.0), t_max=30.0,
                     cfl=0.45, tau=None):
    xs = np.arange(box[0], box[1] + 1e-9, h)
    ys = np.arange(box[2], box[3] + 1e-9, h)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    if tau is None:
        tau = 6.0 * h / V
    c, Mi = small_time_set(field, V, start, tau)
    ex, ey = X - c[0], Y - c[1]
    phi = np.hypot(Mi[0, 0] * ex + Mi[0, 1] * ey, Mi[1, 0] * ex + Mi[1, 1] * ey) - V * tau
    gi = (goal[0] - xs[0]) / h
    gj = (goal[1] - ys[0]) / h
    i0, j0 = int(math.floor(gi)), int(math.floor(gj))
    fx, fy = gi - i0, gj - j0

    def at_goal(p):
        return ((1 - fx) * (1 - fy) * p[i0, j0] + fx * (1 - fy) * p[i0 + 1, j0] +
                (1 - fx) * fy * p[i0, j0 + 1] + fx * fy * p[i0 + 1, j0 + 1])

    def L(p, t):
        u, v, *_ = field.all(X, Y, t)
        pxm, pxp = _eno2(p, h, 0)
        pym, pyp = _eno2(p, h, 1)
        grad = np.sqrt(np.maximum(pxm, 0) ** 2 + np.minimum(pxp, 0) ** 2 +
                       np.maximum(pym, 0) ** 2 + np.minimum(pyp, 0) ** 2)
        px = np.where(u > 0, pxm, pxp)
        py = np.where(v > 0, pym, pyp)
        return -(V * grad + u * px + v * py)

    t = tau
    g_old = at_goal(phi)
    steps = 0
    while t < t_max:
        u, v, *_ = field.all(X, Y, t)
        dt = cfl * h / (V + float(np.max(np.abs(u))) + float(np.max(np.abs(v))))
        k1 = L(phi, t)
        p1 = phi + dt * k1
        k2 = L(p1, t + dt)
        phi = phi + 0.5 * dt * (k1 + k2)
        t += dt
        steps += 1
        g_new = at_goal(phi)
        if g_new <= 0.0:
            return t - dt * g_new / (g_new - g_old), steps
        g_old = g_new
    return None, steps


# ----------------------------------------------------------------------------------------------
# Closed forms
# ----------------------------------------------------------------------------------------------
def uniform_time(V, c, start, goal):
    d = np.array(goal, float) - np.array(start, float)
    L = float(np.linalg.norm(d))
    e = d / L
    ce = c[0] * e[0] + c[1] * e[1]
    cxe = c[0] * e[1] - c[1] * e[0]
    return L / (ce + math.sqrt(V * V - cxe * cxe))


def shear_endpoint(V, s, start, th0, T):
    """Closed-form Zermelo extremal of u = s y, v = 0 (headings in (-pi/2, pi/2))."""
    x0, y0 = start
    tan0 = math.tan(th0)
    tanT = tan0 - s * T
    thT = math.atan(tanT)
    sec0, secT = 1.0 / math.cos(th0), 1.0 / math.cos(thT)
    F1 = lambda sec, tan: math.log(sec + tan)
    F3 = lambda sec, tan: 0.5 * (sec * tan + math.log(sec + tan))
    y = y0 + (V / s) * (sec0 - secT)
    x = (x0 - (V / s) * (F1(secT, tanT) - F1(sec0, tan0))
         - (y0 + (V / s) * sec0) * (tanT - tan0)
         + (V / s) * (F3(secT, tanT) - F3(sec0, tan0)))
    return x, y


def shear_time(V, s, start, goal):
    sols = []
    L = math.hypot(goal[0] - start[0], goal[1] - start[1])
    for th_g in np.linspace(-1.4, 1.4, 29):
        for T_g in np.linspace(0.3 * L / V, 1.5 * L / V, 13):
            def F(q):
                x, y = shear_endpoint(V, s, start, q[0], q[1])
                return [x - goal[0], y - goal[1]]
            try:
                q, info, ier, _ = fsolve(F, [th_g, T_g], xtol=1e-14, full_output=True)
            except (ValueError, OverflowError):
                continue
            if ier == 1 and q[1] > 0 and abs(q[0]) < math.pi / 2 and max(map(abs, F(q))) < 1e-11:
                sols.append((float(q[1]), float(q[0])))
    sols.sort()
    return sols[0], sols


def shear_cases(nscan, verbose=True):
    V = V_DEFAULT
    cases = []
    uni = [((0.2, 0.0), (0.0, 0.0), (10.0, 0.0)),
           ((0.3, -0.2), (0.0, 0.0), (10.0, 0.0)),
           ((-0.1, 0.3), (1.0, -3.0), (9.0, 3.0))]
    for c, s0, g in uni:
        T = uniform_time(V, c, s0, g)
        f = Uniform(*c)
        sh = shoot(f, V, s0, g, 720, 1.3 * T + 1.0, verbose=False)
        cases.append(dict(field="uniform", params=dict(u=c[0], v=c[1], speed=V), start=list(s0),
                          goal=list(g), optimal_time=T, initial_heading_rad=None,
                          shooting_time=sh["optimal_time"], method="closed form |d|/(c.e + "
                          "sqrt(V^2 - (c x e)^2)); shooting cross-check"))
        if verbose:
            print("uniform c=%s %s->%s: T = %.12f  shooting %.12f  diff %.2e" %
                  (c, s0, g, T, sh["optimal_time"], sh["optimal_time"] - T))
    for s, s0, g in [(0.1, (0.0, 0.0), (10.0, 0.0)), (0.1, (0.0, 0.0), (8.0, 2.0)),
                     (0.1, (0.0, 0.0), (8.0, -2.0)), (-0.05, (0.0, 1.0), (6.0, -1.0))]:
        (T, th0), allsol = shear_time(V, s, s0, g)
        f = Shear(s)
        sh = shoot(f, V, s0, g, nscan, 1.3 * T + 1.0, verbose=False)
        cases.append(dict(field="linear_shear", params=dict(s=s, u="s*y", v=0.0, speed=V),
                          start=list(s0), goal=list(g), optimal_time=T, initial_heading_rad=th0,
                          shooting_time=sh["optimal_time"],
                          shooting_heading_rad=sh["initial_heading_rad"],
                          method="closed-form extremal (tan th = tan th0 - s t, sec / sec^3 "
                                 "integrals) + 2-D root finding; shooting cross-check"))
        if verbose:
            print("shear s=%g %s->%s: T = %.12f th0 = %.12f  shooting T = %.12f th0 = %.12f  "
                  "diff %.2e" % (s, s0, g, T, th0, sh["optimal_time"], sh["initial_heading_rad"],
                                 sh["optimal_time"] - T), flush=True)
    return cases


# ----------------------------------------------------------------------------------------------
def task(args):
    kind, name, start, opts = args
    jet = Jet(**JET)
    V = V_DEFAULT
    if kind == "shoot":
        t0 = time.time()
        r = shoot(jet, V, start, GOAL, opts["nscan"], opts["horizon"], label=name)
        sol, T = r.pop("sol"), r["optimal_time"]
        inside, bbox = stays_in_domain(sol, T)
        r.update(path=path_sample(sol, T), stays_in_domain=inside, bbox=bbox,
                 seconds=time.time() - t0)
        return (kind, name, r)
    t0 = time.time()
    T, steps = levelset_arrival(jet, V, start, GOAL, opts["h"])
    print("  %s level set h=%.4f: T = %.6f (%d steps) [%.1f s]" % (name, opts["h"], T, steps,
                                                                   time.time() - t0), flush=True)
    return (kind, name, dict(h=opts["h"], time=T, seconds=time.time() - t0))


def robust_task(args):
    name, start, a_u, a_v, r, nscan, horizon = args
    jet = Jet(**JET)
    t0 = time.time()
    out = shoot(ParameterSet(jet, a_u, a_v), V_DEFAULT * (1.0 - r), start, GOAL, nscan, horizon,
                verbose=False)
    T = out["optimal_time"]
    print("  %s a_u %+.3f a_v %+.3f V x %.3f: T* = %s [%.1f s]" % (
        name, a_u, a_v, 1.0 - r, "%.9f" % T if T is not None else "no extremal reaches the goal",
        time.time() - t0), flush=True)
    return dict(name=name, a_u=a_u, a_v=a_v, speed_factor=1.0 - r,
                optimal_time=out["optimal_time"], initial_heading_rad=out.get("initial_heading_rad"),
                goal_miss=out.get("miss"))


def robust_levelset_task(args):
    name, start, a_u, a_v, r, h = args
    t0 = time.time()
    T, steps = levelset_arrival(ParameterSet(Jet(**JET), a_u, a_v), V_DEFAULT * (1.0 - r), start,
                                GOAL, h)
    print("  %s worst set, level set h=%.4f: T = %.6f [%.1f s]" % (name, h, T, time.time() - t0),
          flush=True)
    return dict(name=name, h=h, time=T)


def robust_bound(a, starts):
    r = a.robust_bound
    # The slowest sets arrive later than the nominal vehicle: a longer horizon.
    horizon = 1.5 * a.horizon
    tasks = [(n, p, au, av, r, a.nscan, horizon) for n, p in starts
             for au in (-r, r) for av in (-r, r)]
    print("== robust lower bound, relative bounds %g: %d extremal searches ==" % (r, len(tasks)),
          flush=True)
    with mp.Pool(a.jobs) as pool:
        shots = pool.map(robust_task, tasks, chunksize=1)
    worst = {}
    for s in shots:
        if s["optimal_time"] is not None and (s["name"] not in worst or
                                              s["optimal_time"] > worst[s["name"]]["optimal_time"]):
            worst[s["name"]] = s
    ls = []
    if not a.no_levelset:
        hs = [float(x) for x in a.levelset_h.split(",")][:1]
        lt = [(n, p, worst[n]["a_u"], worst[n]["a_v"], r, h) for n, p in starts if n in worst
              for h in hs]
        with mp.Pool(a.jobs) as pool:
            ls = pool.map(robust_levelset_task, lt, chunksize=1)
    with open(a.json) as f:
        doc = json.load(f)
    per = []
    print("\n| start | lower bound on d+ (worst set's optimum) | worst set (a_u, a_v) | level set T (h) |")
    print("|---|---:|---|---|")
    for n, p in starts:
        w = worst.get(n)
        if w is None:
            continue
        chk = [dict(h=z["h"], time=z["time"]) for z in ls if z["name"] == n]
        print("| %s | %.6f | (%+.2f, %+.2f) | %s |" % (
            n, w["optimal_time"], w["a_u"], w["a_v"],
            ", ".join("%.5f (%.4g)" % (c["time"], c["h"]) for c in chk)))
        missing = [z for z in shots if z["name"] == n and z["optimal_time"] is None]
        if missing:
            print("  %s: %d set(s) without an extremal to the goal; the bound is the latest of "
                  "the others (still a bound, perhaps a weaker one)" % (n, len(missing)))
        per.append(dict(name=n, lower_bound=w["optimal_time"], headings_scanned=a.nscan,
                        worst_set=dict(a_u=w["a_u"], a_v=w["a_v"], speed_factor=w["speed_factor"]),
                        sets=[dict((k, z[k]) for k in ("a_u", "a_v", "speed_factor", "optimal_time"))
                              for z in shots if z["name"] == n],
                        level_set_check=chk))
    # Starts not computed in this run keep their earlier entries (same relative bound).
    old = doc.get("robust_lower_bound")
    if old and old.get("relative_bound") == r:
        done = {z["name"] for z in per}
        per = [z for z in old.get("starts", []) if z["name"] not in done] + per
        order = [n for n, _ in STARTS]
        per.sort(key=lambda z: order.index(z["name"]) if z["name"] in order else len(order))
    doc["robust_lower_bound"] = dict(
        relative_bound=r,
        model="u' = u + a_u|u|, v' = v + a_v|v|, V' = V (1 + a_V), a in {-R, +R}; |w| smoothed "
              "as sqrt(w^2 + 1e-8) (current within R * 1e-4 of exact)",
        statement="no route's worst-case arrival d+ (robust edge costs over every parameter set "
                  "and every start time) is below lower_bound: d+ >= the arrival of each single "
                  "set flying the route >= that set's continuous (Zermelo) optimum",
        method="Zermelo shooting per parameter set with the slowest vehicle (headings_scanned "
               "initial headings per start); the worst set's optimum cross-checked by the level "
               "set",
        starts=per)
    with open(a.json, "w") as f:
        json.dump(doc, f, indent=1)
    print("\nupdated %s (robust_lower_bound)" % os.path.normpath(a.json))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--shear", action="store_true", help="only the closed-form cases")
    ap.add_argument("--robust-bound", type=float, default=None, metavar="R",
                    help="only the robust lower bound for relative bounds R (0.05)")
    ap.add_argument("--nscan", type=int, default=3600)
    ap.add_argument("--horizon", type=float, default=16.0)
    ap.add_argument("--levelset-h", default="0.05,0.025")
    ap.add_argument("--no-levelset", action="store_true")
    ap.add_argument("--starts", default="SP1,SP2,SP3,SP4,SP5")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--json", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                   "..", "tests", "data",
                                                   "zermelo_reference.json"))
    a = ap.parse_args()
    t_all = time.time()
    print("jet derivatives vs finite differences: max error %.2e" % check_jet_derivatives(Jet(**JET)))
    if a.robust_bound is not None:
        names = a.starts.split(",")
        robust_bound(a, [(n, p) for n, p in STARTS if n in names])
        return
    print("== closed-form cases (V = 0.5) ==")
    shear = shear_cases(720)
    if a.shear:
        return
    names = a.starts.split(",")
    starts = [(n, p) for n, p in STARTS if n in names]
    tasks = [("shoot", n, p, dict(nscan=a.nscan, horizon=a.horizon)) for n, p in starts]
    if not a.no_levelset:
        for h in [float(x) for x in a.levelset_h.split(",")]:
            tasks += [("levelset", n, p, dict(h=h)) for n, p in starts]
    print("== meandering jet: %d tasks on %d processes ==" % (len(tasks), a.jobs), flush=True)
    with mp.Pool(a.jobs) as pool:
        results = pool.map(task, [(k, n, p, o) for k, n, p, o in tasks], chunksize=1)
    shoot_r = {n: r for k, n, r in results if k == "shoot"}
    ls_r = {}
    for k, n, r in results:
        if k == "levelset":
            ls_r.setdefault(n, []).append(r)
    out_starts = []
    print()
    print("| start | optimal T (shooting) | heading rad | in domain | level set T (h) | LS - opt |")
    print("|---|---:|---:|---|---|---|")
    for n, p in starts:
        r = shoot_r[n]
        ls = sorted(ls_r.get(n, []), key=lambda z: -z["h"])
        ls_txt = ", ".join("%.5f (%.4g)" % (z["time"], z["h"]) for z in ls)
        diff_txt = ", ".join("%+.2e" % (z["time"] / r["optimal_time"] - 1) for z in ls)
        print("| %s | %.9f | %.9f | %s | %s | %s |" % (n, r["optimal_time"],
                                                       r["initial_heading_rad"],
                                                       r["stays_in_domain"], ls_txt, diff_txt))
        out_starts.append(dict(
            name=n, start=list(p), goal=list(GOAL), speed=V_DEFAULT, depart=0.0,
            optimal_time=r["optimal_time"], initial_heading_rad=r["initial_heading_rad"],
            goal_miss=r["miss"], stays_in_domain=r["stays_in_domain"],
            path_bbox=[round(b, 6) for b in r["bbox"]],
            extremals_through_goal=[[round(t, 9), round(th, 9)] for t, th in r["extremals"]],
            method="Zermelo shooting: %d initial headings (DOP853 rtol 1e-10), passes bracketed "
                   "by signed miss distance, Brent + 2-D Newton on single trajectories (DOP853 "
                   "rtol 1e-12), earliest arrival over all extremals up to t = %g"
                   % (a.nscan, a.horizon),
            cross_check_time=(ls[-1]["time"] if ls else None),
            cross_check=[dict(method="level set phi_t + V|grad phi| + w.grad phi = 0, ENO2 + "
                              "Heun, padded box [-1,11]x[-5,5]", h=z["h"], time=z["time"])
                         for z in ls],
            path=r["path"]))
    doc = dict(
        description="Independent continuous time-optimal references (Zermelo) for the "
                    "Eichhorn & Kremer meandering-jet benchmark and closed-form test cases; "
                    "written by scripts/zermelo_reference.py",
        field=dict(name="meandering_jet", **JET,
                   formula="phi = 1 - tanh((y - B cos(k(x-ct))) / sqrt(1 + k^2 B^2 "
                           "sin^2(k(x-ct)))), B = B0 + eps cos(omega t + theta), u = -phi_y, "
                           "v = phi_x"),
        domain=list(DOMAIN), starts=out_starts, closed_form=shear)
    os.makedirs(os.path.dirname(a.json), exist_ok=True)
    with open(a.json, "w") as f:
        json.dump(doc, f, indent=1)
    print("\nwrote %s (%d bytes); total %.1f s" % (os.path.normpath(a.json),
                                                  os.path.getsize(a.json), time.time() - t_all))


if __name__ == "__main__":
    main()
