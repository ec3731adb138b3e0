// `meander evaluate` across processes and machines (evaluate_distributed.hpp, docs/evaluation.md
// "Across machines"): worker nodes and a coordinator talking through CAF 0.17's io middleman.
//
// Threads: runs are long and blocking, so they never run on CAF's scheduler. Each process has a
// RunPool of plain threads; a finished run is sent as a message (anon_send) to the actor that
// owns the request: the node's server actor, which answers the coordinator through the
// response promise it kept, or the coordinator's own (scoped, blocking) actor for local runs.
//
// Failure handling: the coordinator monitors every node. A node that dies (its connection
// closes) or falls silent (no BASP heartbeat within --node-timeout) goes down; its outstanding
// jobs go back to the front of the queue and other nodes, or local threads, run them. With
// every node lost the coordinator finishes the study here. A result for a job already done
// is dropped and counted. Nothing is lost, nothing is counted twice.

#include "apps/evaluate_distributed.hpp"

#include "apps/evaluate_jobs.hpp"

#include "apps/commands.hpp"
#include "apps/evaluate_protocol.hpp"

#include <caf/all.hpp>
#include <caf/io/all.hpp>
#ifdef MEANDER_HAVE_CAF_OPENSSL
#include <caf/openssl/all.hpp>
#endif

#include <arpa/inet.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

namespace meander::app {

namespace {

using namespace dist;

std::string hex(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

/// Plain threads running jobs of one study. A finished run is handed to `deliver` (on the run
/// thread, under the pool's lock, so nothing is delivered after stop() has returned).
class RunPool {
 public:
  using Deliver = std::function<void(std::uint64_t ticket, std::string json)>;

  RunPool(const EvaluationStudy& study, int threads, Deliver deliver) : study_(study), deliver_(std::move(deliver)) {
    for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { loop(); });
  }
  ~RunPool() {
    stop();
    for (auto& t : threads_) t.join();
  }
  RunPool(const RunPool&) = delete;
  RunPool& operator=(const RunPool&) = delete;

  void submit(std::uint64_t owner, std::uint64_t ticket, std::size_t job) {
    {
      std::lock_guard<std::mutex> lock(m_);
      queue_.push_back({owner, ticket, job});
    }
    cv_.notify_one();
  }
  /// Removes the queued (not yet started) tasks of `owner`; returns how many.
  std::size_t drop(std::uint64_t owner) {
    std::lock_guard<std::mutex> lock(m_);
    const auto before = queue_.size();
    queue_.erase(std::remove_if(queue_.begin(), queue_.end(), [&](const Task& t) { return t.owner == owner; }),
                 queue_.end());
    return before - queue_.size();
  }
  /// No task starts and nothing is delivered after this returns; runs in progress finish
  /// unseen.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stopped_ = true;
    }
    cv_.notify_all();
  }
  int running() const {
    std::lock_guard<std::mutex> lock(m_);
    return running_;
  }

 private:
  struct Task {
    std::uint64_t owner, ticket;
    std::size_t job;
  };
  void loop() {
    for (;;) {
      Task t{};
      {
        std::unique_lock<std::mutex> lock(m_);
        cv_.wait(lock, [&] { return stopped_ || !queue_.empty(); });
        if (stopped_) return;
        t = queue_.front();
        queue_.pop_front();
        ++running_;
      }
      std::string json = job_result_to_json(study_.run(t.job));
      std::lock_guard<std::mutex> lock(m_);
      --running_;
      if (stopped_) return;
      deliver_(t.ticket, std::move(json));
    }
  }

  const EvaluationStudy& study_;
  Deliver deliver_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::deque<Task> queue_;
  bool stopped_ = false;
  int running_ = 0;
  std::vector<std::thread> threads_;
};

/// Publishes on plain TCP, or with TLS (the OpenSSL module is loaded only with --tls).
caf::expected<std::uint16_t> publish(const caf::actor& whom, std::uint16_t port, const char* in, bool tls) {
#ifdef MEANDER_HAVE_CAF_OPENSSL
  if (tls) return caf::openssl::publish(whom, port, in, false);
#else
  (void)tls;
#endif
  return caf::io::publish(whom, port, in, false);
}

