# kubectl apply -k deploy/k8s        (into the current namespace; -n NAME or `namespace:` below)
# Set the image you pushed with `images:` (or `kustomize edit set image`). See docs/deploy.md.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
labels:
  - pairs:
      app.kubernetes.io/part-of: orient
    includeSelectors: false
resources:
  - deployment.yaml
  - service.yaml
  - hpa.yaml
  - pdb.yaml
  - networkpolicy.yaml
# secrets.example.yaml is not listed: create the real Secrets with kubectl (docs/deploy.md).
images:
  - name: orient/orientd
    newTag: dev
