// ProcessCollector: the process's own metrics, read from the kernel at each scrape, with the
// names and units of Prometheus' standard process collector (the Go and Python clients'), so
// that the dashboards and alerts written for any exporter work on gymrpc-server too:
//   process_cpu_seconds_total       user and system CPU time
//   process_resident_memory_bytes   resident set size
//   process_virtual_memory_bytes    virtual memory size
//   process_start_time_seconds      when the process started, since the Unix epoch
//   process_open_fds                open file descriptors
//   process_max_fds                 the limit on them (RLIMIT_NOFILE)
// prometheus-cpp 1.0 has no process collector of its own. Linux only (/proc).
#ifndef GYMRPC_SERVER_METRICS_PROCESS_H_
#define GYMRPC_SERVER_METRICS_PROCESS_H_

#include <prometheus/collectable.h>
#include <prometheus/metric_family.h>

#include <vector>

namespace gymrpc::server {

class ProcessCollector : public prometheus::Collectable {
 public:
  // A value that cannot be read is left out of the scrape.
  std::vector<prometheus::MetricFamily> Collect() const override;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_METRICS_PROCESS_H_
