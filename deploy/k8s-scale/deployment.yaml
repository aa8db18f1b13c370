apiVersion: apps/v1
kind: Deployment
metadata:
  name: roboemu
  labels:
    app.kubernetes.io/name: roboemu
spec:
  # Any number: every replica claims jobs from the shared PostgreSQL queue
  # and answers every RPC. Rolling updates are safe: a replica that stops
  # hands its running jobs back to the queue.
  replicas: 3
  strategy:
    type: RollingUpdate
  selector:
    matchLabels:
      app.kubernetes.io/name: roboemu
  template:
    metadata:
      labels:
        app.kubernetes.io/name: roboemu
    spec:
      terminationGracePeriodSeconds: 30
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: roboemu-server
          image: roboemu:latest
          imagePullPolicy: IfNotPresent
          env:
            # The store URL from the Secret; the pod's name as replica id.
            - name: ROBOEMU_DB_URL
              valueFrom:
                secretKeyRef:
                  name: roboemu-db
                  key: url
            - name: POD_NAME
              valueFrom:
                fieldRef:
                  fieldPath: metadata.name
          # --insecure: the kubelet's grpc: probes speak plaintext only (see
          # deploy/k8s/deployment.yaml for the TLS alternative).
          args:
            - --listen=0.0.0.0:50051
            - --db=$(ROBOEMU_DB_URL)
            - --replica-id=$(POD_NAME)
            - --insecure
            - --max-running-jobs=2
            - --max-queued-jobs=256
            - --lease-seconds=15
            - --heartbeat-seconds=3
            - --shutdown-seconds=20
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
          readinessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 5
          livenessProbe:
            grpc:
              port: 50051
            initialDelaySeconds: 10
            periodSeconds: 20
            timeoutSeconds: 5
            failureThreshold: 3
          resources:
            requests:
              cpu: "1"
              memory: 512Mi
            limits:
              memory: 2Gi
          securityContext:
            runAsNonRoot: true
            runAsUser: 10001
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