/// Why a peer went down, for people.
std::string down_reason(caf::actor_system& sys, const caf::error& e) {
  if (!e) return "it disconnected";
  if (e == caf::exit_reason::remote_link_unreachable)
    return "its connection closed, or it sent nothing within the node timeout";
  if (e == caf::exit_reason::user_shutdown) return "it was stopped: SIGTERM or SIGINT";
  return sys.render(e);
}

int cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

/// Both sides: the middleman, a small scheduler (the actors only route messages), BASP
/// heartbeats so that a silent peer is dropped after `timeout_s`, and an application
/// identifier so that other CAF programs fail the handshake.
/// With `tls_dir`, the OpenSSL module too, with this side's certificate and key and the CA
/// that must have signed the peer's (CAF then requires a certificate from every peer). Returns
/// why TLS cannot be set up, or an empty string.
std::string configure(caf::actor_system_config& cfg, double timeout_s, const std::string& tls_dir) {
  cfg.load<caf::io::middleman>();
  if (!tls_dir.empty()) {
#ifdef MEANDER_HAVE_CAF_OPENSSL
    namespace fs = std::filesystem;
    for (const char* f : {"cert.pem", "key.pem", "ca.pem"})
      if (!std::ifstream(fs::path(tls_dir) / f))
        return "--tls: cannot read " + (fs::path(tls_dir) / f).string() +
               " (the directory needs cert.pem, key.pem and ca.pem: docs/evaluation.md)";
    cfg.load<caf::openssl::manager>();
    cfg.openssl_certificate = (fs::path(tls_dir) / "cert.pem").string();
    cfg.openssl_key = (fs::path(tls_dir) / "key.pem").string();
    cfg.openssl_cafile = (fs::path(tls_dir) / "ca.pem").string();
#else
    return "--tls: this meander was built without libcaf_openssl (install libcaf-dev's libcaf_openssl and rebuild)";
#endif
  }
  cfg.set("scheduler.max-threads", static_cast<caf::config_value::integer>(2));
  const auto timeout = std::chrono::duration_cast<caf::timespan>(std::chrono::duration<double>(timeout_s));
  const auto beat = std::min<caf::timespan>(std::chrono::seconds(1), timeout / 4);
  cfg.set("middleman.heartbeat-interval", beat);
  cfg.set("middleman.connection-timeout", timeout);
  cfg.set("middleman.app-identifiers", std::vector<std::string>{kAppIdentifier});
  return {};
}

// ----------------------------------------------------------------------------------------
// The worker node.

struct ServerState {
  std::uint64_t fingerprint = 0;
  std::uint64_t jobs = 0, workers = 0;
  std::string name;
  bool quiet = false;
  RunPool* pool = nullptr;
  struct Pending {
    caf::response_promise promise;
    std::uint64_t job = 0, owner = 0;
  };
  std::map<std::uint64_t, Pending> pending;    ///< by ticket
  std::map<caf::actor_addr, std::uint64_t> owners;  ///< coordinators, numbered from 1
  std::uint64_t next_ticket = 0, next_owner = 0;
};

