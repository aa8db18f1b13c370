apiVersion: apps/v1
kind: Deployment
metadata:
  name: roboemu
  labels:
    app.kubernetes.io/name: roboemu
spec:
  # One writer of the SQLite store: never two pods at once, even during a
  # rollout.
  replicas: 1
  strategy:
    type: Recreate
  selector:
    matchLabels:
      app.kubernetes.io/name: roboemu
  template:
    metadata:
      labels:
        app.kubernetes.io/name: roboemu
    spec:
      # Longer than --shutdown-seconds: running jobs reach a checkpoint and
      # are stored INTERRUPTED (resumable), queued ones stay queued.
      terminationGracePeriodSeconds: 30
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: roboemu-server
          image: roboemu:latest
          imagePullPolicy: IfNotPresent
          # The kubelet's grpc: probes speak plaintext only (they cannot do
          # TLS), so in the cluster the port is plaintext: --insecure is
          # deliberate. Transport security and access control come from the
          # cluster: the Service is ClusterIP only, networkpolicy.yaml admits
          # only pods labelled roboemu-client=true, and a mesh (mTLS) can
          # wrap it. To serve TLS and a token instead, drop --insecure, add
          # --tls-cert/--tls-key/--token-file from Secrets and replace the
          # probes by exec probes running `roboemu health --tls-ca ...`.
          args:
            - --listen=0.0.0.0:50051
            - --db=/var/lib/roboemu/roboemu.db
            - --insecure
            - --max-running-jobs=2
            - --max-queued-jobs=64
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
          volumeMounts:
            - name: store
              mountPath: /var/lib/roboemu
      volumes:
        - name: store
          persistentVolumeClaim:
            claimName: roboemu-store
