# A fleet of gymrpc-servers on Kubernetes: a StatefulSet, so each server has a stable name
# (gymrpc-server-0, gymrpc-server-1, ...), and a headless Service, so each is reachable by
# that name (gymrpc-server-0.gymrpc-server.<namespace>.svc:50051) and a trainer can spread
# its copies over all of them (RemoteVectorEnv with several targets). Every call needs a
# token from the gymrpc-tokens Secret:
#   kubectl create secret generic gymrpc-tokens --from-file=tokens=./tokens
#   kubectl apply -f docker/k8s/gymrpc-server.yaml
# The image is docker/Dockerfile's, pushed where the cluster pulls from. Each pod serves
# Prometheus metrics on its port "metrics" (9464, /metrics), announced by the prometheus.io/*
# annotations that Prometheus' Kubernetes pod discovery is commonly configured to follow (with
# the Prometheus Operator, a PodMonitor on the port named metrics does the same).
apiVersion: v1
kind: Service
metadata:
  name: gymrpc-server
  labels:
    app: gymrpc-server
spec:
  clusterIP: None  # Headless: a DNS name per server, no load balancing in between.
  selector:
    app: gymrpc-server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
    - name: metrics
      port: 9464
      targetPort: metrics
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: gymrpc-server
spec:
  serviceName: gymrpc-server
  replicas: 4
  # Servers hold no shared state: start and replace them all at once.
  podManagementPolicy: Parallel
  selector:
    matchLabels:
      app: gymrpc-server
  template:
    metadata:
      labels:
        app: gymrpc-server
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      # SIGTERM drains (calls in flight finish) within --drain_seconds + --shutdown_grace_seconds.
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: gymrpc-server
          image: gymrpc:latest
          args: ["--auth_token_file=/etc/gymrpc/tokens", "--max_envs=1024",
                 "--max_envs_per_client=256", "--idle_timeout_seconds=600",
                 "--metrics_address=0.0.0.0:9464"]
          ports:
            - name: grpc
              containerPort: 50051
            # Prometheus' scrapes; metrics carry environment ids and token numbers, no tokens.
            - name: metrics
              containerPort: 9464
          # The server's gRPC health service; it says NOT_SERVING from the start of a drain,
          # so a terminating pod stops getting new trainers. Health checks need no token.
          readinessProbe:
            grpc:
              port: 50051
            periodSeconds: 5
          livenessProbe:
            grpc:
              port: 50051
            initialDelaySeconds: 5
            periodSeconds: 10
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              memory: 4Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: tokens
              mountPath: /etc/gymrpc
              readOnly: true
      volumes:
        - name: tokens
          secret:
            secretName: gymrpc-tokens
