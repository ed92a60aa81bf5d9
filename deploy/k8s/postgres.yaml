# PostgreSQL for a lab's shared eelab database (issue 15), as a one-replica StatefulSet with its
# own volume. A lab with a managed PostgreSQL skips this file and puts that server's URL in the
# eelab-db Secret (deploy/k8s/secret.example.yaml). Linted by tests/deploy/manifests.test.mjs.
apiVersion: v1
kind: Service
metadata:
  name: eelab-postgres
  labels: {app.kubernetes.io/name: eelab-postgres}
spec:
  clusterIP: None
  selector: {app.kubernetes.io/name: eelab-postgres}
  ports:
    - {name: postgres, port: 5432, targetPort: 5432}
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: eelab-postgres
spec:
  serviceName: eelab-postgres
  replicas: 1
  selector:
    matchLabels: {app.kubernetes.io/name: eelab-postgres}
  template:
    metadata:
      labels: {app.kubernetes.io/name: eelab-postgres}
    spec:
      containers:
        - name: postgres
          image: postgres:15
          env:
            - {name: POSTGRES_USER, value: eelab}
            - {name: POSTGRES_DB, value: eelab}
            - name: POSTGRES_PASSWORD
              valueFrom: {secretKeyRef: {name: eelab-db, key: password}}
            - {name: PGDATA, value: /var/lib/postgresql/data/pgdata}
          ports:
            - {name: postgres, containerPort: 5432}
          readinessProbe:
            exec: {command: [pg_isready, -U, eelab, -d, eelab]}
            periodSeconds: 5
          volumeMounts:
            - {name: data, mountPath: /var/lib/postgresql/data}
  volumeClaimTemplates:
    - metadata: {name: data}
      spec:
        accessModes: [ReadWriteOnce]
        resources: {requests: {storage: 20Gi}}
