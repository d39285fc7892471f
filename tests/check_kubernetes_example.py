#!/usr/bin/env python3
"""Checks the shipped Kubernetes Job against the shipped Slurm script
(ctest kubernetes_example):

    check_kubernetes_example.py JOB_YAML SBATCH_SCRIPT

JOB_YAML (examples/kubernetes/path-job.yaml) must be an Indexed Job whose
completions are the M of its --shard=auto/M, that never restarts a pod in
place, and whose pods mount a ReadWriteMany claim of the same file at the
folder they write. Its container's arguments and PBPR_BACKEND must be the
pbpr-batch command and backend SBATCH_SCRIPT (examples/slurm/path.sbatch, run by ctest slurm on a
real Slurm) runs with its defaults, so that the two give the same frames:
the script is run with `srun` replaced by a function that prints its
arguments, and both lists are compared with `--name=value` split in two,
`-o` read as `--output`, and absolute paths (the mounts differ) reduced to
their last part. Exits 77 without Python's yaml module.
"""

import os
import re
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True
try:
    import yaml
except ImportError:
    print("SKIP: Python's yaml module is not installed (Debian: python3-yaml)")
    sys.exit(77)


def normalized(args):
    tokens = []
    for arg in args:
        if arg.startswith("--") and "=" in arg:
            tokens += arg.split("=", 1)
        else:
            tokens.append("--output" if arg == "-o" else arg)
    return [os.path.basename(t.rstrip("/")) if t.startswith("/") else t for t in tokens]


def sbatch_command(script):
    """The GL backend and the arguments of the script's srun, with its defaults."""
    with tempfile.TemporaryDirectory() as out:
        env = {k: v for k, v in os.environ.items()
               if not k.startswith(("RENDER_", "SLURM_", "PBPR_"))}
        env["RENDER_OUT"] = os.path.join(out, "bunny")  # its mkdir, kept out of /shared
        run = subprocess.run(
            ["bash", "-c",
             'srun() { printf "%s\\n" "$PBPR_BACKEND" "$@"; }; export -f srun; bash "$1"', "bash",
             script], env=env, capture_output=True, text=True, check=False)
        if run.returncode != 0:
            sys.exit(f"{script}: exited {run.returncode}: {run.stderr.strip()}")
        lines = run.stdout.splitlines()
        return lines[0], lines[1:]


def check_job(path, docs):
    claims = {d["metadata"]["name"]: d for d in docs if d.get("kind") == "PersistentVolumeClaim"}
    jobs = [d for d in docs if d.get("kind") == "Job"]
    if len(jobs) != 1:
        sys.exit(f"{path}: {len(jobs)} Jobs, expected one")
    spec = jobs[0]["spec"]
    pod = spec["template"]["spec"]
    container = pod["containers"][0]
    args = container["args"]
    shard = next((a.split("=", 1)[1] for a in args if a.startswith("--shard=")), "")
    match = re.fullmatch(r"auto/(\d+)", shard)
    problems = []
    if spec.get("completionMode") != "Indexed":
        problems.append(f"completionMode is {spec.get('completionMode')}, not Indexed")
    if not match:
        problems.append(f"--shard is '{shard}', not auto/M")
    elif spec.get("completions") != int(match.group(1)):
        problems.append(f"completions {spec.get('completions')} differ from --shard={shard}")
    if "--resume" not in args:
        problems.append("the arguments lack --resume: a retried pod would start over")
    if pod.get("restartPolicy") != "Never":
        problems.append("restartPolicy is not Never (podFailurePolicy needs it)")
    output = next((a.split("=", 1)[1] for a in args if a.startswith("--output=")), "")
    mounts = {m["name"]: m["mountPath"] for m in container["volumeMounts"]}
    volumes = {v["name"]: v for v in pod["volumes"]}
    writable = [name for name, mount in mounts.items()
                if output.startswith(mount.rstrip("/") + "/")]
    if not writable:
        problems.append(f"no volume is mounted above --output={output}")
    for name in writable:
        claim = volumes[name].get("persistentVolumeClaim", {}).get("claimName")
        if claim not in claims:
            problems.append(f"volume {name} is not a claim of this file ({claim})")
        elif "ReadWriteMany" not in claims[claim]["spec"]["accessModes"]:
            problems.append(f"claim {claim} is not ReadWriteMany: the pods share it")
    if problems:
        sys.exit("\n".join(f"{path}: {p}" for p in problems))
    return args, {e["name"]: e.get("value") for e in container.get("env", [])}


def main():
    job_yaml, script = sys.argv[1], sys.argv[2]
    with open(job_yaml, encoding="utf-8") as f:
        docs = [d for d in yaml.safe_load_all(f) if d]
    job_args, job_env = check_job(job_yaml, docs)
    job_args = normalized(job_args)
    backend, script_args = sbatch_command(script)
    script_args = normalized(script_args)
    if job_env.get("PBPR_BACKEND") != backend:
        sys.exit(f"{job_yaml}: PBPR_BACKEND is {job_env.get('PBPR_BACKEND')}, {script}'s {backend}: "
                 "shards render alike only on the same backend")
    if job_args != script_args:
        sys.exit(f"{job_yaml}'s arguments differ from {script}'s command:\n"
                 f"  job:    {' '.join(job_args)}\n  script: {' '.join(script_args)}")
    print(f"{job_yaml}: an Indexed Job of the same command as {script}: {' '.join(job_args)}")


if __name__ == "__main__":
    main()
