#pragma once
/// The messages of distributed `meander evaluate` (docs/evaluation.md "Across machines",
/// docs/protocol.md "Distributed evaluation"): a coordinator and worker nodes talking through
/// CAF's io middleman. Every message is atoms, std::uint64_t and std::string, types CAF
/// serialises itself, so nothing needs an `inspect` overload or a type-ID registration on
/// either side. Included only by apps/evaluate_distributed.cpp (CAF headers stay out of the
/// rest of the program).
///
/// | From | Message | Answer |
/// |---|---|---|
/// | coordinator | request `(ev_hello, fingerprint)` | `(ev_hello, node fingerprint, workers, study name)`: the coordinator checks the fingerprint |
/// | coordinator | send `(ev_run, fingerprint, job)` | later `(ev_result, fingerprint, job, result JSON)`, or `(ev_refuse, job, reason)` for another study or no such job |
/// | node's run thread (local) | `(ev_done, ticket, result JSON)` to the node's actor | — |
/// | coordinator's run thread (local) | `(ev_local, job, result JSON)` to the coordinator | — |
///
/// A result's JSON is job_result_to_json (apps/evaluate_study.hpp): it round-trips exactly.

#include <caf/atom.hpp>

namespace meander::app::dist {

/// "Which study do you run, with how many workers?"
using hello_atom = caf::atom_constant<caf::atom("ev_hello")>;
/// "Run job i of the study with this fingerprint."
using run_atom = caf::atom_constant<caf::atom("ev_run")>;
/// A job's result, as JSON text.
using result_atom = caf::atom_constant<caf::atom("ev_result")>;
/// A job the node will not run (another study, no such job), with the reason.
using refuse_atom = caf::atom_constant<caf::atom("ev_refuse")>;
/// Node-internal: a run thread finished a ticket.
using done_atom = caf::atom_constant<caf::atom("ev_done")>;
/// Coordinator-internal: a local run thread finished a job.
using local_atom = caf::atom_constant<caf::atom("ev_local")>;

/// The middleman's application identifier: a CAF program that is not a meander evaluation
/// node or coordinator fails the handshake.
constexpr const char* kAppIdentifier = "meander-evaluate-1";

}  // namespace meander::app::dist
