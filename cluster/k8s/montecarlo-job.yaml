# A helinav Monte Carlo batch as a Kubernetes Indexed Job (docs/cluster.md).
#
# Each of the 4 pods runs one shard: `--shard auto/4` takes K = JOB_COMPLETION_INDEX + 1 (the
# index Kubernetes gives an Indexed Job's pod, 0-based). Every pod writes
# /runs/sweep/shard-K-of-4.json on the shared volume; the second Job waits until the four
# files are there and merges them into /runs/sweep/summary.json (`kubectl logs job/helinav-mc-merge`).
# Keep `completions`, `parallelism` and the `/4` of `--shard auto/4` equal.
#
# The image holds the helinav binary on PATH and the scenarios in /scenarios (docs/cluster.md
# has a three-line Dockerfile). The volume must be ReadWriteMany (NFS, CephFS, ...).
#
#   kubectl apply -f cluster/k8s/montecarlo-job.yaml
#   kubectl wait --for=condition=complete job/helinav-mc-merge --timeout=1h
#   kubectl logs job/helinav-mc-merge
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: helinav-runs
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 1Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: helinav-mc
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: helinav:latest
          command: ["helinav", "montecarlo", "/scenarios/curve.toml", "--runs", "50",
                    "--sensor", "ideal", "--set", "disturbance.scale=0,1,2,4",
                    "--shard", "auto/4", "--out", "/runs/sweep"]
          env:
            - name: RAYON_NUM_THREADS
              value: "1"
          resources:
            requests:
              cpu: "1"
          volumeMounts:
            - name: runs
              mountPath: /runs
      volumes:
        - name: runs
          persistentVolumeClaim:
            claimName: helinav-runs
---
apiVersion: batch/v1
kind: Job
metadata:
  name: helinav-mc-merge
spec:
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: helinav:latest
          command: ["sh", "-c", "until [ $(ls /runs/sweep/shard-*-of-4.json 2>/dev/null | wc -l) -eq 4 ]; do sleep 5; done; helinav merge /runs/sweep --json | tee /runs/sweep/summary.json"]
          volumeMounts:
            - name: runs
              mountPath: /runs
      volumes:
        - name: runs
          persistentVolumeClaim:
            claimName: helinav-runs
