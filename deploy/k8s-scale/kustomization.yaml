# kubectl apply -k deploy/k8s-scale
# N roboemu-server replicas on one PostgreSQL database. Either keep
# postgres.yaml (a single-instance StatefulSet with its volume) or delete it
# from the list below and point secret.yaml's url at your own database.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - secret.yaml
  - postgres.yaml
  - deployment.yaml
  - service.yaml
  - networkpolicy.yaml
