#include "nmpc_sim/runner/run_timings.h"

#include <sys/resource.h>

namespace nmpc {

double ProcessCpuSeconds() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  auto seconds = [](const timeval& tv) {
    return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

nlohmann::ordered_json RunTimings::ToJson() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  if (load_s >= 0.0) j["load_s"] = load_s;
  j["setup_s"] = setup_s;
  j["simulate_s"] = simulate_s;
  j["solves_s"] = solves_s;
  j["results_s"] = results_s;
  j["process_cpu_s"] = process_cpu_s;
  return j;
}

}  // namespace nmpc
