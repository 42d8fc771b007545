# syntax=docker/dockerfile:1
# Orient's container images, built from the repository root (the build context):
#
#   docker build -f docker/Dockerfile -t orient/orientd:dev .                       # the server
#   docker build -f docker/Dockerfile --target game-stream -t orient/game-stream:dev .  # sample
#
# Stages: `build` (the same scripts/install-deps.sh and CMake build as `make build`, without
# the tests), `game-stream` (the Python client package and its game-stream sample) and
# `orientd`, the default: a slim runtime with only the shared libraries, orientd and orient,
# as a non-root user. See docs/deploy.md. tests/deploy checks this file (no Docker engine is
# needed for that).

ARG DEBIAN_IMAGE=debian:bookworm
ARG DEBIAN_SLIM_IMAGE=debian:bookworm-slim

# ---------------------------------------------------------------------------------------------
FROM ${DEBIAN_IMAGE} AS build
WORKDIR /src
# Only the package list first, so the layer of installed packages is reused across edits.
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh --build && rm -rf /var/lib/apt/lists/*
# The sources the build needs; tests/ and bench/ are left out (BUILD_TESTING=OFF, and the top
# CMakeLists.txt adds bench/ only when it exists).
COPY CMakeLists.txt CMakeLists.txt
COPY cmake cmake
COPY base base
COPY core core
COPY proto proto
COPY server server
COPY client client
ARG JOBS=2
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=OFF \
 && cmake --build build -j "${JOBS}" \
 && strip --strip-debug build/bin/orientd build/bin/orient

# ---------------------------------------------------------------------------------------------
# The Python game-stream sample as a client of orientd (docker/compose.yaml runs it).
FROM ${DEBIAN_SLIM_IMAGE} AS game-stream
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh --python-runtime && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
RUN groupadd --system --gid 10001 orient \
 && useradd --system --uid 10001 --gid orient --no-create-home --home-dir /nonexistent \
      --shell /usr/sbin/nologin orient
COPY --from=build /src/build/python /opt/orient/python
COPY client/python/examples/game_stream.py /opt/orient/examples/game_stream.py
ENV PYTHONPATH=/opt/orient/python
USER 10001:10001
WORKDIR /tmp
ENTRYPOINT ["/usr/bin/python3", "/opt/orient/examples/game_stream.py"]
CMD ["--server=orientd:50051", "--output="]

# ---------------------------------------------------------------------------------------------
# The server. Last, so that a plain `docker build` produces it.
FROM ${DEBIAN_SLIM_IMAGE} AS orientd
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh --runtime && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
# A fixed numeric uid/gid, so that Kubernetes' runAsNonRoot can verify it (deploy/k8s).
RUN groupadd --system --gid 10001 orient \
 && useradd --system --uid 10001 --gid orient --no-create-home --home-dir /nonexistent \
      --shell /usr/sbin/nologin orient
COPY --from=build /src/build/bin/orientd /src/build/bin/orient /usr/local/bin/
USER 10001:10001
# gRPC, and Prometheus metrics (GET /metrics, --metrics_listen).
EXPOSE 50051 9464
# gRPC health through the CLI: exit 0 only when orientd answers SERVING (NOT_SERVING during a
# graceful shutdown, so the container turns unhealthy while it drains).
HEALTHCHECK --interval=10s --timeout=5s --start-period=5s --retries=3 \
  CMD ["orient", "health", "--server=127.0.0.1:50051", "--timeout=3s"]
# SIGTERM (docker stop, Kubernetes) is orientd's graceful shutdown: health NOT_SERVING, open
# streams served for --shutdown_grace (default 10s), exit 0. `docker stop -t 20` leaves room.
STOPSIGNAL SIGTERM
ENTRYPOINT ["orientd"]
CMD ["--listen=0.0.0.0:50051", "--metrics_listen=0.0.0.0:9464"]
