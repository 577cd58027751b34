// The gateway's events log (DIR/events.log): connections, refused requests, safety events and
// late steps, one line each, flushed as written so an interrupted run keeps everything.
//   <wall time UTC ISO-8601> t=<plant time s> <kind>: <message>
// An observer (the live web view's ring of recent events) sees every event, file or not.
#pragma once

#include <cstdio>
#include <functional>
#include <string>
#include <string_view>
#include <utility>

namespace hils::gateway {

/// One logged event as the observer sees it.
struct EventRecord {
  double sim_time_s = 0.0;
  std::string wall;  ///< UTC ISO-8601, e.g. "2026-12-12T16:40:00.123Z"
  std::string_view kind;
  std::string_view message;
};

class EventLog {
 public:
  using Observer = std::function<void(const EventRecord&)>;

  EventLog() = default;
  /// Opens DIR/events.log for writing (truncates); throws std::runtime_error on failure.
  void Open(const std::string& dir);
  ~EventLog();
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;

  /// Called for every later event, whether a file is open or not (empty = none).
  void SetObserver(Observer observer) { observer_ = std::move(observer); }
  /// Appends one event to the file (if open) and tells the observer (if any).
  void Add(double sim_time_s, std::string_view kind, std::string_view message);
  void Close();
  long count() const { return count_; }

 private:
  std::FILE* file_ = nullptr;
  Observer observer_;
  long count_ = 0;
};

}  // namespace hils::gateway
