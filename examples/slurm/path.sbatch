#!/bin/bash
# A sequence rendered by a Slurm job array: one array task per shard, all
# writing into one folder on a file system every node mounts
# (docs/scale-out.md). Copy this file, set the variables below (or pass them
# at submission), then:
#
#   mkdir -p logs
#   ARRAY_JOB_ID=$(sbatch --parsable path.sbatch)    # every shard
#   sbatch --array=3 path.sbatch                      # later: shard 3 again
#
# Each task renders the frames f with f mod RENDER_SHARDS = its index and
# passes --resume, so a task that is cancelled, pre-empted or hits its time
# limit is resubmitted as is and renders only what it had not finished.
# Options given to sbatch override the #SBATCH lines below, e.g.
#   sbatch --array=0-15 --export=ALL,RENDER_SHARDS=16 path.sbatch
#
#SBATCH --job-name=pbpr-path
#SBATCH --array=0-7                 # one task per shard: 0 to RENDER_SHARDS - 1
#SBATCH --cpus-per-task=4
#SBATCH --mem=8G
#SBATCH --time=02:00:00
#SBATCH --signal=TERM@120           # SIGTERM 2 min before the limit: the frame in hand is finished
#SBATCH --output=logs/%x-%A_%a.log
set -euo pipefail

# What to render. Each is read from the environment when set there
# (sbatch --export=ALL,RENDER_OUT=... or exported before sbatch).
PBPR_BATCH=${PBPR_BATCH:-pbpr-batch}
RENDER_INPUT=${RENDER_INPUT:-/shared/data/bunny_scans/bun.conf}
RENDER_OUT=${RENDER_OUT:-/shared/renders/bunny}   # on a file system every node mounts
# The camera path: saved from pbpr-viewer's Path panel, or written by
# `pbpr-batch paths turntable|dolly|crane|flyover INPUT -o PATH.json`.
RENDER_CAMERA_PATH=${RENDER_CAMERA_PATH:-/shared/paths/bunny.json}
RENDER_FRAMES=${RENDER_FRAMES:-360}
RENDER_WIDTH=${RENDER_WIDTH:-1024}
RENDER_HEIGHT=${RENDER_HEIGHT:-1024}
RENDER_STYLE=${RENDER_STYLE:-default}
RENDER_SEED=${RENDER_SEED:-1}
# The number of shards, written here rather than derived from the array: a
# rerun of one task (--array=3) must still mean shard 3 of the same count.
RENDER_SHARDS=${RENDER_SHARDS:-8}

# Every shard renders alike only with the same GL context and the same
# llvmpipe threads (docs/scale-out.md, Determinism).
export PBPR_BACKEND=${PBPR_BACKEND:-osmesa}
export LP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}

mkdir -p "$RENDER_OUT"

# The sequence and its frame count: the one line that says what is rendered.
SEQUENCE=(path --camera-path "$RENDER_CAMERA_PATH" --frames "$RENDER_FRAMES")

srun "$PBPR_BATCH" "${SEQUENCE[@]}" "$RENDER_INPUT" -o "$RENDER_OUT" \
    --width "$RENDER_WIDTH" --height "$RENDER_HEIGHT" --style "$RENDER_STYLE" \
    --seed "$RENDER_SEED" --shard "auto/$RENDER_SHARDS" --resume --quiet
