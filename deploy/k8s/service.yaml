# Headless: no virtual IP, no kube-proxy connection balancing. The Service's DNS name returns
# one A record per ready pod, so a gRPC client with dns:/// and round_robin connects to every
# pod and spreads its calls across them (docs/deploy.md). A ClusterIP Service would pin each
# client's single HTTP/2 connection, and so all of its calls, to one pod.
apiVersion: v1
kind: Service
metadata:
  name: orientd
  labels:
    app.kubernetes.io/name: orientd
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: orientd
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: kubernetes.io/h2c
    # For a ServiceMonitor (Prometheus Operator); clients use only grpc.
    - name: metrics
      port: 9464
      targetPort: metrics
      protocol: TCP
