# lanemap on Kubernetes (deploy/README.md): the regions of one extract as an Indexed Job, one region
# per completion index, on a shared volume. Apply in order, waiting for each Job:
#   kubectl apply -f deploy/kubernetes/regions.yaml -l step=volume
#   kubectl apply -f deploy/kubernetes/regions.yaml -l step=plan   && kubectl wait --for=condition=complete job/lanemap-plan --timeout=6h
#   kubectl apply -f deploy/kubernetes/regions.yaml -l step=regions && kubectl wait --for=condition=complete job/lanemap-regions --timeout=24h
#   kubectl apply -f deploy/kubernetes/regions.yaml -l step=merge  && kubectl wait --for=condition=complete job/lanemap-merge --timeout=6h
# The input (/data/input.osm.pbf) is put on the volume beforehand; the map is /data/lanemap.sqlite.
# `completions` must equal the grid's cells (here 8x4 = 32). Memory per region from bench/scale.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: lanemap-data
  labels: {app: lanemap, step: volume}
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 500Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: lanemap-plan
  labels: {app: lanemap, step: plan}
spec:
  backoffLimit: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: plan
          image: lanemap:latest
          # --batch 4: osmium extract cuts four regions a pass (about 2.2 GB of id sets each).
          args: [plan, /data/input.osm.pbf, /data/run, --grid, "8x4", --margin-km, "5", --batch, "4"]
          resources:
            requests: {cpu: "2", memory: 12Gi}
            limits: {memory: 16Gi}
          volumeMounts: [{name: data, mountPath: /data}]
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: lanemap-data}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: lanemap-regions
  labels: {app: lanemap, step: regions}
spec:
  completionMode: Indexed
  completions: 32
  parallelism: 8
  backoffLimitPerIndex: 2
  maxFailedIndexes: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: region
          image: lanemap:latest
          command: [/bin/bash, -c]
          # JOB_COMPLETION_INDEX is set by Kubernetes for each pod of an Indexed Job.
          args: ["exec /opt/lanemap/deploy/regions.sh region /data/run \"$JOB_COMPLETION_INDEX\""]
          resources:
            requests: {cpu: "2", memory: 8Gi}
            limits: {memory: 12Gi}
          volumeMounts: [{name: data, mountPath: /data}]
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: lanemap-data}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: lanemap-merge
  labels: {app: lanemap, step: merge}
spec:
  backoffLimit: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: lanemap:latest
          args: [merge, /data/run, -o, /data/lanemap.sqlite, --overwrite]
          resources:
            requests: {cpu: "1", memory: 4Gi}
            limits: {memory: 8Gi}
          volumeMounts: [{name: data, mountPath: /data}]
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: lanemap-data}
