#!/usr/bin/env bash
# `qavatar train` and `qavatar eval` end to end: a short Door/Panda run, its files, resume,
# evaluation of the best model, and the exit codes of bad invocations.
set -u
train=$1 eval=$2 config=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
expect_code() {  # expect_code NAME CODE cmd...
  local name=$1 code=$2; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" -eq "$code" ]; then ok; else bad "$name: exit $rc, expected $code: $(tail -3 "$tmp/err")"; fi
}
small=(-p env.horizon:=50 -p sac.hidden_sizes:=[32,32] -p sac.batch_size:=32
       -p train.eval_interval:=100 -p train.eval_episodes:=1 -p train.log_interval:=100
       -p train.checkpoint_interval:=100)
run="$tmp/run"

expect_code "short training run" 0 "$train" --config "$config/train_door_panda.yaml" --steps 200 \
  --seed 3 --out "$run" "${small[@]}"
grep -q "blas: " "$tmp/err" && ok || bad "BLAS backend not reported"
[ "$(wc -l < "$run/progress.csv")" -eq 3 ] && ok || bad "progress.csv should have a header and 2 rows: $(cat "$run/progress.csv")"
head -1 "$run/progress.csv" | grep -q "^time/total_timesteps,.*eval/mean_reward" && ok || bad "progress.csv header"
[ -f "$run/best/sac.ckpt" ] && [ -f "$run/best/eval.yaml" ] && ok || bad "best model missing"
[ -f "$run/final/sac.ckpt" ] && ok || bad "final model missing"
grep -q "seed: 3" "$run/config.yaml" && ok || bad "resolved config lacks the seed"

expect_code "same run directory without --resume" 2 "$train" --config "$config/train_door_panda.yaml" \
  --steps 300 --seed 3 --out "$run" "${small[@]}"
expect_code "resume to 300 steps" 0 "$train" --config "$config/train_door_panda.yaml" --steps 300 \
  --seed 3 --out "$run" --resume "${small[@]}"
grep -q "resumed .* at step 200" "$tmp/err" && ok || bad "resume not reported: $(cat "$tmp/err")"
[ "$(wc -l < "$run/progress.csv")" -eq 4 ] && ok || bad "resumed progress.csv should have 3 rows"

# Snapshots every 100 steps, evaluated afterwards by scripts/evaluate-snapshots: one line per
# snapshot, the last equal to evaluating the final model with the same episodes.
snap="$tmp/snap"
expect_code "run with snapshots" 0 "$train" --config "$config/train_door_panda.yaml" --steps 200 \
  --seed 4 --out "$snap" "${small[@]}" -p train.snapshot_interval:=100
