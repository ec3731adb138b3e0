#pragma once
/// The coordinator's bookkeeping of a distributed study (apps/evaluate_distributed.cpp): which
/// jobs wait, which are done, what a lost node gives back, and which results are duplicates.
/// Pure and header-only (no CAF, no threads; one thread uses it), so tests can check that a
/// result arriving twice for one job is counted once.

#include <cstddef>
#include <deque>
#include <optional>
#include <set>
#include <vector>

namespace meander::app {

class JobBook {
 public:
  /// Jobs 0 .. n - 1, queued in order.
  explicit JobBook(std::size_t n) : done_(n, 0) {
    for (std::size_t i = 0; i < n; ++i) queue_.push_back(i);
  }

  /// The next queued job that is not done (skipping any done while they waited), or none.
  std::optional<std::size_t> next() {
    while (!queue_.empty()) {
      const std::size_t j = queue_.front();
      queue_.pop_front();
      if (!done_[j]) return j;
    }
    return std::nullopt;
  }

  /// A node was lost with `out` unanswered: those not done go back to the front of the queue, in
  /// ascending order, and count as re-runs. Returns how many went back.
  std::size_t give_back(const std::set<std::size_t>& out) {
    std::size_t back = 0;
    for (auto it = out.rbegin(); it != out.rend(); ++it)
      if (*it < done_.size() && !done_[*it]) {
        queue_.push_front(*it);
        ++back;
      }
    reruns_ += back;
    return back;
  }

  /// A result for job `j`: true when it is the first (the job is now done), false for a job
  /// already done (a second result: dropped and counted) or a job that does not exist.
  bool complete(std::size_t j) {
    if (j >= done_.size()) return false;
    if (done_[j]) {
      ++duplicates_;
      return false;
    }
    done_[j] = 1;
    ++completed_;
    return true;
  }

  bool done(std::size_t j) const { return j < done_.size() && done_[j]; }
  bool finished() const { return completed_ == done_.size(); }
  std::size_t size() const { return done_.size(); }
  std::size_t completed() const { return completed_; }
  std::size_t remaining() const { return done_.size() - completed_; }
  std::size_t duplicates() const { return duplicates_; }
  std::size_t reruns() const { return reruns_; }

 private:
  std::vector<char> done_;
  std::deque<std::size_t> queue_;
  std::size_t completed_ = 0, duplicates_ = 0, reruns_ = 0;
};

}  // namespace meander::app
