# A doublet load-case campaign as a Kubernetes Indexed Job: 8 pods, each running the shard
# JOB_COMPLETION_INDEX/8 into a shared volume, then a merge Job (kubectl apply the second
# document after the first completes: `kubectl wait --for=condition=complete job/doublet-shards`).
# The scenario, scenarios/gust_campaign_100k.toml, is 100 000 gust cases writing one results
# table per shard (results.shard-i-of-8.csv / .arrow) and no case folders; the merge writes
# results.csv / .arrow, sweep_summary.json / .csv and the loads envelope.
# The image needs the doublet binary and the scenario; the volume claim `doublet-campaign` a
# ReadWriteMany storage class (NFS, CephFS, ...).
apiVersion: batch/v1
kind: Job
metadata:
  name: doublet-shards
spec:
  completions: 8
  parallelism: 8
  completionMode: Indexed
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: doublet:latest
          env:
            - name: SHARDS
              value: "8"
          command: ["/bin/sh", "-c"]
          args:
            - doublet run /scenarios/gust_campaign_100k.toml --out /data/campaign --shard "$JOB_COMPLETION_INDEX/$SHARDS"
          resources:
            requests: { cpu: "2", memory: 1Gi }
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: doublet-campaign }
---
apiVersion: batch/v1
kind: Job
metadata:
  name: doublet-merge
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: doublet:latest
          command: ["doublet", "sweep-summary", "/data/campaign"]
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: doublet-campaign }
