#include "server/metrics_process.h"

#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

namespace gymrpc::server {
namespace {

prometheus::MetricFamily OneValue(std::string name, std::string help, prometheus::MetricType type,
                                  double value) {
  prometheus::ClientMetric metric;
  if (type == prometheus::MetricType::Counter) {
    metric.counter.value = value;
  } else {
    metric.gauge.value = value;
  }
  return {.name = std::move(name), .help = std::move(help), .type = type, .metric = {metric}};
}

double Seconds(const timeval& time) {
  return static_cast<double>(time.tv_sec) + static_cast<double>(time.tv_usec) * 1e-6;
}

// /proc/self/statm's sizes, in pages: the whole program, then what is resident.
struct PageCounts {
  double virtual_pages = 0;
  double resident_pages = 0;
};

std::optional<PageCounts> ReadStatm() {
  std::ifstream statm("/proc/self/statm");
  PageCounts pages;
  if (!(statm >> pages.virtual_pages >> pages.resident_pages)) return std::nullopt;
  return pages;
}

// When the process started, in seconds since the Unix epoch: its start in clock ticks after
// boot (/proc/self/stat's 22nd field) plus the boot time (/proc/stat's btime).
std::optional<double> StartTimeSeconds() {
  std::ifstream stat_file("/proc/self/stat");
  std::string stat((std::istreambuf_iterator<char>(stat_file)), std::istreambuf_iterator<char>());
  // The command name (field 2) is in parentheses and may hold spaces: count fields after it.
  const size_t name_end = stat.rfind(')');
  if (name_end == std::string::npos) return std::nullopt;
  std::istringstream fields(stat.substr(name_end + 1));
  std::string field;
  // Fields 3 (state) to 21, then 22 (starttime).
  for (int i = 3; i < 22; ++i) fields >> field;
  double start_ticks = 0;
  if (!(fields >> start_ticks)) return std::nullopt;
  std::ifstream system_stat("/proc/stat");
  for (std::string line; std::getline(system_stat, line);) {
    double boot_time = 0;
    if (std::istringstream words(line); words >> field && field == "btime" && words >> boot_time) {
      return boot_time + start_ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
    }
  }
  return std::nullopt;
}

std::optional<double> OpenFds() {
  std::error_code error;
  double count = 0;
  for (std::filesystem::directory_iterator it("/proc/self/fd", error), end; !error && it != end;
       it.increment(error)) {
    ++count;
  }
  if (error) return std::nullopt;
  return count - 1;  // Less the descriptor that listed the directory.
}

}  // namespace

std::vector<prometheus::MetricFamily> ProcessCollector::Collect() const {
  using prometheus::MetricType;
  std::vector<prometheus::MetricFamily> families;
  if (rusage usage{}; getrusage(RUSAGE_SELF, &usage) == 0) {
    families.push_back(
        OneValue("process_cpu_seconds_total", "Total user and system CPU time spent in seconds.",
                 MetricType::Counter, Seconds(usage.ru_utime) + Seconds(usage.ru_stime)));
  }
  if (const std::optional<PageCounts> pages = ReadStatm()) {
    const auto page_bytes = static_cast<double>(sysconf(_SC_PAGESIZE));
    families.push_back(OneValue("process_resident_memory_bytes", "Resident memory size in bytes.",
                                MetricType::Gauge, pages->resident_pages * page_bytes));
    families.push_back(OneValue("process_virtual_memory_bytes", "Virtual memory size in bytes.",
                                MetricType::Gauge, pages->virtual_pages * page_bytes));
  }
  if (const std::optional<double> start = StartTimeSeconds()) {
    families.push_back(OneValue("process_start_time_seconds",
                                "Start time of the process since unix epoch in seconds.",
                                MetricType::Gauge, *start));
  }
  if (const std::optional<double> open = OpenFds()) {
    families.push_back(
        OneValue("process_open_fds", "Number of open file descriptors.", MetricType::Gauge, *open));
  }
  if (rlimit limit{}; getrlimit(RLIMIT_NOFILE, &limit) == 0) {
    families.push_back(OneValue("process_max_fds", "Maximum number of open file descriptors.",
                                MetricType::Gauge, static_cast<double>(limit.rlim_cur)));
  }
  return families;
}

}  // namespace gymrpc::server
