# The eelab front end (issue 15): REST, dashboard and streams on the shared database, with the
# runs done by workers (--workers 0; deploy/k8s/workers.yaml). Several replicas may share the
# database; a paced live session stays on the replica that created it, so keep 1 replica unless
# the ingress has session affinity. The bearer token must not cross a network in clear text, and
# the pod network is one: eelab serves HTTPS and WSS itself (--tls-cert/--tls-key from the
# kubernetes.io/tls Secret eelab-tls, deploy/k8s/secret.example.yaml); without them it refuses to
# start on 0.0.0.0 with a token. An Ingress in front then talks HTTPS to the Service (e.g.
# ingress-nginx: nginx.ingress.kubernetes.io/backend-protocol: HTTPS). /metrics is scraped by
# Prometheus over HTTPS (deploy/prometheus/prometheus.yml; the annotations below for
# annotation-based discovery). The probes use HTTPS too (the kubelet does not verify the
# certificate).
apiVersion: v1
kind: Service
metadata:
  name: eelab
  labels: {app.kubernetes.io/name: eelab}
spec:
  selector: {app.kubernetes.io/name: eelab}
  ports:
    - {name: https, port: 8080, targetPort: https}
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: eelab
  labels: {app.kubernetes.io/name: eelab}
spec:
  replicas: 1
  selector:
    matchLabels: {app.kubernetes.io/name: eelab}
  template:
    metadata:
      labels: {app.kubernetes.io/name: eelab}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/scheme: https
        prometheus.io/path: /metrics
    spec:
      containers:
        - name: eelab
          image: eelab:latest  # docker/Dockerfile
          args: [serve, --host, 0.0.0.0, --port, "8080", --workers, "0", --web-root, /usr/local/share/eelab/web,
                 --auth-token-file, /run/secrets/eelab-token/token, --allowed-hosts, "eelab,eelab.lab.example",
                 --tls-cert, /run/secrets/eelab-tls/tls.crt, --tls-key, /run/secrets/eelab-tls/tls.key]
          env:
            - name: EELAB_DB
              valueFrom: {secretKeyRef: {name: eelab-db, key: url}}
            - name: PGPASSWORD
              valueFrom: {secretKeyRef: {name: eelab-db, key: password}}
          ports:
            - {name: https, containerPort: 8080}
          readinessProbe:
            httpGet: {path: /api/v1/health, port: https, scheme: HTTPS}
            periodSeconds: 5
          livenessProbe:
            httpGet: {path: /api/v1/health, port: https, scheme: HTTPS}
            periodSeconds: 20
            failureThreshold: 3
          resources:
            requests: {cpu: 500m, memory: 256Mi}
            limits: {memory: 1Gi}
          volumeMounts:
            - {name: token, mountPath: /run/secrets/eelab-token, readOnly: true}
            - {name: tls, mountPath: /run/secrets/eelab-tls, readOnly: true}
      volumes:
        - name: token
          secret: {secretName: eelab-token}
        - name: tls
          secret: {secretName: eelab-tls}
