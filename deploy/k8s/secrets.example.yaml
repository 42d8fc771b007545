# The shape of the two Secrets deployment.yaml mounts, for orientd's --tls_cert/--tls_key
# (orient-tls) and --auth_token_file (orient-auth: one token a line, '#' comments ignored).
# Not in kustomization.yaml and not to be applied as is: create the real ones from your files,
# e.g.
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