caf::behavior server(caf::event_based_actor* self, std::shared_ptr<ServerState> st) {
  self->attach_functor([st] { st->pending.clear(); });
  self->set_down_handler([self, st](caf::down_msg& dm) {
    const auto it = st->owners.find(dm.source);
    if (it == st->owners.end()) return;
    const std::uint64_t owner = it->second;
    st->owners.erase(it);
    const std::size_t dropped = st->pool->drop(owner);
    for (auto p = st->pending.begin(); p != st->pending.end();)
      p = p->second.owner == owner ? st->pending.erase(p) : std::next(p);
    if (!st->quiet)
      std::cerr << "meander: evaluate --serve: coordinator " << owner << " gone (" << down_reason(self->system(), dm.reason)
                << "); " << plural(dropped, "queued run", "queued runs") << " dropped\n";
  });
  auto owner_of = [self, st]() -> std::uint64_t {
    const caf::actor_addr a = caf::actor_cast<caf::actor_addr>(self->current_sender());
    if (!a) return 0;
    const auto it = st->owners.find(a);
    if (it != st->owners.end()) return it->second;
    const std::uint64_t id = ++st->next_owner;
    st->owners.emplace(a, id);
    self->monitor(a);
    if (!st->quiet) std::cerr << "meander: evaluate --serve: coordinator " << id << " connected\n";
    return id;
  };
  return {
      // owner_of reads the current sender: before make_response_promise, which takes it.
      [self, st, owner_of](hello_atom, std::uint64_t fingerprint) {
        if (fingerprint != st->fingerprint)
          std::cerr << "meander: evaluate --serve: a coordinator with another study (fingerprint " << hex(fingerprint)
                    << ", this node runs " << hex(st->fingerprint) << ") asked; its runs will be refused\n";
        else
          owner_of();
        auto rp = self->make_response_promise();
        rp.deliver(hello_atom::value, st->fingerprint, st->workers, st->name);
      },
      [self, st, owner_of](run_atom, std::uint64_t fingerprint, std::uint64_t job) {
        const std::uint64_t owner = fingerprint == st->fingerprint ? owner_of() : 0;
        auto rp = self->make_response_promise();
        if (fingerprint != st->fingerprint) {
          rp.deliver(refuse_atom::value, job,
                     "this node runs another study ('" + st->name + "', fingerprint " + hex(st->fingerprint) + ")");
          return;
        }
        if (job >= st->jobs) {
          rp.deliver(refuse_atom::value, job, "no run " + std::to_string(job) + " (the study has " +
                                                  std::to_string(st->jobs) + ")");
          return;
        }
        const std::uint64_t ticket = ++st->next_ticket;
        st->pending.emplace(ticket, ServerState::Pending{std::move(rp), job, owner});
        st->pool->submit(owner, ticket, static_cast<std::size_t>(job));
      },
      [st](done_atom, std::uint64_t ticket, std::string& json) {
        const auto it = st->pending.find(ticket);
        if (it == st->pending.end()) return;  // its coordinator is gone
        if (!st->quiet)
          std::cerr << "meander: evaluate --serve: run " << it->second.job << " done for coordinator "
                    << it->second.owner << "\n";
        it->second.promise.deliver(result_atom::value, st->fingerprint, it->second.job, std::move(json));
        st->pending.erase(it);
      },
  };
}

bool is_ip_address(const std::string& s) {
  unsigned char buf[sizeof(in6_addr)];
  return inet_pton(AF_INET, s.c_str(), buf) == 1 || inet_pton(AF_INET6, s.c_str(), buf) == 1;
}

}  // namespace

int serve_evaluation(const EvaluationStudy& study, const std::string& study_path, const ServeOptions& o) {
  if (!is_ip_address(o.bind)) {
    std::cerr << "meander: evaluate: --bind: '" << o.bind
              << "' is not an IP address (127.0.0.1: this machine only, the default; 0.0.0.0, or :: with IPv6: "
                 "every interface; or the address of one interface)\n";
    return kExitBadInput;
  }
  // SIGTERM and SIGINT are taken by sigwait below: block them before CAF starts its threads.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  signal(SIGPIPE, SIG_IGN);

  const int workers = o.workers > 0 ? o.workers : cores();
  caf::actor_system_config cfg;
  if (const std::string why = configure(cfg, o.node_timeout_s, o.tls_dir); !why.empty()) {
    std::cerr << "meander: evaluate: " << why << "\n";
    return kExitBadInput;
  }
  auto sys = std::make_unique<caf::actor_system>(cfg);
  auto st = std::make_shared<ServerState>();
  st->fingerprint = study.fingerprint();
  st->jobs = study.jobs().size();
  st->workers = static_cast<std::uint64_t>(workers);
  st->name = study.name();
  st->quiet = o.quiet;
  caf::actor srv;
  // Runs are delivered only after a request, and requests arrive only after publish, which
  // follows the assignment of srv.
  RunPool pool(study, workers, [&srv](std::uint64_t ticket, std::string json) {
    caf::anon_send(srv, done_atom::value, ticket, std::move(json));
  });
  st->pool = &pool;
  srv = sys->spawn(server, st);
  st.reset();
  auto port = publish(srv, static_cast<std::uint16_t>(o.port), o.bind.c_str(), !o.tls_dir.empty());
  if (!port) {
    std::cerr << "meander: evaluate: --serve " << o.port << ": cannot listen on " << o.bind << " port " << o.port
              << ": " << sys->render(port.error())
              << (o.port != 0 ? " (is the port in use? --serve 0 picks a free one)" : "") << "\n";
    pool.stop();
    caf::anon_send_exit(srv, caf::exit_reason::user_shutdown);
    srv = nullptr;
    return kExitBadInput;
  }
  const bool v6 = o.bind.find(':') != std::string::npos;
  std::cout << "meander evaluate: serving " << study_path << " (" << study.name() << "): " << study.describe()
            << ", fingerprint " << hex(study.fingerprint()) << ", on " << (v6 ? "[" : "") << o.bind << (v6 ? "]" : "")
            << ":" << *port << " with " << workers << " workers" << (o.tls_dir.empty() ? "" : ", TLS") << std::endl;
  if (o.bind != "127.0.0.1" && o.bind != "::1")
    std::cerr << "meander: evaluate --serve: listening on " << o.bind
              << (o.tls_dir.empty() ? ": anyone who can reach this port can run jobs and read results (no "
                                      "authentication; --tls requires a certificate)"
                                    : ": TLS, only peers with a certificate signed by the --tls CA")
              << "\n";

  int sig = 0;
  sigwait(&set, &sig);
  pool.stop();
  const int abandoned = pool.running();
  if (!o.quiet)
    std::cerr << "meander: evaluate --serve: " << (sig == SIGINT ? "SIGINT" : "SIGTERM") << ": stopping"
              << (abandoned > 0 ? " (" + plural(static_cast<std::size_t>(abandoned), "run", "runs") +
                                      " in progress abandoned; the coordinator reruns them)"
                                : "")
              << "\n";
  caf::anon_send_exit(srv, caf::exit_reason::user_shutdown);
  srv = nullptr;
  sys.reset();  // waits for the server actor; closes every connection
  if (pool.running() > 0) {
    // A run cannot be interrupted; its result is unwanted. Leave without waiting for it.
    std::cout.flush();
    std::cerr.flush();
    std::_Exit(kExitOk);
  }
  return kExitOk;
}

