# The server runs --insecure in the cluster (see deployment.yaml): only
# pods labelled roboemu-client=true may reach its port.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: roboemu
  labels:
    app.kubernetes.io/name: roboemu
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/name: roboemu
  policyTypes: [Ingress]
  ingress:
    - from:
        - podSelector:
            matchLabels:
              roboemu-client: "true"
      ports:
        - port: 50051
          protocol: TCP
