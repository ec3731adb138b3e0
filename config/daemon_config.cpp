// The `daemon:` section: strict reading (unknown keys, wrong types and ranges are errors that
// name the key and its line), paths made absolute against the config file's folder.
#include "config/daemon_config.hpp"

#include "config/field_sources.hpp"
#include "config/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <arpa/inet.h>
#include <fnmatch.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace meander {

namespace {

using namespace yaml;  // Reader, describe, join, ... (config/yaml_reader.hpp)
namespace fs = std::filesystem;

const char* const kPrefix = "daemon";

std::string key_of(const std::string& k) { return std::string(kPrefix) + "." + k; }




/// Parses one YAML document; syntax errors and several documents are file-level errors.
YAML::Node parse_document(const std::string& text, const std::string& source) {
  const YAML::Node root = load_document(text, source, "a configuration", "nothing to read");
  if (!root.IsMap()) throw ConfigError(source, "", "the top level must be a map of sections");
  return root;
}

std::string read_text(const std::string& path, const char* what) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw ConfigError(path, "", std::string("cannot read the ") + what + ": it is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(path, "", std::string("cannot read the ") + what + ": " +
                                    (err != 0 ? std::strerror(err) : "open failed"));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path, "", std::string("cannot read the ") + what + ": read error");
  return text.str();
}

std::string absolute_path(const std::string& p, const std::string& base_dir) {
  fs::path path(p);
  if (path.is_relative()) path = fs::path(base_dir) / path;
  return path.lexically_normal().string();
}

bool is_loopback(const std::string& address) {
  in_addr a{};
  if (inet_pton(AF_INET, address.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 24) == 127u;
}

void read_telemetry(const Reader& r, const YAML::Node& n, const std::string& base_dir,
                    TelemetryConfig& t) {
  const std::string key = key_of("telemetry");
  r.check_keys(n, key, {"fifo", "socket"});
  const bool has_fifo = n["fifo"].IsDefined(), has_socket = n["socket"].IsDefined();
  if (has_fifo == has_socket)
    r.fail(key, "needs exactly one of fifo (a path) or socket ({port: N, bind: 127.0.0.1})", &n);
  if (has_fifo) {
    t.kind = TelemetryConfig::Kind::fifo;
    t.fifo_path = absolute_path(r.text(n["fifo"], key + ".fifo"), base_dir);
    return;
  }
  t.kind = TelemetryConfig::Kind::socket;
  const YAML::Node s = n["socket"];
  const std::string sk = key + ".socket";
  r.check_keys(s, sk, {"port", "bind", "allow_remote", "max_clients"});
  if (!s["port"].IsDefined()) r.fail(sk + ".port", "required key is missing (TCP port, 0 = any free port)", &s);
  t.port = r.integer(s["port"], sk + ".port", 0, 65535);
  if (s["allow_remote"].IsDefined()) t.allow_remote = r.boolean(s["allow_remote"], sk + ".allow_remote");
  if (s["max_clients"].IsDefined()) t.max_clients = r.integer(s["max_clients"], sk + ".max_clients", 1, 64);
  if (s["bind"].IsDefined()) {
    const YAML::Node b = s["bind"];
    std::string address = r.text(b, sk + ".bind");
    if (address == "localhost") address = "127.0.0.1";
    in_addr a{};
    if (inet_pton(AF_INET, address.c_str(), &a) != 1)
      r.fail(sk + ".bind", "must be an IPv4 address such as 127.0.0.1 (got '" + address + "')", &b);
    if (!is_loopback(address) && !t.allow_remote)
      r.fail(sk + ".bind",
             "'" + address + "' is not a loopback address; the telemetry socket has no "
             "authentication, so a remote bind needs an explicit allow_remote: true",
             &b);
    t.bind_address = address;
  }
}

}  // namespace

DaemonConfig parse_daemon_config(const std::string& yaml_text, const std::string& source_name,
                                 const std::string& base_dir) {
  const Reader r(source_name);
  const YAML::Node root = parse_document(yaml_text, source_name);
  const YAML::Node d = root[kPrefix];
  if (!d.IsDefined())
    throw ConfigError(source_name, kPrefix,
                      "required section is missing (forecast_dir, output_dir, telemetry, ...; see docs/daemon.md)");
  const std::vector<std::string> keys{"forecast_dir", "output_dir", "forecast_patterns",
                                      "forecast_watch", "telemetry", "heartbeat_s", "poll_ms", "series_max_files", "stale_forecast_h", "log"};
  r.check_keys(d, kPrefix, keys);

  DaemonConfig c;
  c.source = source_name;
  auto require = [&](const char* k, const char* what) {
    const YAML::Node n = d[k];
    if (!n.IsDefined()) r.fail(key_of(k), std::string("required key is missing (") + what + ")", &d);
    return n;
  };
  c.forecast_dir = absolute_path(r.text(require("forecast_dir", "the watched forecast folder"),
                                        key_of("forecast_dir")), base_dir);
  c.output_dir = absolute_path(r.text(require("output_dir", "where plans and status.json go"),
                                      key_of("output_dir")), base_dir);
  if (c.forecast_dir == c.output_dir)
    r.fail(key_of("output_dir"), "must differ from daemon.forecast_dir", &d);
  if (const YAML::Node n = d["forecast_patterns"]; n.IsDefined()) {
    const std::string k = key_of("forecast_patterns");
    c.forecast_patterns.clear();
    for (const auto& [item, item_key] : r.one_or_more(n, k, "a glob such as \"*.nc\"", "globs"))
      c.forecast_patterns.push_back(r.text(item, item_key));
    for (std::size_t i = 0; i < c.forecast_patterns.size(); ++i)
      if (c.forecast_patterns[i].find('/') != std::string::npos)
        r.fail(k, "a pattern matches file names, it cannot hold '/' (got '" + c.forecast_patterns[i] + "')", &n);
  }
  if (const YAML::Node n = d["forecast_watch"]; n.IsDefined()) {
    const std::string w = r.text(n, key_of("forecast_watch"));
    if (const auto watch = from_string<DaemonConfig::Watch>(w))
      c.watch = *watch;
    else
      r.fail(key_of("forecast_watch"), "must be inotify or poll (got '" + w + "')", &n);
  }
  read_telemetry(r, require("telemetry", "{fifo: PATH} or {socket: {port: N}}"), base_dir, c.telemetry);
  if (const YAML::Node n = d["heartbeat_s"]; n.IsDefined())
    c.heartbeat_s = r.number(n, key_of("heartbeat_s"), 0.1, 3600.0);
  if (const YAML::Node n = d["poll_ms"]; n.IsDefined())
    c.poll_ms = r.integer(n, key_of("poll_ms"), 10, 5000);
  if (const YAML::Node n = d["series_max_files"]; n.IsDefined())
    c.series_max_files = r.integer(n, key_of("series_max_files"), 1, 64);
  if (const YAML::Node n = d["stale_forecast_h"]; n.IsDefined())
    c.stale_forecast_h = r.number(n, key_of("stale_forecast_h"), 0.0, 8760.0);
  if (const YAML::Node n = d["log"]; n.IsDefined()) {
    const std::string l = r.text(n, key_of("log"));
    c.log_path = l == "stderr" ? std::string() : absolute_path(l, base_dir);
  }
  return c;
}

DaemonConfig load_daemon_config(const std::string& path) {
  const std::string text = read_text(path, "configuration");
  std::string base = fs::path(path).parent_path().string();
  if (base.empty()) base = ".";
  std::error_code ec;
  const fs::path abs_base = fs::absolute(base, ec);
  return parse_daemon_config(text, path, ec ? base : abs_base.string());
}

void prepare_daemon_paths(const DaemonConfig& d, bool create) {
  std::error_code ec;
  if (!fs::exists(d.forecast_dir, ec))
    throw ConfigError(d.source, key_of("forecast_dir"), "'" + d.forecast_dir + "' does not exist");
  if (!fs::is_directory(d.forecast_dir, ec))
    throw ConfigError(d.source, key_of("forecast_dir"), "'" + d.forecast_dir + "' is not a directory");
  if (access(d.forecast_dir.c_str(), R_OK | X_OK) != 0)
    throw ConfigError(d.source, key_of("forecast_dir"),
                      "'" + d.forecast_dir + "' cannot be read: " + std::strerror(errno));
  auto make_dir = [&](const std::string& dir, const std::string& key) {
    std::error_code e;
    if (!create) {
      fs::path p(dir);
      while (!p.empty() && !fs::exists(p, e) && p != p.parent_path()) p = p.parent_path();
      if (!fs::is_directory(p, e))
        throw ConfigError(d.source, key, "cannot create the directory '" + dir + "': '" +
                                             p.string() + "' is not a directory");
      if (access(p.c_str(), W_OK | X_OK) != 0)
        throw ConfigError(d.source, key, "cannot create the directory '" + dir + "': '" +
                                             p.string() + "' is not writable: " + std::strerror(errno));
      return;
    }
    fs::create_directories(dir, e);
    if (e || !fs::is_directory(dir, e))
      throw ConfigError(d.source, key, "cannot create the directory '" + dir + "'" +
                                           (e ? ": " + e.message() : std::string()));
    if (access(dir.c_str(), W_OK | X_OK) != 0)
      throw ConfigError(d.source, key, "'" + dir + "' is not writable: " + std::strerror(errno));
  };
  make_dir(d.output_dir, key_of("output_dir"));
  if (!d.log_path.empty()) {
    const std::string parent = fs::path(d.log_path).parent_path().string();
    if (!parent.empty()) make_dir(parent, key_of("log"));
    if (fs::is_directory(d.log_path, ec))
      throw ConfigError(d.source, key_of("log"), "'" + d.log_path + "' is a directory, not a file");
  }
  if (d.telemetry.kind == TelemetryConfig::Kind::fifo) {
    struct stat st {};
    const std::string& p = d.telemetry.fifo_path;
    if (stat(p.c_str(), &st) == 0) {
      if (!S_ISFIFO(st.st_mode))
        throw ConfigError(d.source, key_of("telemetry.fifo"),
                          "'" + p + "' exists and is not a FIFO (named pipe)");
    } else {
      const std::string parent = fs::path(p).parent_path().string();
      if (!parent.empty()) make_dir(parent, key_of("telemetry.fifo"));
    }
  }
}

