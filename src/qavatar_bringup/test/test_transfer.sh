#!/usr/bin/env bash
# `qavatar fit-flow` and `qavatar transfer` end to end on a tiny Door source trained here (300
# SAC steps on Door/Panda: a source of the current task version, as scripts/ship-source lays it
# out): a tiny flow fit, a short QAvatar run on Door/UR5e with alpha in progress.csv, resume,
# other methods, and the exit codes of bad sources.
set -u
fit=$1 transfer=$2 config=$3 train=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"
src="$tmp/door_panda"
mkdir -p "$src"
"$train" --config "$config/train_door_panda.yaml" --steps 300 --out "$tmp/source_run" \
  -p env.horizon:=50 -p sac.batch_size:=32 -p train.eval_interval:=300 -p train.eval_episodes:=1 \
  -p train.log_interval:=300 > "$tmp/train.log" 2>&1 || { cat "$tmp/train.log"; exit 1; }
cp "$tmp/source_run/final/sac.ckpt" "$src/sac.ckpt"
meta() { strings "$src/sac.ckpt" | grep -m1 "^$1: " | sed "s/^$1: //"; }
version=$(meta task_version)
cat > "$src/manifest.yaml" <<YAML
task: door
robot: panda
task_version: $version
algorithm: sac
obs_dim: $(meta obs_dim)
act_dim: $(meta act_dim)
gamma: 0.9
checkpoint: sac.ckpt
YAML
small=(-p env.horizon:=50 -p sac.batch_size:=32 -p qavatar.mapping_batch_size:=32
       -p qavatar.alpha_interval:=50 -p qavatar.alpha_samples:=500 -p train.eval_interval:=100
       -p train.eval_episodes:=1 -p train.log_interval:=100 -p train.checkpoint_interval:=100)

check "transfer before the flows are fitted" 2 "run qavatar fit-flow --source $src --profile cpu" \
  "$transfer" --config "$config/transfer_door_ur5e_cpu.yaml" --source "$src" --steps 10 \
  --out "$tmp/nofit"
check "tiny flow fit" 0 "flows 'cpu' written" \
  "$fit" --source "$src" --profile cpu --samples 600 --max-epochs 2 -p env.horizon:=100
grep -q "^flows:" "$src/manifest.yaml" && grep -q "accuracy:" "$src/manifest.yaml" \
  && grep -q "^task: door" "$src/manifest.yaml" && pass=$((pass + 1)) \
  || { fail=$((fail + 1)); echo "FAIL manifest flows block: $(cat "$src/manifest.yaml")"; }
[ -f "$src/flow_cpu_state.ckpt" ] && [ "$(wc -l < "$src/flow_cpu_action_fit.csv")" -eq 3 ] \
  && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL flow files"; ls "$src"; }

# The authors' schedule: one part per process, both parts in one manifest block, resume,
# and a SIGTERM that checkpoints and records the part as unfinished.
authors=(--source "$src" --profile cpu --schedule authors --samples 600 -p env.horizon:=100)
check "authors' schedule, state part" 0 "flows 'cpu_authors' written" \
  "$fit" "${authors[@]}" --part state --max-epochs 2
check "authors' schedule, action part" 0 "flows 'cpu_authors' written" \
  "$fit" "${authors[@]}" --part action --max-epochs 2
block=$(sed -n '/^  cpu_authors:/,$p' "$src/manifest.yaml")
for want in "schedule: authors" "learning_rate: 1e-05" "file: flow_cpu_authors_state.ckpt" \
  "file: flow_cpu_authors_action.ckpt" "epochs_planned: 2"; do
  [[ "$block" == *"$want"* ]] && pass=$((pass + 1)) \
    || { fail=$((fail + 1)); echo "FAIL authors' block lacks '$want': $block"; }
