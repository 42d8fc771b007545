# orientd and the Python game-stream sample as its client.
#
#   docker compose -f docker/compose.yaml up --build     # build both images, run the sample
#   docker compose -f docker/compose.yaml down
#
# The sample waits for orientd's health check (gRPC health through `orient health`, declared in
# docker/Dockerfile), streams 30 s of a Unity head-tracking path through it and exits.
# orientd stays up, published on the host's loopback only (plaintext, no token: see
# docs/reliability.md "Security" to turn TLS and tokens on), with its Prometheus metrics on
# 127.0.0.1:9464/metrics.
name: orient

services:
  orientd:
    image: orient/orientd:dev
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: orientd
    command: ["--listen=0.0.0.0:50051", "--metrics_listen=0.0.0.0:9464", "--shutdown_grace=10s"]
    ports:
      - "127.0.0.1:50051:50051"
      - "127.0.0.1:9464:9464"     # curl http://127.0.0.1:9464/metrics
    # Room for the graceful shutdown: --shutdown_grace plus orientd's 5 s backstop.
    stop_grace_period: 20s
    read_only: true
    cap_drop: [ALL]
    security_opt: ["no-new-privileges:true"]
    restart: unless-stopped

  game-stream:
    image: orient/game-stream:dev
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: game-stream
    # No plot (python3-matplotlib is not in the image): --output= turns it off.
    command: ["--server=orientd:50051", "--duration=30", "--output="]
    depends_on:
      orientd:
        condition: service_healthy
    read_only: true
    cap_drop: [ALL]
    security_opt: ["no-new-privileges:true"]
    restart: "no"
