#!/usr/bin/env bash
# A soak of `meander daemon`: a simulated mission of --hours mission hours (default 168, a
# week) compressed into minutes of wall time, on a planar mission with analytic forecasts.
#
#   scripts/soak.sh [--bin build/bin/meander] [--work DIR] [--hours 168] [--seed N]
#                   [--sample-every 10] [--json FILE]
#
# Each mission hour: a new forecast (fc_HHH.field.yaml, dropped as a downloader does: written
# under a dot name, renamed), then a position fix every 5 mission-minutes (12 an hour; planning
# time is in mission hours). Spread at random (fixed seed) over the run: corrupt forecast files
# (~20 a week), SIGHUPs (~10 a week, a third of them with a broken config, some with the log
# rotated) and kill -9 at random points followed by a restart (~5 a week). Shorter runs scale
# the counts down, keeping at least 2 corrupt files, 2 SIGHUPs (one broken) and 1 kill.
#
# Checked, failing the run (exit 1) at the first violation:
# - status.json parses as JSON at every read (hundreds a minute) and every sample;
# - after each forecast, and at the end of each hour, the daemon catches up: the current
#   forecast is the last good one dropped, and the last good plan (status.json and route.json)
#   is on that forecast and departs at the last fix -- no plan lost; a corrupt file is
#   rejected by name with route.json unchanged;
# - after every kill -9 the restarted daemon resumes (log "resume: carrying on") from what
#   status.json held, and catches up; a broken SIGHUP is refused, a good one rebuilds;
# - open descriptors per process stay within 4 of their first sample; RSS growth per process
#   over the second half of its life stays under --rss-growth-mb (default 16);
# - SIGTERM at the end: exit 0, status.json stopped, no temporary file left.
# Prints first/max/last RSS and descriptors, the RSS slope, counts and wall time.
set -u
here=$(cd "$(dirname "$0")" && pwd)
command -v python3 >/dev/null || { echo "soak.sh: python3 is needed" >&2; exit 2; }
exec python3 - "$here/.." "$@" <<'PY'
import argparse, errno, json, math, os, random, shutil, signal, subprocess, sys, time

repo = sys.argv[1]
ap = argparse.ArgumentParser(prog="soak.sh")
ap.add_argument("--bin", default=os.path.join(repo, "build/bin/meander"))
ap.add_argument("--work", default="/tmp/meander_soak")
ap.add_argument("--hours", type=int, default=168)
ap.add_argument("--seed", type=int, default=20261221)
ap.add_argument("--sample-every", type=int, default=10, help="events between RSS/fd samples")
ap.add_argument("--timeout", type=float, default=60.0, help="seconds to wait for any one expected state")
ap.add_argument("--rss-growth-mb", type=float, default=16.0)
ap.add_argument("--json", help="write the figures to this file")
a = ap.parse_args(sys.argv[2:])
if a.hours < 2:
    sys.exit("soak.sh: --hours must be at least 2")

rng = random.Random(a.seed)
W = os.path.abspath(a.work)
shutil.rmtree(W, ignore_errors=True)
os.makedirs(os.path.join(W, "fc"))
CONFIG, STATUS, ROUTE = os.path.join(W, "mission.yaml"), os.path.join(W, "out/status.json"), os.path.join(W, "out/route.json")
FIFO, LOG = os.path.join(W, "telemetry.fifo"), os.path.join(W, "daemon.log")
t_start = time.time()

def config_text(heartbeat, broken=False):
    return f"""field:       {{ kind: meandering_jet }}
vehicle:     {{ speed: 0.5 }}
uncertainty: {{ current: 0.05, speed: 0.05 }}
domain:      {{ x: [0, 10], y: [-4, 4] }}
graph:       {{ spacing: 0.1, connectivity: 16 }}
search:      {{ algorithm: RZA*TVE }}
mission:     {{ start: [1, -3], goal: [9, 3], departure_time: 0 }}
daemon:
  forecast_dir: fc
  output_dir: out
  telemetry: {{ fifo: telemetry.fifo }}
  {"heartbeat" if broken else "heartbeat_s"}: {heartbeat}
  poll_ms: 20
  log: daemon.log
"""