done
[[ "$block" != *"patience"* ]] && grep -q "^  cpu:" "$src/manifest.yaml" && pass=$((pass + 1)) \
  || { fail=$((fail + 1)); echo "FAIL authors' block has a patience or the cpu block went: $block"; }
check "resume the state part to epoch 4" 0 "resuming after epoch 2" \
  "$fit" "${authors[@]}" --part state --max-epochs 4 --resume
[ "$(wc -l < "$src/flow_cpu_authors_state_fit.csv")" -eq 5 ] && pass=$((pass + 1)) \
  || { fail=$((fail + 1)); echo "FAIL resumed fit curve: $(cat "$src/flow_cpu_authors_state_fit.csv")"; }
check "resume without a fit state" 2 "has no fit state" \
  "$fit" "${authors[@]}" --part action --resume --state-dir "$tmp"
check "unknown part" 2 "flow part 'joint' is not one of state, action" \
  "$fit" "${authors[@]}" --part joint --max-epochs 1
mkdir -p "$tmp/sig"
"$fit" "${authors[@]}" --part action --max-epochs 1000000 --checkpoint-every 1 \
  --state-dir "$tmp/sig" > "$tmp/sig.log" 2>&1 &
sig_pid=$!
for _ in $(seq 1 1200); do [ -f "$tmp/sig/flow_cpu_authors_action.fitstate" ] && break; sleep 0.1; done
kill -TERM "$sig_pid"; wait "$sig_pid"; sig_rc=$?
block=$(sed -n '/^  cpu_authors:/,$p' "$src/manifest.yaml")
[ "$sig_rc" -eq 0 ] && grep -q "stopped early" "$tmp/sig.log" && [[ "$block" == *"finished: false"* ]] \
  && pass=$((pass + 1)) \
  || { fail=$((fail + 1)); echo "FAIL SIGTERM stop: rc=$sig_rc $(cat "$tmp/sig.log") $block"; }

run="$tmp/qa"
check "short QAvatar run" 0 "alpha" \
  "$transfer" --config "$config/transfer_door_ur5e_cpu.yaml" --source "$src" --steps 200 \
  --out "$run" "${small[@]}"
head -1 "$run/progress.csv" | grep -q "train/alpha,train/eps_td,train/eps_cd,train/mapping_loss" \
  && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL progress.csv header: $(head -1 "$run/progress.csv")"; }
check "resume to 300 steps" 0 "resumed $run at step 200" \
  "$transfer" --config "$config/transfer_door_ur5e_cpu.yaml" --source "$src" --steps 300 \
  --out "$run" --resume "${small[@]}"
check "fine-tuning" 0 "ft on door/ur5e" \
  "$transfer" --config "$config/transfer_door_ur5e_cpu.yaml" --source "$src" --method ft \
  --steps 120 --out "$tmp/ft" "${small[@]}"
check "identity mapping needs no flow" 0 "identity_mapping on door/ur5e" \
  "$transfer" --config "$config/transfer_door_ur5e.yaml" --source "$src" \
  --method identity_mapping --steps 120 --out "$tmp/id" "${small[@]}"

check "no source" 2 "needs --source" "$transfer" --config "$config/transfer_door_ur5e.yaml" --steps 10 --out "$tmp/a"
sed -i 's/^task_version: .*/task_version: 1/' "$src/manifest.yaml"
check "source of another task version" 2 "task version" \
  "$transfer" --config "$config/transfer_door_ur5e_cpu.yaml" --source "$src" --steps 10 --out "$tmp/b"
sed -i "s/^task_version: .*/task_version: $version/; s/^obs_dim: .*/obs_dim: 45/" "$src/manifest.yaml"
check "source whose dims disagree" 2 "manifest.yaml says obs/act 45/8" \
  "$transfer" --config "$config/transfer_door_ur5e_cpu.yaml" --source "$src" --steps 10 --out "$tmp/c"
check "unknown method" 2 "method" "$transfer" --method magic --source "$src" --out "$tmp/d"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
