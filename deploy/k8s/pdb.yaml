# Node drains and cluster upgrades take orientd pods down one at a time.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: orientd
  labels:
    app.kubernetes.io/name: orientd
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: orientd