// ----------------------------------------------------------------------------------------
// The coordinator.

bool tls_available() {
#ifdef MEANDER_HAVE_CAF_OPENSSL
  return true;
#else
  return false;
#endif
}

std::string NodeAddress::label() const {
  const bool v6 = host.find(':') != std::string::npos;
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

std::vector<NodeAddress> parse_nodes(const std::string& text) {
  std::vector<NodeAddress> out;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = text.find(',', begin);
    std::string item = text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    const auto a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    item = a == std::string::npos ? "" : item.substr(a, b - a + 1);
    if (item.empty()) throw std::invalid_argument("an empty entry in '" + text + "' (expected HOST:PORT,HOST:PORT)");
    NodeAddress n;
    std::string port;
    if (item[0] == '[') {
      const auto close = item.find(']');
      if (close == std::string::npos || close + 1 >= item.size() || item[close + 1] != ':')
        throw std::invalid_argument("'" + item + "' is not [IPv6]:PORT");
      n.host = item.substr(1, close - 1);
      port = item.substr(close + 2);
    } else {
      const auto colon = item.rfind(':');
      if (colon == std::string::npos) throw std::invalid_argument("'" + item + "' has no port (expected HOST:PORT)");
      n.host = item.substr(0, colon);
      port = item.substr(colon + 1);
      if (n.host.find(':') != std::string::npos)
        throw std::invalid_argument("'" + item + "': write an IPv6 address in brackets, [::1]:PORT");
    }
    if (n.host.empty()) throw std::invalid_argument("'" + item + "' has no host (expected HOST:PORT)");
    if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
        std::stoul(port) < 1 || std::stoul(port) > 65535)
      throw std::invalid_argument("'" + item + "': the port must be a number from 1 to 65535");
    n.port = static_cast<std::uint16_t>(std::stoul(port));
    for (const NodeAddress& m : out)
      if (m.host == n.host && m.port == n.port) throw std::invalid_argument("'" + item + "' is listed twice");
    out.push_back(n);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return out;
}

