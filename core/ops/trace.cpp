#include "core/ops/trace.h"

#include <algorithm>

#include "core/error.h"

namespace polylab {

void Trace::thin() {
  stride_ *= 2;
  std::vector<TraceStep> kept;
  kept.reserve(steps_.size() / 2 + 1);
  for (TraceStep& s : steps_)
    if (s.index % stride_ == 0) kept.push_back(std::move(s));
  steps_ = std::move(kept);
}

const TraceStep& Trace::step_at(size_t index) const {
  if (steps_.empty()) throw InputError("the trace has no steps");
  const auto after = std::upper_bound(steps_.begin(), steps_.end(), index,
                                      [](size_t i, const TraceStep& s) { return i < s.index; });
  return after == steps_.begin() ? steps_.front() : *(after - 1);
}

nlohmann::ordered_json trace_json(const Trace& trace) {
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  for (const TraceStep& s : trace.steps())
    steps.push_back({{"index", s.index}, {"note", s.note}, {"values", s.values}});
  return {{"offered", trace.offered()},
          {"replays_any_step", trace.replays_any_step},
          {"steps", std::move(steps)}};
}

namespace {

// About what a kept model takes: its positions and its connectivity.
size_t frame_bytes(const HalfedgeMesh& mesh) {
  return mesh.n_vertices() * 3 * sizeof(double) + mesh.n_halfedges() * 16;
}

}  // namespace

bool TraceFrames::keep(size_t index, HalfedgeMesh mesh) {
  const size_t bytes = frame_bytes(mesh);
  if (bytes_ + bytes > max_bytes_) return false;
  mesh.garbage_collection();
  frames_->push_back({index, std::make_shared<const HalfedgeMesh>(std::move(mesh))});
  bytes_ += bytes;
  if (frames_->size() > max_frames_) {
    // Every other frame goes (the first and the last stay).
    std::vector<Frame> kept;
    for (size_t i = 0; i < frames_->size(); ++i)
      if (i % 2 == 0 || i + 1 == frames_->size()) kept.push_back((*frames_)[i]);
    *frames_ = std::move(kept);
    bytes_ = 0;
    for (const Frame& f : *frames_) bytes_ += frame_bytes(*f.mesh);
  }
  return true;
}

std::function<HalfedgeMesh(size_t)> TraceFrames::model_at() const {
  return [frames = frames_](size_t index) {
    if (frames->empty()) throw InputError("the trace kept no models");
    const Frame* best = &frames->front();
    for (const Frame& f : *frames)
      if (f.index <= index) best = &f;
    return *best->mesh;
  };
}

}  // namespace polylab
