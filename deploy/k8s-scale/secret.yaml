# The store URL and the database password. Replace both before applying
# (kubectl create secret generic ... --dry-run=client -o yaml is handy); for
# an external database, url names it and postgres.yaml can go.
apiVersion: v1
kind: Secret
metadata:
  name: roboemu-db
  labels:
    app.kubernetes.io/name: roboemu
type: Opaque
stringData:
  password: change-me
  url: postgresql://roboemu:change-me@roboemu-postgres:5432/roboemu
