# Kubernetes Job: merges the shards bench-indexed-job.yaml wrote into one run (apply after it completed).
apiVersion: batch/v1
kind: Job
metadata:
  name: symgrasp-merge
spec:
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: merge
          image: symgrasp:latest
          workingDir: /symgrasp
          command: ["/bin/bash", "-c"]
          args:
            - exec build/bin/bench merge /results/table2/shard-{1..8} --out /results/table2/merged
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: symgrasp-results}
