#include "gateway/event_log.h"

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include <fmt/chrono.h>
#include <fmt/format.h>

namespace hils::gateway {

void EventLog::Open(const std::string& dir) {
  Close();
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/events.log";
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error(fmt::format("cannot write {}", path));
}

EventLog::~EventLog() { Close(); }

void EventLog::Add(double sim_time_s, std::string_view kind, std::string_view message) {
  ++count_;
  if (!file_ && !observer_) return;
  const auto now =
      std::chrono::time_point_cast<std::chrono::milliseconds>(std::chrono::system_clock::now());
  const std::string wall = fmt::format("{:%Y-%m-%dT%H:%M:%S}Z", now);
  if (file_) {
    fmt::print(file_, "{} t={:.3f} {}: {}\n", wall, sim_time_s, kind, message);
    std::fflush(file_);
  }
  if (observer_) observer_(EventRecord{sim_time_s, wall, kind, message});
}

void EventLog::Close() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

}  // namespace hils::gateway
