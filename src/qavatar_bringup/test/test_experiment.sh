#!/usr/bin/env bash
# `qavatar experiment` on a tiny grid (SAC on Door/UR5e, 50-step episodes, two seeds, two at a
# time): the runs finish, a second call skips them, raising the grid's steps resumes them
# (with --resume, from their checkpoints), and a bad grid is refused with exit 2; the shipped
# grids name files that exist.
#   test_experiment.sh EXPERIMENT_EXE WORKSPACE_ROOT
set -u
experiment=$1
workspace=$2  # the workspace root: its config/experiments/ grids are checked too
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"
cat > "$tmp/tiny.yaml" <<YAML
transfer:
  ros__parameters:
    task: door
    robot: ur5e
    env: {horizon: 50}
    sac: {hidden_sizes: [32, 32], batch_size: 32, learning_starts: 50, buffer_size: 5000}
    qavatar: {method: sac}
    train: {eval_interval: 100, eval_episodes: 1, log_interval: 100, checkpoint_interval: 100}
YAML
grid() {  # grid STEPS
  cat > "$tmp/grid.yaml" <<YAML
experiment:
  out: $tmp/runs
  jobs: 2
  steps: $1
  runs:
  - {task: door, config: $tmp/tiny.yaml, methods: [sac], seeds: [0, 1]}
YAML
}
last_step() { tail -n 1 "$1/progress.csv" | cut -d, -f1; }

grid 100
check "the grid runs" 0 "2 of 2 runs finished, 0 failed" "$experiment" --config "$tmp/grid.yaml"
[ "$(last_step "$tmp/runs/door_sac_s0")" = 100 ] && [ "$(last_step "$tmp/runs/door_sac_s1")" = 100 ] \
  && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL steps after the first call"; }
out=$("$experiment" --config "$tmp/grid.yaml" 2>&1)
[[ "$out" == *"2 of 2 runs finished"* && "$out" != *"started"* ]] && pass=$((pass + 1)) \
  || { fail=$((fail + 1)); echo "FAIL finished runs are skipped: $out"; }
grid 200
check "raised steps resume the runs" 0 "door_sac_s0 (pid" "$experiment" --config "$tmp/grid.yaml"
grep -q "resumed $tmp/runs/door_sac_s1 at step 100" "$tmp/runs/door_sac_s1.log" \
  && [ "$(last_step "$tmp/runs/door_sac_s1")" = 200 ] && pass=$((pass + 1)) \
  || { fail=$((fail + 1)); echo "FAIL resume: $(tail -5 "$tmp/runs/door_sac_s1.log")"; }
check "dry run" 0 "done" "$experiment" --config "$tmp/grid.yaml" --dry-run
out=$("$experiment" --config "$tmp/grid.yaml" --dry-run --only 'door_*_s1' 2>&1)
[[ "$out" == *"--out $tmp/runs/door_sac_s1 "* && "$out" != *"door_sac_s0"* ]] \
  && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL --only keeps the matching run: $out"; }
check "--only matching nothing" 2 "'door_sac_s7' matches no run" \
  "$experiment" --config "$tmp/grid.yaml" --dry-run --only 'door_*_s1,door_sac_s7'
printf 'experiment:\n  runs:\n  - {task: door, config: [a.yaml, b.yaml], methods: [sac], seeds: [0]}\n' \
  > "$tmp/layered.yaml"
check "a list of configs is layered in order" 0 "transfer --config a.yaml --config b.yaml --method sac" \
  "$experiment" --config "$tmp/layered.yaml" --dry-run
printf 'experiment:\n  runs:\n  - {task: door, config: [], methods: [sac], seeds: [0]}\n' > "$tmp/none.yaml"
check "an empty config list" 2 "non-empty list" "$experiment" --config "$tmp/none.yaml" --dry-run
printf 'experiment:\n  runs:\n  - {task: door, config: x.yaml, methods: [sac], seeds: [0], colour: red}\n' \
  > "$tmp/bad.yaml"
check "unknown key" 2 "unknown key 'colour'" "$experiment" --config "$tmp/bad.yaml"
check "no config" 2 "--config F is required" "$experiment"
# Every grid the workspace ships plans its runs, and every params file, source and launch file
# its runs name exists (a typo there would otherwise surface hours into a grid). Their `out` is
# moved under $tmp so that runs already in the workspace do not change the plan.
for grid in "$workspace"/config/experiments/*.yaml; do
  grep -q '^experiment:' "$grid" || continue
  name=$(basename "$grid" .yaml)
  sed "s|^  out: .*|  out: $tmp/shipped/$name|" "$grid" > "$tmp/shipped_$name.yaml"
  out=$(cd "$workspace" && "$experiment" --config "$tmp/shipped_$name.yaml" --dry-run 2>&1); rc=$?
  missing=""
  for f in $(grep -o -- '--config [^ ]*\|--source [^ ]*\| launch [^ ]*' <<<"$out" | awk '{print $2}' | tr ',' ' '); do
    [ -e "$workspace/$f" ] || missing+=" $f"
  done
  planned=$(grep -c '^new ' <<<"$out")
  if [ "$rc" -eq 0 ] && [ -z "$missing" ] && [ "$planned" -gt 0 ]; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1)); echo "FAIL shipped grid $name: rc $rc, $planned runs, missing:$missing"; echo "$out"
  fi
done
echo "test_experiment: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
