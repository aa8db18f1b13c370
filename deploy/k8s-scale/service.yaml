apiVersion: v1
kind: Service
metadata:
  name: roboemu
  labels:
    app.kubernetes.io/name: roboemu
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: roboemu
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