def write(path, text, mode="w"):
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".part")
    with open(tmp, mode) as f:
        f.write(text)
    os.rename(tmp, path)

proc = None
sanitized = bool(os.environ.get("ASAN_OPTIONS") or os.environ.get("TSAN_OPTIONS"))
segments = []          # one per daemon process: {"pid", "samples": [(event, hour, rss_kb, fds)]}
stats = {"status_reads": 0, "forecasts": 0, "fixes": 0, "corrupt": 0, "hup_good": 0, "hup_bad": 0,
         "log_rotations": 0, "kills": 0, "restarts": 0, "fixes_lost_in_kill": 0, "catch_ups": 0,
         "plans_written": 0, "events": 0}
exp = {"forecast": None, "t": None}   # what the daemon must have caught up with
hour = 0

def tail_log(n=30):
    try:
        return "".join(open(LOG, errors="replace").readlines()[-n:])
    except OSError:
        return ""

def fail(msg):
    print(f"SOAK FAIL (mission hour {hour}, event {stats['events']}): {msg}", file=sys.stderr)
    print("--- daemon log (last 30 lines) ---\n" + tail_log(), file=sys.stderr)
    try:
        print("--- status.json ---\n" + open(STATUS).read(), file=sys.stderr)
    except OSError:
        pass
    if proc and proc.poll() is None:
        proc.kill()
    sys.exit(1)

def read_status():
    try:
        text = open(STATUS).read()
    except FileNotFoundError:
        return None
    stats["status_reads"] += 1
    try:
        return json.loads(text)
    except ValueError as e:
        fail(f"status.json is not valid JSON ({e}): {text[:300]!r}")

def wait_for(pred, what):
    deadline = time.time() + a.timeout
    while True:
        if proc.poll() is not None:
            fail(f"the daemon exited ({proc.returncode}) while waiting for: {what}")
        s = read_status()
        if s is not None and pred(s):
            return s
        if time.time() > deadline:
            fail(f"not within {a.timeout} s: {what}")
        time.sleep(0.01)

def start():
    global proc
    proc = subprocess.Popen([a.bin, "daemon", "--config", CONFIG], stdout=subprocess.DEVNULL,
                            stderr=open(os.path.join(W, "daemon.stderr"), "a"))
    segments.append({"pid": proc.pid, "samples": []})
    wait_for(lambda s: s.get("pid") == proc.pid, f"status.json from the new daemon (pid {proc.pid})")

def sample():
    pid = proc.pid
    try:
        rss = next(int(l.split()[1]) for l in open(f"/proc/{pid}/status") if l.startswith("VmRSS:"))
        fds = len(os.listdir(f"/proc/{pid}/fd"))
    except (OSError, StopIteration):
        fail(f"cannot sample /proc/{pid}")
    if read_status() is None:
        fail("status.json missing at a sample")
    segments[-1]["samples"].append((stats["events"], hour, rss, fds))

def event():
    stats["events"] += 1
    if stats["events"] % a.sample_every == 0:
        sample()
    else:
        read_status()  # every event: status.json must always parse

def send(line):
    deadline = time.time() + a.timeout
    while True:
        try:
            fd = os.open(FIFO, os.O_WRONLY | os.O_NONBLOCK)
        except OSError as e:
            if e.errno in (errno.ENXIO, errno.ENOENT) and time.time() < deadline:
                time.sleep(0.01)
                continue
            fail(f"cannot open the FIFO: {e}")
        try:
            os.write(fd, (line + "\n").encode())
            return
        except BlockingIOError:
            if time.time() > deadline:
                fail("the FIFO stayed full")
            time.sleep(0.01)
        finally:
            os.close(fd)

def caught_up(s):
    lf, lgp, pos = s.get("last_forecast"), s.get("last_good_plan"), s.get("position")
    if s["counters"]["busy"] or not lf or lf["label"] != exp["forecast"]:
        return False
    if not lgp or lgp["forecast_label"] != exp["forecast"] or not lgp["route_files_written"]:
        return False
    if exp["t"] is not None:
        if not pos or abs(pos["time"] - exp["t"]) > 1e-9 or abs(lgp["departure_time"] - exp["t"]) > 1e-9:
            return False
    return True