int coordinate_evaluation(const EvaluationStudy& study, const CoordinateOptions& o,
                          std::vector<EvaluationJobResult>& results, CoordinateStats& stats) {
  std::vector<NodeAddress> addresses;
  try {
    addresses = parse_nodes(o.nodes);
  } catch (const std::invalid_argument& e) {
    std::cerr << "meander: evaluate: --nodes: " << e.what() << "\n";
    return kExitBadInput;
  }
  signal(SIGPIPE, SIG_IGN);
  const std::uint64_t fp = study.fingerprint();
  const std::size_t n = study.jobs().size();
  const auto timeout = std::chrono::duration_cast<caf::timespan>(std::chrono::duration<double>(o.node_timeout_s));

  caf::actor_system_config cfg;
  if (const std::string why = configure(cfg, o.node_timeout_s, o.tls_dir); !why.empty()) {
    std::cerr << "meander: evaluate: " << why << "\n";
    return kExitBadInput;
  }
  caf::actor_system sys{cfg};
  caf::scoped_actor self{sys};
  caf::io::middleman_actor connector = sys.middleman().actor_handle();
#ifdef MEANDER_HAVE_CAF_OPENSSL
  if (!o.tls_dir.empty()) connector = sys.openssl_manager().actor_handle();
#endif

  struct Node {
    NodeAddress address;
    std::string label;
    caf::actor handle;
    std::size_t slots = 1;
    std::set<std::size_t> out;  ///< jobs handed out, not answered
    bool alive = true;
    std::size_t ran = 0;
  };
  std::vector<Node> nodes;
  for (const NodeAddress& a : addresses) {
    Node nd;
    nd.address = a;
    nd.label = a.label();
    caf::error err;
    self->request(connector, timeout, caf::connect_atom::value, a.host, a.port)
        .receive([&](const caf::node_id&, caf::strong_actor_ptr& p,
                     const std::set<std::string>&) { nd.handle = caf::actor_cast<caf::actor>(std::move(p)); },
                 [&](caf::error& e) { err = std::move(e); });
    if (!nd.handle) {
      std::cerr << "meander: evaluate: --nodes: cannot reach the node " << nd.label << ": "
                << (err ? sys.render(err) : std::string("no actor published there"))
                << " (is `meander evaluate --serve " << a.port << " STUDY.yaml` running there"
                << (o.tls_dir.empty() ? ", without --tls?)" : ", with --tls and a certificate from the same CA?)")
                << "\n";
      return kExitBadInput;
    }
    std::uint64_t their_fp = 0, workers = 0;
    std::string their_name;
    self->request(nd.handle, timeout, hello_atom::value, fp)
        .receive(
            [&](hello_atom, std::uint64_t f, std::uint64_t w, std::string& name) {
              their_fp = f;
              workers = w;
              their_name = std::move(name);
            },
            [&](caf::error& e) { err = std::move(e); });
    if (err) {
      std::cerr << "meander: evaluate: --nodes: the node " << nd.label << " does not answer: " << sys.render(err)
                << "\n";
      return kExitBadInput;
    }
    if (their_fp != fp) {
      std::cerr << "meander: evaluate: --nodes: the node " << nd.label << " runs another study ('" << their_name
                << "', fingerprint " << hex(their_fp) << ") than this one ('" << study.name() << "', fingerprint "
                << hex(fp) << "): start it with the same study file, and the files it names in the same relative "
                   "places\n";
      return kExitBadInput;
    }
    nd.slots = std::max<std::uint64_t>(1, workers);
    self->monitor(nd.handle);
    if (!o.quiet)
      std::cerr << "meander: evaluate: node " << nd.label << ": " << plural(nd.slots, "worker", "workers") << "\n";
    nodes.push_back(std::move(nd));
  }

  results.assign(n, EvaluationJobResult{});
  JobBook book(n);  // the queue, what is done, re-runs and duplicates (apps/evaluate_jobs.hpp)

  caf::actor me = caf::actor_cast<caf::actor>(self);
  std::unique_ptr<RunPool> local;
  std::size_t local_slots = 0;
  std::set<std::size_t> local_out;
  auto start_local = [&](int threads) {
    local_slots = static_cast<std::size_t>(threads);
    local = std::make_unique<RunPool>(study, threads, [me](std::uint64_t job, std::string json) {
      caf::anon_send(me, local_atom::value, job, std::move(json));
    });
  };
  if (o.local_workers > 0) start_local(o.local_workers);
  stats.workers = static_cast<int>(local_slots);
  for (const Node& nd : nodes) stats.workers += static_cast<int>(nd.slots);

  auto next_job = [&]() -> std::optional<std::size_t> { return book.next(); };
  auto dispatch = [&] {
    for (Node& nd : nodes)
      while (nd.alive && nd.out.size() < nd.slots) {
        const auto j = next_job();
        if (!j) return;
        self->send(nd.handle, run_atom::value, fp, static_cast<std::uint64_t>(*j));
        nd.out.insert(*j);
      }
    while (local && local_out.size() < local_slots) {
      const auto j = next_job();
      if (!j) return;
      local->submit(0, *j, *j);
      local_out.insert(*j);
    }
  };
  auto lose = [&](Node& nd, const std::string& why) {
    if (!nd.alive) return;
    nd.alive = false;
    ++stats.nodes_lost;
    const std::size_t back = book.give_back(nd.out);
    nd.out.clear();
    stats.rerun = book.reruns();
    std::cerr << "meander: evaluate: lost the node " << nd.label << " (" << why << "): "
              << plural(back, "run goes", "runs go") << " back in the queue\n";
  };
  auto accept = [&](std::size_t j, const std::string& json, const std::string& who) {
    EvaluationJobResult r;
    try {
      r = job_result_from_json(json);
    } catch (const std::invalid_argument& e) {
      r = EvaluationJobResult{};
      r.error = "the result from " + who + " is unreadable: " + e.what();
    }
    if (!book.complete(j)) {
      stats.duplicates = book.duplicates();
      if (!o.quiet) std::cerr << "meander: evaluate: dropped a second result of run " << j << " (from " << who << ")\n";
      return false;
    }
    r.node = who;
    results[j] = std::move(r);
    const std::size_t completed = book.completed();
    if (!o.quiet && (completed % 10 == 0 || completed == n))
      std::cerr << "meander: evaluate: " << completed << " of " << n << " runs done\n";
    return true;
  };
  auto node_of = [&](const caf::actor_addr& a) -> Node* {
    for (Node& nd : nodes)
      if (nd.handle.address() == a) return &nd;
    return nullptr;
  };

  while (!book.finished()) {
    if (!local && std::none_of(nodes.begin(), nodes.end(), [](const Node& nd) { return nd.alive; })) {
      start_local(std::max(1, o.fallback_workers));
      std::cerr << "meander: evaluate: every node is lost: running the remaining " << book.remaining()
                << " runs here on " << plural(local_slots, "worker", "workers") << "\n";
    }
    dispatch();
    self->receive(
        [&](result_atom, std::uint64_t f, std::uint64_t job, std::string& json) {
          Node* nd = node_of(caf::actor_cast<caf::actor_addr>(self->current_sender()));
          const std::string who = nd ? nd->label : std::string("an unknown node");
          if (f != fp || job >= n) {
            if (nd) lose(*nd, "it sent a result of another study");
            return;
          }
          if (nd) nd->out.erase(job);
          if (accept(job, json, who) && nd) ++nd->ran;
        },
        [&](refuse_atom, std::uint64_t, std::string& why) {
          Node* nd = node_of(caf::actor_cast<caf::actor_addr>(self->current_sender()));
          if (nd) lose(*nd, "it refused a run: " + why);
        },
        [&](local_atom, std::uint64_t job, std::string& json) {
          local_out.erase(job);
          if (accept(job, json, "")) ++stats.local;
        },
        [&](caf::down_msg& dm) {
          if (Node* nd = node_of(dm.source)) lose(*nd, down_reason(sys, dm.reason));
        },
        // Nothing to do on a quiet second: a silent node is dropped by the middleman's
        // heartbeat timeout and arrives here as a down message.
        caf::after(std::chrono::seconds(1)) >> [] {});
  }
  if (!o.quiet) {
    std::cerr << "meander: evaluate: " << n << " runs:";
    for (const Node& nd : nodes) std::cerr << " " << nd.ran << " on " << nd.label << ",";
    std::cerr << " " << stats.local << " here; " << plural(stats.nodes_lost, "node", "nodes") << " lost, "
              << plural(stats.rerun, "run", "runs") << " re-run, "
              << plural(stats.duplicates, "duplicate result", "duplicate results") << " dropped\n";
  }
  local.reset();
  for (Node& nd : nodes) nd.handle = nullptr;
  me = nullptr;
  return kExitOk;
}

}  // namespace meander::app
