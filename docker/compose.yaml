# A server, a trainer beside it and a Prometheus scraping the server:
# `docker compose -f docker/compose.yaml up --build` from the repository's root. The trainer
# waits for the server's health check, trains DQN on CartPole-v1 over the compose network, and
# writes its logs, policy and checkpoints to the trainer-runs volume. A restarted server costs it
# only the episode in flight (it reconnects); a restarted trainer goes on from its last
# checkpoint (--resume). Prometheus (http://127.0.0.1:9090) scrapes the server's metrics
# (docker/prometheus.yml); docs/deployment.md "Monitoring" has queries to start from.
services:
  server:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: gymrpc
    # The flags after the image's entrypoint (--host=0.0.0.0 --port=50051). The metrics port is
    # not published: Prometheus reaches it over the compose network.
    command: ["--max_envs=256", "--idle_timeout_seconds=600", "--metrics_address=0.0.0.0:9464"]
    ports:
      - "127.0.0.1:50051:50051"  # Reachable from this machine only.
    stop_grace_period: 15s
    restart: unless-stopped

  prometheus:
    # The version of Debian bookworm's prometheus package, which the metrics test runs.
    image: prom/prometheus:v2.42.0
    depends_on:
      - server
    volumes:
      - ./prometheus.yml:/etc/prometheus/prometheus.yml:ro
      - prometheus-data:/prometheus
    ports:
      - "127.0.0.1:9090:9090"  # Its web interface and API, from this machine only.
    restart: unless-stopped

  trainer:
    image: gymrpc
    depends_on:
      server:
        condition: service_healthy
    entrypoint: ["gymrpc-train"]
    command: ["--server=server:50051", "--env=CartPole-v1", "--agent=dqn", "--steps=50000",
              "--seed=1", "--progress=off", "--out=/runs/dqn_cart_pole", "--resume"]
    restart: on-failure
    volumes:
      - trainer-runs:/runs
    # The image's health check asks the local server, which a trainer container does not run.
    healthcheck:
      disable: true

volumes:
  trainer-runs:
  prometheus-data:
