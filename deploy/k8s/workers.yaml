# eelab workers (issue 15): they claim queued runs and sweep points from the shared database
# (SELECT ... FOR UPDATE SKIP LOCKED) and talk to nothing else. Two forms:
#   - eelab-workers, a Deployment: a standing pool (scale it with the queue depth, e.g. from the
#     eelab_runs_queued gauge of /metrics);
#   - eelab-sweep-workers, an Indexed Job: N workers for one big sweep, each exiting once the
#     queue has been empty for 60 s (as deploy/slurm/eelab-workers.sbatch does on Slurm).
#     kubectl create -f deploy/k8s/workers.yaml  (edit parallelism/completions first)
apiVersion: apps/v1
kind: Deployment
metadata:
  name: eelab-workers
  labels: {app.kubernetes.io/name: eelab-workers}
spec:
  replicas: 2
  selector:
    matchLabels: {app.kubernetes.io/name: eelab-workers}
  template:
    metadata:
      labels: {app.kubernetes.io/name: eelab-workers}
    spec:
      terminationGracePeriodSeconds: 120  # on SIGTERM a worker claims nothing new and finishes and stores its runs
      containers:
        - name: worker
          image: eelab:latest
          args: [worker, --jobs, "2"]
          env:
            - name: EELAB_DB
              valueFrom: {secretKeyRef: {name: eelab-db, key: url}}
            - name: PGPASSWORD
              valueFrom: {secretKeyRef: {name: eelab-db, key: password}}
          resources:
            requests: {cpu: "2", memory: 256Mi}
            limits: {memory: 1Gi}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: eelab-sweep-workers
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 8
  template:
    metadata:
      labels: {app.kubernetes.io/name: eelab-sweep-workers}
    spec:
      restartPolicy: OnFailure
      containers:
        - name: worker
          image: eelab:latest
          args: [worker, --jobs, "2", --exit-when-idle, "60"]
          env:
            - name: EELAB_DB
              valueFrom: {secretKeyRef: {name: eelab-db, key: url}}
            - name: PGPASSWORD
              valueFrom: {secretKeyRef: {name: eelab-db, key: password}}
          resources:
            requests: {cpu: "2", memory: 256Mi}
            limits: {memory: 1Gi}
