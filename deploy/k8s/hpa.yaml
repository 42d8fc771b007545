# Scales on CPU: the conversions are CPU-bound and orientd holds no state. Needs the metrics
# server (metrics.k8s.io). New pods take new connections only: open streams stay where they are.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: orientd
  labels:
    app.kubernetes.io/name: orientd
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: orientd
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70     # of the 1-CPU request
  behavior:
    scaleUp:
      stabilizationWindowSeconds: 0
      policies:
        - type: Pods
          value: 2
          periodSeconds: 30
    scaleDown:
      # Slow down: every pod removed ends its streams (after the grace period) and the clients
      # must reconnect.
      stabilizationWindowSeconds: 300
      policies:
        - type: Pods
          value: 1
          periodSeconds: 60