def check_caught_up(what):
    wait_for(caught_up, f"{what}: the last good plan on {exp['forecast']} departing {exp['t']}")
    r = json.load(open(ROUTE))
    if r["daemon"]["forecast_label"] != exp["forecast"] or r["status"] != "found" or \
       (exp["t"] is not None and abs(r["departure_time"] - exp["t"]) > 1e-9):
        fail(f"{what}: route.json is on {r['daemon']['forecast_label']} departing {r['departure_time']}, "
             f"expected {exp['forecast']} departing {exp['t']}")
    stats["catch_ups"] += 1

# --- the schedule ----------------------------------------------------------------------------
H = a.hours
scale = H / 168.0
def count(full, least):
    return max(least, round(full * scale))
FIXES_PER_HOUR = 12
slots = [(h, k) for h in range(1, H) for k in range(FIXES_PER_HOUR)]  # (hour, fix index) after which
picked = rng.sample(slots, count(20, 2) + count(10, 2) + count(5, 1))
n_corrupt, n_hup = count(20, 2), count(10, 2)
corrupt_at = set(picked[:n_corrupt])
hup_at = {s: (i % 3 == 0) for i, s in enumerate(picked[n_corrupt:n_corrupt + n_hup])}  # True: broken
kill_at = set(picked[n_corrupt + n_hup:])
# Some kills right after a forecast drop, before it is loaded (k = -1).
kill_at = {(h, -1) if i % 2 == 1 else (h, k) for i, (h, k) in enumerate(sorted(kill_at))}
CORRUPT = [
    ("yaml syntax", "field: { kind: meandering_jet, B0: [1.0\n"),
    ("bad value", "field: { kind: meandering_jet, B0: oops }\n"),
    ("unknown key", "field: { kind: meandering_jet, B0: 1.0, Bzero: 2 }\n"),
    ("empty", ""),
    ("binary", "\x00\x01\x02\xff garbage \x7f\n"),
    ("truncated", "field: { kind: meander"),
    ("not a field", "flied: { kind: uniform, u: 0, v: 0 }\n"),
    ("netCDF for a planar mission", "CDF\x01 not really\n"),
]
heartbeat = 0.5

def drop_forecast(h):
    name = f"fc_{h:03d}.field.yaml"
    b0 = 1.0 + 0.2 * math.sin(h / 7.0)
    eps = 0.2 + 0.1 * math.cos(h / 5.0)
    write(os.path.join(W, "fc", name),
          f"# forecast issued at mission hour {h} (planning time {h}.0)\n"
          f"field: {{ kind: meandering_jet, B0: {b0:.6f}, epsilon: {eps:.6f} }}\n")
    exp["forecast"] = name
    stats["forecasts"] += 1
    event()

def drop_corrupt(i):
    kind, text = CORRUPT[i % len(CORRUPT)]
    name = f"bad_{i:02d}." + ("nc" if kind.startswith("netCDF") else "field.yaml")
    check_caught_up(f"before corrupt {name}")
    before = open(ROUTE, "rb").read()
    write(os.path.join(W, "fc", name), text)
    stats["corrupt"] += 1
    event()
    wait_for(lambda s: (s.get("last_rejected_forecast") or {}).get("label") == name,
             f"corrupt forecast {name} ({kind}) rejected")
    check_caught_up(f"after corrupt {name}")
    if open(ROUTE, "rb").read() != before:
        fail(f"route.json changed after the corrupt forecast {name}")

def hup(broken):
    global heartbeat
    s0 = read_status()
    req0 = s0["daemon_counters"].get("reload_requests", 0)
    rel0 = s0["daemon_counters"].get("reloads", 0)
    if broken:
        write(CONFIG, config_text(3, broken=True))
    else:
        heartbeat = 0.6 if heartbeat == 0.5 else 0.5
        write(CONFIG, config_text(heartbeat))
        if stats["hup_good"] % 2 == 0:  # log rotation: the daemon reopens daemon.log on SIGHUP
            os.rename(LOG, LOG + f".{stats['log_rotations'] + 1}")
            stats["log_rotations"] += 1
    proc.send_signal(signal.SIGHUP)
    event()
    if broken:
        wait_for(lambda s: s["daemon_counters"].get("reload_requests", 0) > req0 and
                 (s.get("last_error") or {}).get("message", "").startswith("reload_failed"),
                 "a broken SIGHUP refused")
        write(CONFIG, config_text(heartbeat))  # the operator fixes the file; no signal
        stats["hup_bad"] += 1
    else:
        wait_for(lambda s: s["daemon_counters"].get("reloads", 0) > rel0, "a good SIGHUP applied")
        if not os.path.exists(LOG):
            fail("the log was not reopened after SIGHUP")
        stats["hup_good"] += 1
    check_caught_up("after SIGHUP")

