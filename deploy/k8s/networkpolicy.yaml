# orientd accepts gRPC on 50051 only from pods labelled orient-client: "true" in this
# namespace, and opens no connection of its own (no egress at all). Needs a CNI that enforces
# NetworkPolicy (Calico, Cilium, ...). The kubelet's probes come from the node, which common
# CNIs allow. When metrics land (--metrics_listen, issue 8) add an ingress rule for the scraper.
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
  egress: []
