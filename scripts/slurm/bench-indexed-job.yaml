# Kubernetes Indexed Job: one shard of a symgrasp run per completion index, writing to a shared
# volume (PVC symgrasp-results). Then the merge (bench-merge-job.yaml):
#   kubectl apply -f scripts/slurm/bench-indexed-job.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/symgrasp-shards
#   kubectl apply -f scripts/slurm/bench-merge-job.yaml
# The image is the project built on Debian 12 (scripts/setup + scripts/build), tagged symgrasp:latest.
# Shard K of N is --shard $((JOB_COMPLETION_INDEX + 1))/N; keep N = completions below.
apiVersion: batch/v1
kind: Job
metadata:
  name: symgrasp-shards
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 16          # a pod that dies is retried and resumes from its shard's journal
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: bench
          image: symgrasp:latest
          workingDir: /symgrasp
          command: ["/bin/bash", "-c"]
          args:
            - >-
              k=$((JOB_COMPLETION_INDEX + 1));
              exec build/bin/bench run --config benchmarks/table2.yaml --shard "$k/8" --threads 0
              --resume --out /results/table2/shard-$k
          resources:
            requests: {cpu: "4", memory: 4Gi}
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: symgrasp-results}
