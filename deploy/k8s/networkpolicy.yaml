# orientd accepts gRPC on 50051 only from pods labelled orient-client: "true" in this
# namespace, its metrics on 9464 only from Prometheus (pods labelled
# app.kubernetes.io/name: prometheus in the namespace `monitoring`; change both to match your
# Prometheus), and opens no connection of its own (no egress at all). Needs a CNI that enforces
# NetworkPolicy (Calico, Cilium, ...). The kubelet's probes come from the node, which common
# CNIs allow.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: orientd
  labels:
    app.kubernetes.io/name: orientd
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/name: orientd
  policyTypes: [Ingress, Egress]
  ingress:
    - from:
        - podSelector:
            matchLabels:
              orient-client: "true"
        # Clients in other namespaces: add a namespaceSelector (with its own podSelector).
      ports:
        - protocol: TCP
          port: 50051
    - from:
        - namespaceSelector:
            matchLabels:
              kubernetes.io/metadata.name: monitoring
          podSelector:
            matchLabels:
              app.kubernetes.io/name: prometheus
      ports:
        - protocol: TCP
          port: 9464
  egress: []