def kill_and_restart():
    killed = proc.pid
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    stats["kills"] += 1
    persisted = read_status()
    # Plans this process wrote: route.json's number when it wrote the last one, else what its
    # last status.json says.
    r = json.load(open(ROUTE))
    stats["plans_written"] += r["daemon"]["plan_number"] if r["daemon"]["pid"] == killed else \
        persisted["daemon_counters"].get("plans_written", 0)
    # The restart carries on from what status.json held at the kill: fixes sent after its last
    # write never reached it (the crash window, <= poll_ms); later fixes come as scheduled.
    pos = persisted.get("position")
    t_persisted = pos["time"] if pos else None
    if exp["t"] is not None and (t_persisted is None or t_persisted < exp["t"] - 1e-9):
        stats["fixes_lost_in_kill"] += sum(1 for t in sent_times if t_persisted is None or t > t_persisted + 1e-9)
        exp["t"] = t_persisted
    start()
    stats["restarts"] += 1
    wait_for(lambda s: True, "status.json")
    check_caught_up("after kill -9 and restart")
    if f"meander-daemon[{proc.pid}] INFO resume: carrying on from" not in open(LOG, errors="replace").read():
        fail(f"the restarted daemon (pid {proc.pid}) did not resume from status.json")

# --- run ---------------------------------------------------------------------------------------
write(CONFIG, config_text(heartbeat))
start()
sample()
sent_times = []
n_bad = 0
for hour in range(H):
    drop_forecast(hour)
    if (hour, -1) in kill_at:
        kill_and_restart()
    check_caught_up(f"forecast {exp['forecast']}")
    for k in range(FIXES_PER_HOUR):
        t = hour + k / FIXES_PER_HOUR
        x = 2.0 + 1.5 * math.sin(2 * math.pi * t / 24.0)
        y = -2.0 + 1.0 * math.cos(2 * math.pi * t / 24.0)
        line = {"time": t, "x": round(x, 6), "y": round(y, 6)}
        if k % 6 == 0:
            line["battery_wh"] = round(800.0 - 1.5 * t, 3)
        send(json.dumps(line))
        sent_times.append(t)
        sent_times[:] = sent_times[-50:]
        exp["t"] = t
        stats["fixes"] += 1
        event()
        time.sleep(0.005)  # a little room between lines: searches start and are preempted
        if (hour, k) in corrupt_at:
            drop_corrupt(n_bad)
            n_bad += 1
        if (hour, k) in hup_at:
            hup(hup_at[(hour, k)])
        if (hour, k) in kill_at:
            kill_and_restart()
    check_caught_up(f"end of mission hour {hour}")
    if hour % 24 == 23 or hour == H - 1:
        print(f"  mission hour {hour + 1}/{H}: {stats['events']} events, {time.time() - t_start:.0f} s", flush=True)

sample()
proc.send_signal(signal.SIGTERM)
try:
    rc = proc.wait(timeout=10)
except subprocess.TimeoutExpired:
    fail("no exit within 10 s of SIGTERM")
if rc != 0:
    fail(f"SIGTERM: exit {rc}")
s = read_status()
if s["state"] != "stopped" or (s.get("exit") or {}).get("code") != 0:
    fail("status.json does not say stopped with exit code 0")
stats["plans_written"] += s["daemon_counters"].get("plans_written", 0)
left = [n for n in os.listdir(os.path.join(W, "out")) if ".tmp." in n]
if left:
    fail(f"temporary files left: {left}")
wall = time.time() - t_start

