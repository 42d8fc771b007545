# orientd: stateless, so any number of identical replicas behind the headless Service
# (service.yaml). The HorizontalPodAutoscaler (hpa.yaml) owns the replica count.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: orientd
  labels:
    app.kubernetes.io/name: orientd
spec:
  # No `replicas:` — the HPA sets it (minReplicas 2); a fixed value here would fight it on
  # every `kubectl apply`.
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: orientd
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: orientd
      # For a Prometheus that discovers pods by annotation (the common kubernetes-pods scrape
      # job); with the Prometheus Operator, use a PodMonitor on the `metrics` port instead.
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      # SIGTERM starts orientd's graceful shutdown: health NOT_SERVING, new calls still taken for
      # --shutdown_delay (2s), then none; open streams served until --shutdown_grace (10s, the
      # delay included) is over, then ended with UNAVAILABLE; exit 0. orientd's
      # own backstop cancels what is left 5 s after that. So: preStop sleep (5) + grace (10) +
      # backstop (5) = 20 s, plus 10 s of margin before the kubelet sends SIGKILL.
      # tests/deploy checks this sum against the args and `orientd --helpfull`.
      terminationGracePeriodSeconds: 30
      automountServiceAccountToken: false
      enableServiceLinks: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001      # the image's `orient` user (docker/Dockerfile USER 10001:10001)
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: orientd
      containers:
        - name: orientd
          image: orient/orientd:dev
          imagePullPolicy: IfNotPresent
          args:
            - --listen=0.0.0.0:50051
            # Prometheus metrics, GET /metrics (docs/deploy.md lists them).
            - --metrics_listen=0.0.0.0:9464
            - --shutdown_grace=10s
            # The first 2 s of the grace: NOT_SERVING but still accepting calls, so that
            # clients balancing with health checks (orient --lb=round_robin) leave first.
            - --shutdown_delay=2s
            # One conversion thread per CPU of the limit: orientd's default (0 = one per CPU)
            # would count the node's CPUs, not the container's.
            - --worker_threads=$(ORIENT_WORKER_THREADS)
            # Security (docs/reliability.md "Security"). Off by default: the pod then serves
            # plaintext on the pod network (orientd logs a loud warning) and relies on the
            # NetworkPolicy. To turn a part on, uncomment its args and set its volume below to
            # `optional: false` (a missing Secret then holds the pod in ContainerCreating
            # instead of orientd exiting 2 at start).
            # Bearer tokens: the gRPC probes below keep working (health needs no token).
            # - --auth_token_file=/etc/orient/auth/token
            # TLS: the kubelet's gRPC probes speak plaintext only, so with TLS replace them by
            # exec probes, e.g. ["orient", "health", "--server=127.0.0.1:50051",
            # "--tls_ca=/etc/orient/tls/ca.crt", "--tls_server_name=NAME-IN-THE-CERT"]
            # (ca.crt: the issuing CA, as cert-manager writes it into the Secret). Mutual TLS
            # adds --tls_client_ca=FILE, and then the probe needs a client certificate too.
            # - --tls_cert=/etc/orient/tls/tls.crt
            # - --tls_key=/etc/orient/tls/tls.key
          env:
            - name: ORIENT_WORKER_THREADS
              valueFrom:
                resourceFieldRef:
                  containerName: orientd
                  resource: limits.cpu
                  divisor: "1"      # rounded up to whole CPUs
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: metrics
              containerPort: 9464
              protocol: TCP
          # Kubernetes' native gRPC probes (grpc.health.v1, Kubernetes >= 1.24 beta, GA 1.27),
          # served by orientd itself; no probe binary is needed in the image.
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 1
            failureThreshold: 30
          readinessProbe:
            grpc:
              port: 50051
              service: orient.v1.OrientService
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 1     # out of the Service's DNS as soon as it drains
            successThreshold: 1
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          lifecycle:
            # Leaves time for the endpoint removal to reach DNS and the clients before orientd
            # stops taking new calls. /bin/sleep is in the image (bookworm-slim coreutils).
            preStop:
              exec:
                command: ["/bin/sleep", "5"]
          resources:
            requests:
              cpu: "1"
              memory: 128Mi
            limits:
              cpu: "2"
              memory: 512Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            privileged: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            # TLS and token Secrets, mounted as files for orientd's --tls_cert, --tls_key and
            # --auth_token_file (commented out above). `optional: true` below while those
            # args are off: the pod starts without the Secrets.
            - name: tls
              mountPath: /etc/orient/tls
              readOnly: true
            - name: auth
              mountPath: /etc/orient/auth
              readOnly: true
      volumes:
        - name: tls
          secret:
            secretName: orient-tls       # kubernetes.io/tls: tls.crt, tls.key
            optional: true
            defaultMode: 0440
        - name: auth
          secret:
            secretName: orient-auth      # key `token`
            optional: true
            defaultMode: 0440
