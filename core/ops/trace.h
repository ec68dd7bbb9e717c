// An operation's record of what it decided, in order, kept only when it runs with trace=true
// (OPERATIONS.md). Bounded: at most kMaxSteps steps are kept; when full, every other kept step
// goes and from then on only every stride-th step offered is kept, so a million collapses
// leave an evenly spread thousand, and a step that is not kept costs a counter. The model at a
// step is made when the page asks for it (model_at: frames the operation kept, or a replay of
// its decisions).
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/mesh/halfedge_mesh.h"
#include "core/ops/overlay.h"

namespace polylab {

struct TraceStep {
  size_t index = 0;  // its number among the steps offered
  std::string note;  // the decision, in words
  nlohmann::ordered_json values = nlohmann::ordered_json::object();  // its numbers
  Overlay overlay;                                                   // what to draw at it
};

class Trace {
 public:
  static constexpr size_t kMaxSteps = 1024;

  bool enabled = false;
  /// The model as it was after step `index` (any offered index when `replays_any_step`, else
  /// a kept step's); null when the model does not change along the trace.
  std::function<HalfedgeMesh(size_t index)> model_at;
  bool replays_any_step = false;

  /// Offers the next decision: `make()` builds the step, called only when it is kept.
  template <class Make>
  void offer(Make&& make) {
    if (!enabled) return;
    if (offered_ % stride_ == 0) {
      steps_.push_back(make());
      steps_.back().index = offered_;
      if (steps_.size() > kMaxSteps) thin();
    }
    ++offered_;
  }

  size_t offered() const { return offered_; }
  const std::vector<TraceStep>& steps() const { return steps_; }
  /// The kept step at or before offered index `index` (the first for an index before it).
  const TraceStep& step_at(size_t index) const;

 private:
  void thin();

  std::vector<TraceStep> steps_;
  size_t offered_ = 0, stride_ = 1;
};

/// A trace's steps without their overlays, as a run's result reports them:
/// {offered, replays_any_step, steps: [{index, note, values}]}.
nlohmann::ordered_json trace_json(const Trace& trace);

/// The models an operation keeps along its trace (levels, passes, fronts), at most
/// `max_frames` and `max_bytes` of positions and faces together: when full, every other one
/// goes, as with the steps. frame k is the model after the k-th keep() call kept.
class TraceFrames {
 public:
  explicit TraceFrames(size_t max_frames = 64, size_t max_bytes = size_t(512) << 20)
      : max_frames_(max_frames), max_bytes_(max_bytes) {}
  /// Keeps `mesh` (garbage collected) as the model after step `index`; false when the budget
  /// is spent.
  bool keep(size_t index, HalfedgeMesh mesh);
  /// A model_at for a Trace: the kept frame at or before `index`.
  std::function<HalfedgeMesh(size_t)> model_at() const;

 private:
  struct Frame {
    size_t index;
    std::shared_ptr<const HalfedgeMesh> mesh;
  };
  size_t max_frames_, max_bytes_, bytes_ = 0;
  std::shared_ptr<std::vector<Frame>> frames_ = std::make_shared<std::vector<Frame>>();
};

}  // namespace polylab
