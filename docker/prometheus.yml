# Prometheus for docker/compose.yaml: scrapes the server's metrics (its --metrics_address,
# 0.0.0.0:9464 inside its container) over the compose network. Checked by
# tests/interop/deploy_test.py (promtool, and the target against the server's flag).
global:
  scrape_interval: 15s
scrape_configs:
  - job_name: gymrpc
    static_configs:
      - targets: ["server:9464"]
