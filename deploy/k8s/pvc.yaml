# The SQLite job and model store. ReadWriteOnce: one server owns it.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: roboemu-store
  labels:
    app.kubernetes.io/name: roboemu
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests:
      storage: 5Gi
