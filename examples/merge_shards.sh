#!/usr/bin/env bash
# Merge the run folders of sweep shards into one sweep folder:
#
#   examples/merge_shards.sh DEST SHARD_DIR...
#
# A run already in DEST is kept (runs are deterministic: the same run is the
# same bytes), so merging again after a resubmitted shard adds only what is
# new. Half-written runs (hidden .NAME.tmp-PID folders) are not merged; the
# failure records of runs no shard finished are copied. The
# shards must record one arithmetic fingerprint (one build); DEST gets it,
# and the plan of the first shard (every shard writes the whole plan).
set -euo pipefail
if [ "$#" -lt 2 ]; then
    echo "usage: $0 DEST SHARD_DIR..." >&2
    exit 2
fi
dest="$1"
shift
prints=$(cat "${@/%//fingerprint.toml}" | sort -u)
if [ "$(grep -c '^arithmetic' <<<"$prints")" -ne 1 ]; then
    echo "error: the shards were made by builds of different arithmetic:" >&2
    echo "$prints" >&2
    exit 2
fi
mkdir -p "$dest/runs"
if [ -f "$dest/fingerprint.toml" ] && ! cmp -s "$1/fingerprint.toml" "$dest/fingerprint.toml"; then
    echo "error: $dest records another arithmetic fingerprint than the shards" >&2
    exit 2
fi
cp "$1/fingerprint.toml" "$dest/"
cp "$1/plan.toml" "$dest/"
added=0
failed=0
for shard in "$@"; do
    for run in "$shard"/runs/*/; do
        [ -d "$run" ] || continue
        name=$(basename "$run")
        if [ ! -e "$dest/runs/$name" ]; then
            mv "$run" "$dest/runs/$name"
            added=$((added + 1))
        fi
        # A run that finished in one shard is not failed in DEST.
        rm -f "$dest/runs/$name.failed.json"
    done
done
# Failure records (a numerical blow-up: RUN.failed.json) of runs that no
# shard finished, so that analyze counts them as failed, not as missing.
for shard in "$@"; do
    for record in "$shard"/runs/*.failed.json; do
        [ -f "$record" ] || continue
        name=$(basename "$record" .failed.json)
        if [ ! -e "$dest/runs/$name" ] && [ ! -e "$dest/runs/$name.failed.json" ]; then
            cp "$record" "$dest/runs/"
            failed=$((failed + 1))
        fi
    done
done
records=""
if [ "$failed" -gt 0 ]; then
    records=", and $failed failure records of runs no shard finished"
fi
echo "merged $added new runs into $dest/runs ($(find "$dest/runs" -mindepth 1 -maxdepth 1 -type d ! -name '.*' | wc -l) in all)$records"
