// Errors and the progress-and-cancel handle shared by every algorithm.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <stdexcept>
#include <string>

namespace polylab {

/// Base of every error Polylab reports. The message is meant for a user: it names the element,
/// line or byte offset at fault and, where possible, what to do about it.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A file could not be read or written (malformed, truncated, unsupported).
class IoError : public Error {
 public:
  using Error::Error;
};

/// The input violates a precondition of an algorithm (non-manifold, empty, wrong kind, ...).
class InputError : public Error {
 public:
  using Error::Error;
};

/// Thrown by Progress::step once a cancel was requested. Algorithms let it propagate; the
/// operation layer guarantees the input is left unchanged.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

/// Progress reporting and cooperative cancellation. Long loops call step(); it costs one
/// branch when nobody listens and otherwise calls the listener at most every `interval`.
class Progress {
 public:
  /// fraction in [0,1], stage is a short human-readable description.
  using Listener = std::function<void(double fraction, const std::string& stage)>;
  /// Returns true when the caller wants the work to stop.
  using CancelQuery = std::function<bool()>;

  Progress() = default;
  Progress(Listener listener, CancelQuery cancel_query,
           std::chrono::milliseconds interval = std::chrono::milliseconds(50))
      : listener_(std::move(listener)),
        cancel_query_(std::move(cancel_query)),
        interval_(interval) {}

  /// Reports progress of the current stage; throws Cancelled if a cancel was requested.
  void step(double fraction, const char* stage) {
    if (!listener_ && !cancel_query_ && !cancel_requested_.load(std::memory_order_relaxed)) return;
    step_slow(fraction, stage);
  }

  /// Requests cancellation; the next step() throws. Idempotent.
  void cancel() { cancel_requested_.store(true, std::memory_order_relaxed); }
  bool cancel_requested() const { return cancel_requested_.load(std::memory_order_relaxed); }

  /// Maps the fractions of a sub-task into [begin, end] of this progress: an operation made of
  /// stages gives each stage its share of the bar.
  void set_range(double begin, double end) {
    range_begin_ = begin;
    range_end_ = end;
  }
  double range_begin() const { return range_begin_; }
  double range_end() const { return range_end_; }

 private:
  void step_slow(double fraction, const char* stage) {
    if (cancel_requested_.load(std::memory_order_relaxed)) throw Cancelled();
    auto now = std::chrono::steady_clock::now();
    // A new stage is reported at once, however short it is, so each one is seen.
    const bool new_stage = last_stage_ != stage;
    if (new_stage) last_stage_ = stage;
    if (!new_stage && now - last_report_ < interval_ && fraction < 1.0) return;
    last_report_ = now;
    if (cancel_query_ && cancel_query_()) {
      cancel_requested_.store(true, std::memory_order_relaxed);
      throw Cancelled();
    }
    if (listener_) {
      double f = fraction < 0 ? 0 : (fraction > 1 ? 1 : fraction);
      double mapped = range_begin_ + f * (range_end_ - range_begin_);
      if (mapped < last_fraction_) mapped = last_fraction_;  // the bar never moves back
      last_fraction_ = mapped;
      listener_(mapped, stage);
    }
  }

  Listener listener_;
  CancelQuery cancel_query_;
  std::chrono::milliseconds interval_{50};
  std::chrono::steady_clock::time_point last_report_{};
  std::string last_stage_;
  std::atomic<bool> cancel_requested_{false};
  double range_begin_ = 0, range_end_ = 1, last_fraction_ = 0;
};

/// The share of the bar that a caller gave an algorithm, split into the algorithm's stages:
/// stage(a, b) maps the following steps into [a, b] of that share. The caller's range comes
/// back when this goes out of scope, so stages nest inside a caller's stages.
class ProgressStages {
 public:
  explicit ProgressStages(Progress& progress)
      : progress_(progress), begin_(progress.range_begin()), end_(progress.range_end()) {}
  ~ProgressStages() { progress_.set_range(begin_, end_); }
  ProgressStages(const ProgressStages&) = delete;
  ProgressStages& operator=(const ProgressStages&) = delete;
  void operator()(double from, double to) {
    progress_.set_range(begin_ + from * (end_ - begin_), begin_ + to * (end_ - begin_));
  }

 private:
  Progress& progress_;
  double begin_, end_;
};

}  // namespace polylab
