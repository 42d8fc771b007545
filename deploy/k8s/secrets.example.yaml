# The shape of the two Secrets deployment.yaml mounts (optional today; orientd reads them once
# its TLS and token flags land, issue 7). Not in kustomization.yaml and not to be applied as is:
# create the real ones from your files, e.g.
#   kubectl create secret tls orient-tls --cert=server.crt --key=server.key
#   kubectl create secret generic orient-auth --from-file=token=./orient-token
apiVersion: v1
kind: Secret
metadata:
  name: orient-tls
type: kubernetes.io/tls
data:
  tls.crt: ""   # base64 PEM certificate chain
  tls.key: ""   # base64 PEM private key
---
apiVersion: v1
kind: Secret
metadata:
  name: orient-auth
type: Opaque
stringData:
  token: "REPLACE-ME"   # the bearer token clients must send
