# PostgreSQL 15 for the replicas: one instance, its data on a volume.
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: roboemu-postgres
  labels:
    app.kubernetes.io/name: roboemu-postgres
spec:
  serviceName: roboemu-postgres
  replicas: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: roboemu-postgres
  template:
    metadata:
      labels:
        app.kubernetes.io/name: roboemu-postgres
    spec:
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 999
        runAsGroup: 999
        fsGroup: 999
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: postgres
          image: postgres:15-bookworm
          imagePullPolicy: IfNotPresent
          env:
            - name: POSTGRES_USER
              value: roboemu
            - name: POSTGRES_DB
              value: roboemu
            - name: POSTGRES_PASSWORD
              valueFrom:
                secretKeyRef:
                  name: roboemu-db
                  key: password
            - name: PGDATA
              value: /var/lib/postgresql/data/pgdata
          ports:
            - name: postgres
              containerPort: 5432
              protocol: TCP
          readinessProbe:
            exec:
              command: ["pg_isready", "-U", "roboemu", "-d", "roboemu"]
            periodSeconds: 10
          livenessProbe:
            exec:
              command: ["pg_isready", "-U", "roboemu", "-d", "roboemu"]
            initialDelaySeconds: 30
            periodSeconds: 20
          resources:
            requests:
              cpu: "1"
              memory: 512Mi
          securityContext:
            allowPrivilegeEscalation: false
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: data
              mountPath: /var/lib/postgresql/data
  volumeClaimTemplates:
    - metadata:
        name: data
      spec:
        accessModes: [ReadWriteOnce]
        resources:
          requests:
            storage: 10Gi
---
apiVersion: v1
kind: Service
metadata:
  name: roboemu-postgres
  labels:
    app.kubernetes.io/name: roboemu-postgres
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: roboemu-postgres
  ports:
    - name: postgres
      port: 5432
      targetPort: postgres
