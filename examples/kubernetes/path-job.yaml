# A sequence rendered by a Kubernetes Indexed Job: one pod per shard, all
# writing into one ReadWriteMany volume (docs/scale-out.md). Kubernetes sets
# JOB_COMPLETION_INDEX in each pod, and --shard=auto/8 reads it. Copy this
# file, set the image, the input and the output, then:
#
#   kubectl apply -f path-job.yaml
#   kubectl wait --for=condition=complete job/pbpr-path --timeout=4h
#   kubectl logs -l job-name=pbpr-path --prefix --tail=20
#
# A pod that fails or is evicted is retried with the same index, and the
# --resume in its arguments makes it render only the frames it had not
# finished. The same arguments as examples/slurm/path.sbatch give the same
# frames, on the same image and kind of node.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: pbpr-out
spec:
  accessModes: [ReadWriteMany]        # every pod mounts it: NFS, CephFS, EFS, Filestore, ...
  storageClassName: nfs-client        # whichever RWX class the cluster has
  resources:
    requests:
      storage: 20Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: pbpr-path
spec:
  completionMode: Indexed             # pod i gets JOB_COMPLETION_INDEX=i
  completions: 8                      # = M in --shard=auto/8, one pod per shard
  parallelism: 8                      # how many shards render at once
  backoffLimit: 16
  # backoffLimitPerIndex: 2           # Kubernetes >= 1.29: retries counted per shard
  podFailurePolicy:
    rules:
      - action: FailJob               # a usage error (exit 2) will not fix itself on retry
        onExitCodes:
          containerName: render
          operator: In
          values: [2]
      - action: Ignore                # evicted or preempted: retry without counting
        onPodConditions:
          - type: DisruptionTarget
  template:
    spec:
      restartPolicy: Never            # required by podFailurePolicy
      terminationGracePeriodSeconds: 120   # SIGTERM, then this long to finish the frame in hand
      containers:
        - name: render
          image: registry.example.com/pbpr:0.1   # built as in docs/scale-out.md, "A container image"
          # The sequence and its frame count: the two arguments after pbpr-batch.
          args:
            - pbpr-batch
            - path
            - --camera-path=/out/bunny.json   # pbpr-batch paths ... -o, or saved from pbpr-viewer
            - --frames=360
            - /data/bunny_scans/bun.conf
            - --output=/out/bunny
            - --width=1024
            - --height=1024
            - --style=default
            - --seed=1
            - --shard=auto/8          # 8 = completions above
            - --resume
            - --quiet
          env:
            - name: PBPR_BACKEND      # the same GL context in every pod
              value: osmesa
            - name: LP_NUM_THREADS    # llvmpipe: the CPUs requested
              value: "4"
          resources:
            requests: {cpu: "4", memory: 4Gi}
            limits: {cpu: "4", memory: 8Gi}
          volumeMounts:
            - name: out
              mountPath: /out
            - name: data
              mountPath: /data
              readOnly: true
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: pbpr-out
        - name: data
          persistentVolumeClaim:
            claimName: pbpr-data      # the scans, prepared beforehand
            readOnly: true
