# gymrpc-server in a container. Build from the repository's root:
#   docker build -f docker/Dockerfile -t gymrpc .
#   docker run --rm -p 127.0.0.1:50051:50051 gymrpc [more gymrpc-server flags]
#
# The build stage runs the same scripts as CI (scripts/setup, scripts/build); the runtime stage
# holds only the programs and the libraries they link (scripts/setup --runtime), and runs the
# server as an unprivileged user. Inside the container the server listens on all interfaces,
# which only the container's own network reaches; publish the port to choose who else does.

FROM debian:bookworm AS build
WORKDIR /src
COPY . .
RUN scripts/setup \
    && GYMRPC_BUILD_DIR=/src/build scripts/build --target gymrpc-server gymrpc-train \
       gymrpc-health-check

FROM debian:bookworm-slim AS runtime
COPY scripts/setup /usr/local/share/gymrpc/setup
RUN /usr/local/share/gymrpc/setup --runtime \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --system --uid 10001 --no-create-home --shell /usr/sbin/nologin gymrpc
COPY --from=build /src/build/server/gymrpc-server /src/build/client_cpp/gymrpc-health-check \
     /src/build/rl/gymrpc-train /usr/local/bin/
USER gymrpc
# 9464: the metrics, when the flags add --metrics_address=0.0.0.0:9464 (compose, Kubernetes).
EXPOSE 50051 9464
HEALTHCHECK --interval=10s --timeout=5s --start-period=5s --retries=3 \
    CMD ["gymrpc-health-check", "--target=127.0.0.1:50051"]
# SIGTERM (docker stop) drains: calls in flight finish, then the server exits 0. Give it the
# time: `docker stop --time` (or compose's stop_grace_period) above --shutdown_grace_seconds.
STOPSIGNAL SIGTERM
ENTRYPOINT ["gymrpc-server", "--host=0.0.0.0", "--port=50051"]
