#pragma once
/// `meander evaluate` across processes and machines (docs/evaluation.md "Across machines"),
/// through CAF's io middleman: worker nodes (`--serve PORT`) run jobs of a study they have
/// loaded themselves, a coordinator (`--nodes HOST:PORT,...`) hands them out and collects the
/// results. The messages are apps/evaluate_protocol.hpp. No CAF header here: only
/// apps/evaluate_distributed.cpp includes them.

#include "apps/evaluate_study.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace meander::app {

struct ServeOptions {
  int port = 0;                      ///< 0: any free port (the one chosen is printed)
  std::string bind = "127.0.0.1";    ///< the address to listen on (an IP address; 0.0.0.0 or :: for all)
  int workers = 0;                   ///< runs in parallel on this node; 0: one per core
  double node_timeout_s = 30.0;      ///< a coordinator silent this long is dropped (heartbeats)
  std::string tls_dir;               ///< TLS with mutual certificates (cert.pem, key.pem, ca.pem); empty: plain TCP
  bool quiet = false;
};

/// Serves `study` until SIGTERM/SIGINT: 0 then, 2 when it cannot listen (port in use, bad
/// address; the message names the option). `study_path` is for messages only.
int serve_evaluation(const EvaluationStudy& study, const std::string& study_path, const ServeOptions& o);

struct CoordinateOptions {
  std::string nodes;                 ///< "HOST:PORT,HOST:PORT" ([::1]:PORT for IPv6)
  int local_workers = 0;             ///< local run threads besides the nodes (0: none)
  int fallback_workers = 1;          ///< local run threads when every node is lost
  double node_timeout_s = 30.0;      ///< connect/hello timeout, and a node silent this long is lost
  std::string tls_dir;               ///< as ServeOptions::tls_dir; the nodes must use TLS too
  bool quiet = false;
};

struct CoordinateStats {
  std::size_t rerun = 0;       ///< jobs handed out again after their node was lost
  std::size_t duplicates = 0;  ///< results for a job already completed (dropped)
  std::size_t local = 0;       ///< jobs run by this process
  std::size_t nodes_lost = 0;
  int workers = 0;             ///< the nodes' workers and the local ones, for timing.csv
};

/// Runs every job of `study` on the nodes (and local threads as `o` says), one result per job
/// in `results` with its `node` set. 0, or 2 for bad --nodes or a node that cannot be reached
/// or runs another study (message on stderr; nothing run).
int coordinate_evaluation(const EvaluationStudy& study, const CoordinateOptions& o,
                          std::vector<EvaluationJobResult>& results, CoordinateStats& stats);

/// "HOST:PORT,HOST:PORT" split and checked; throws std::invalid_argument naming the bad item.
struct NodeAddress {
  std::string host;
  std::uint16_t port = 0;
  std::string label() const;  ///< "host:port" ([host]:port for IPv6)
};
std::vector<NodeAddress> parse_nodes(const std::string& text);

/// Whether this binary can do --tls (built with libcaf_openssl).
bool tls_available();

}  // namespace meander::app