expect_code "evaluate the snapshots" 0 env QAVATAR_EVAL="$eval" bash "$config/../scripts/evaluate-snapshots" "$snap" 2
[ "$(wc -l < "$snap/snapshot_evals.jsonl")" -eq 2 ] && ok || bad "snapshot_evals.jsonl: $(cat "$snap/snapshot_evals.jsonl")"
final=$("$eval" --policy "$snap/final" --task door --robot panda --episodes 2 --seed 0 --json -p env.horizon:=50 2>/dev/null)
no_policy() { sed 's/"policy":"[^"]*",//'; }
[ "$(tail -1 "$snap/snapshot_evals.jsonl" | no_policy)" = "$(echo "{\"steps\":200,${final#\{}" | no_policy)" ] && ok ||
  bad "snapshot 200 is not the final model: $(tail -1 "$snap/snapshot_evals.jsonl") vs $final"
expect_code "evaluated again: nothing new" 0 env QAVATAR_EVAL="$eval" bash "$config/../scripts/evaluate-snapshots" "$snap" 2
[ "$(wc -l < "$snap/snapshot_evals.jsonl")" -eq 2 ] && ok || bad "a second pass added lines"
expect_code "no snapshots" 2 bash "$config/../scripts/evaluate-snapshots" "$run"

# The SAC settings layered from config/sac.yaml (several --config, a later file wins) equal the
# code's defaults, and a user's SAC file layered under a task config takes effect.
sac_of() { grep -E '^ +sac\.' "$1/config.yaml" | sed 's/ *#.*//'; }
expect_code "layered on config/sac.yaml" 0 "$train" --config "$config/sac.yaml" \
  --config "$config/train_door_panda.yaml" --steps 100 --seed 3 --out "$tmp/layered" "${small[@]}"
[ -n "$(sac_of "$run")" ] && [ "$(sac_of "$tmp/layered")" = "$(sac_of "$run")" ] && ok \
  || bad "config/sac.yaml differs from the code's SAC defaults: $(diff <(sac_of "$run") <(sac_of "$tmp/layered"))"
grep -q "sac.learning_rate: .*# .*sac.yaml" "$tmp/layered/config.yaml" && ok || bad "sac.yaml not loaded"
printf 'train:\n  ros__parameters:\n    sac: {learning_rate: 0.001}\n' > "$tmp/my_sac.yaml"
expect_code "a user's SAC file layered" 0 "$train" --config "$tmp/my_sac.yaml" \
  --config "$config/train_door_panda.yaml" --steps 100 --seed 3 --out "$tmp/mine" "${small[@]}"
grep -q "sac.learning_rate: 0.001 .*my_sac.yaml" "$tmp/mine/config.yaml" && ok \
  || bad "the user's learning rate: $(grep learning_rate "$tmp/mine/config.yaml")"

# Configs in the older layout (a SAC block in the task config) and a run directory's own
# config.yaml still load.
{ sed -n '1,/^    train:/p' "$config/train_door_panda.yaml" | sed '$d'
  printf '    sac:\n      learning_rate: 0.0003\n      batch_size: 256\n      hidden_sizes: [256, 256]\n'
  sed -n '/^    train:/,$p' "$config/train_door_panda.yaml"; } > "$tmp/old_layout.yaml"
expect_code "a config in the older layout" 0 "$train" --config "$tmp/old_layout.yaml" --steps 100 \
  --seed 3 --out "$tmp/old" "${small[@]}"
[ "$(sac_of "$tmp/old")" = "$(sac_of "$run")" ] && ok || bad "the older layout resolves otherwise"
expect_code "a run directory's config.yaml" 0 "$train" --config "$run/config.yaml" --steps 100 \
  --out "$tmp/again" -p resume:=false
[ "$(sac_of "$tmp/again")" = "$(sac_of "$run")" ] && ok || bad "config.yaml resolves otherwise"

expect_code "eval the best model" 0 "$eval" --policy "$run/best" --task door --robot panda \
  --episodes 2 -p env.horizon:=50 --json
grep -q '"episodes":2' "$tmp/out" && grep -q '"mean_return":' "$tmp/out" && ok || bad "eval JSON: $(cat "$tmp/out")"
# A policy path with a quote and a backslash still gives one valid JSON line (escaped).
odd="$tmp/odd \"dir\\"
mkdir -p "$odd" && cp "$run/best/sac.ckpt" "$odd/sac.ckpt"
expect_code "eval a policy under an odd path" 0 "$eval" --policy "$odd/sac.ckpt" --task door \
  --robot panda --episodes 1 -p env.horizon:=20 --json
grep -qF '"policy":"'"$tmp"'/odd \"dir\\/sac.ckpt"' "$tmp/out" && ok || bad "eval JSON escaping: $(cat "$tmp/out")"
expect_code "eval on the wrong robot names both dims" 2 "$eval" --policy "$run/best" --task door \
  --robot ur5e --episodes 1 -p env.horizon:=5
grep -q "obs 46 / act 8" "$tmp/err" && grep -q "obs 51 / act 7" "$tmp/err" && ok || bad "dims mismatch message: $(cat "$tmp/err")"

expect_code "unknown task" 2 "$train" --task doorr --steps 10 --out "$tmp/x"
expect_code "unknown key in config" 2 "$train" --config "$config/train_door_panda.yaml" -p sac.lr:=0.1 --out "$tmp/y"
expect_code "out-of-range value" 2 "$train" -p sac.tau:=2.0 --out "$tmp/z"
expect_code "missing policy file" 1 "$eval" --policy "$tmp/none.ckpt" --task door --robot panda
expect_code "help" 0 "$train" --help
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