bool is_forecast_name(const DaemonConfig& d, const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  auto ends_with = [&](const char* suffix) {
    const std::size_t n = std::strlen(suffix);
    return name.size() >= n && name.compare(name.size() - n, n, suffix) == 0;
  };
  for (const char* s : {".tmp", ".part", ".partial", ".swp", "~"})
    if (ends_with(s)) return false;
  for (const auto& p : d.forecast_patterns)
    if (fnmatch(p.c_str(), name.c_str(), FNM_PERIOD) == 0) return true;
  return false;
}

bool is_analytic_forecast_name(const std::string& name) {
  auto ends_with = [&](const char* suffix) {
    const std::size_t n = std::strlen(suffix);
    return name.size() >= n && name.compare(name.size() - n, n, suffix) == 0;
  };
  return ends_with(".yaml") || ends_with(".yml");
}

FieldConfig load_analytic_forecast(const std::string& path, const MissionConfig& mission) {
  const std::string text = read_text(path, "analytic forecast");
  const Reader r(path);
  const YAML::Node root = parse_document(text, path);
  r.check_keys(root, "", {"field"});
  const YAML::Node f = root["field"];
  if (!f.IsDefined()) throw ConfigError(path, "field", "required section is missing");
  if (!f.IsMap())
    r.fail("field", "must be a map (kind: " + field_source_names(" or ", false) + ", ...)", &f);
  if (const YAML::Node k = f["kind"]; k.IsDefined() && k.IsScalar()) {
    const FieldSource* source = find_field_source(k.Scalar());
    if (source != nullptr && source->geographic)
      r.fail("field.kind", "an analytic forecast file cannot be of kind " + k.Scalar() +
                               " (drop the netCDF file itself into the folder)",
             &k);
  }
  if (mission.geo.enabled)
    throw ConfigError(path, "", "an analytic forecast needs a planar mission; " + mission.source +
                                    " is geographic (give it netCDF forecast files)");
  // The field is read exactly as in a mission file (the registry's reader, on the file's own
  // nodes, so messages and line numbers point into it); a linear field covers the mission's
  // domain.
  FieldConfig field;
  read_field_map(r, f, field);
  field.bounds = mission.domain;
  return field;
}

const char* to_string(TelemetryConfig::Kind k) noexcept {
  switch (k) {
    case TelemetryConfig::Kind::fifo: return "fifo";
    case TelemetryConfig::Kind::socket: return "socket";
  }
  return "?";
}

template <>
std::optional<TelemetryConfig::Kind> from_string<TelemetryConfig::Kind>(std::string_view text) noexcept {
  constexpr TelemetryConfig::Kind all[] = {TelemetryConfig::Kind::fifo, TelemetryConfig::Kind::socket};
  return find_by_name(all, text);
}

const char* to_string(DaemonConfig::Watch w) noexcept {
  switch (w) {
    case DaemonConfig::Watch::inotify: return "inotify";
    case DaemonConfig::Watch::poll: return "poll";
  }
  return "?";
}

template <>
std::optional<DaemonConfig::Watch> from_string<DaemonConfig::Watch>(std::string_view text) noexcept {
  constexpr DaemonConfig::Watch all[] = {DaemonConfig::Watch::inotify, DaemonConfig::Watch::poll};
  return find_by_name(all, text);
}

}  // namespace meander