# --- figures -----------------------------------------------------------------------------------
def slope_kb_per_100_events(samples):
    n = len(samples)
    if n < 3:
        return 0.0
    xs = [e for e, _, _, _ in samples]
    ys = [r for _, _, r, _ in samples]
    mx, my = sum(xs) / n, sum(ys) / n
    den = sum((x - mx) ** 2 for x in xs)
    return 100.0 * sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / den if den else 0.0

problems = []
seg_figs = []
for seg in segments:
    sm = seg["samples"]
    if not sm:
        continue
    rss = [r for _, _, r, _ in sm]
    fds = [f for _, _, _, f in sm]
    half = sm[len(sm) // 2:]
    growth_kb = (max(r for _, _, r, _ in half) - half[0][2]) if len(half) > 1 else 0
    fig = {"pid": seg["pid"], "samples": len(sm), "hours": [sm[0][1], sm[-1][1]],
           "rss_kb": [rss[0], max(rss), rss[-1]], "fds": [fds[0], max(fds), fds[-1]],
           "rss_growth_second_half_kb": growth_kb,
           "rss_slope_kb_per_100_events": round(slope_kb_per_100_events(sm), 1),
           "rss_slope_second_half_kb_per_100_events": round(slope_kb_per_100_events(half), 1),
           "samples_event_hour_rss_kb_fds": sm}
    seg_figs.append(fig)
    if max(fds) > fds[0] + 4:
        problems.append(f"pid {seg['pid']}: open descriptors grew from {fds[0]} to {max(fds)}")
    # Under ASan or TSan (make sanitize / make tsan export their options) the allocator keeps
    # freed memory in quarantine (256 MB by default), so RSS says nothing about leaks there:
    # LeakSanitizer checks those at exit instead. Everything else is still checked.
    if sanitized:
        pass
    elif growth_kb > a.rss_growth_mb * 1024:
        problems.append(f"pid {seg['pid']}: RSS grew {growth_kb} kB over the second half of its life")
longest = max(seg_figs, key=lambda f: f["samples"])
all_rss = [r for seg in segments for _, _, r, _ in seg["samples"]]
all_fds = [f for seg in segments for _, _, _, f in seg["samples"]]
figures = {"command": " ".join(["scripts/soak.sh"] + sys.argv[2:]), "hours": H, "seed": a.seed,
           "wall_s": round(wall, 1), **stats,
           "rss_kb_first_max_last": [all_rss[0], max(all_rss), all_rss[-1]],
           "fds_first_max_last": [all_fds[0], max(all_fds), all_fds[-1]],
           "longest_process": longest, "processes": seg_figs, "problems": problems}
print(f"soak: {H} mission hours in {wall:.0f} s wall (seed {a.seed})")
print(f"  events {stats['events']}: {stats['forecasts']} forecasts, {stats['fixes']} fixes, "
      f"{stats['corrupt']} corrupt files, {stats['hup_good']} good + {stats['hup_bad']} broken SIGHUPs "
      f"({stats['log_rotations']} log rotations), {stats['kills']} kill -9 + restart")
print(f"  plans written {stats['plans_written']}, catch-ups verified {stats['catch_ups']} (no plan lost), "
      f"status.json parsed {stats['status_reads']} times, fixes lost in kill windows {stats['fixes_lost_in_kill']}")
print(f"  RSS kB first/max/last {figures['rss_kb_first_max_last']}, fds {figures['fds_first_max_last']}"
      + (" (a sanitizer build: RSS growth not judged, its allocator quarantines freed memory)" if sanitized else ""))
print(f"  longest-lived process (pid {longest['pid']}, hours {longest['hours'][0]}-{longest['hours'][1]}, "
      f"{longest['samples']} samples): RSS kB {longest['rss_kb']}, fds {longest['fds']}, "
      f"slope {longest['rss_slope_kb_per_100_events']} kB/100 events "
      f"(second half {longest['rss_slope_second_half_kb_per_100_events']}), "
      f"second-half growth {longest['rss_growth_second_half_kb']} kB")
if a.json:
    with open(a.json, "w") as f:
        json.dump(figures, f, indent=2)
if problems:
    for p in problems:
        print("SOAK FAIL: " + p, file=sys.stderr)
    sys.exit(1)
print("soak: passed")
PY
