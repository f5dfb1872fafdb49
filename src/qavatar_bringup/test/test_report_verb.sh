#!/usr/bin/env bash
# `qavatar report` on the committed runs of docs/results: the three files, their numbers, the
# same output for the same seed, and exit code 2 for bad usage.
#   test_report_verb.sh REPORT_EXE DOCS_RESULTS_DIR
set -u
report=$1
r=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"
runs=("$r/transfer_door_ur5e_qavatar_cpu_s0" "$r/scratch_door_ur5e_s0" "$r/scratch_door_ur5e_s1"
      "$r/scratch_wipe_ur5e_s0" "$r/scratch_wipe_ur5e_s1")
check "writes the report" 0 "5 runs in 3 groups" \
  "$report" "${runs[@]}" --baselines "$r/baselines_task_v2.jsonl" --resamples 2000 --out "$tmp/a"
for f in report.html report.csv report.json; do
  check "$f written" 0 "" test -s "$tmp/a/$f"
done
# SAC seed 0 on Door first reaches the paper's 90 (smoothed over 3 evaluations) at 22000 steps.
check "csv: time to threshold" 0 "22000,reached" \
  grep "^run,door,ur5e,sac,scratch_door_ur5e_s0,0,,steps_to_paper_threshold," "$tmp/a/report.csv"
check "csv: the paper's numbers" 0 "216.6" grep "^paper,door,ur5e,qavatar,.*final_mean" "$tmp/a/report.csv"
check "json: IQM present" 0 '"iqm": [' cat "$tmp/a/report.json"
check "csv: probability of improvement" 0 "P(qavatar > sac); tasks: door/ur5e" \
  grep "^improvement,,,qavatar,,,,probability," "$tmp/a/report.csv"
check "html: probability of improvement" 0 "P(qavatar &gt; sac)" cat "$tmp/a/report.html"
check "same seed, same report" 0 "" \
  "$report" "${runs[@]}" --baselines "$r/baselines_task_v2.jsonl" --resamples 2000 --out "$tmp/b"
check "identical csv" 0 "" cmp "$tmp/a/report.csv" "$tmp/b/report.csv"
check "without baselines: no IQM" 0 "Not computed" \
  sh -c "'$report' '$r/scratch_wipe_ur5e_s0' --out '$tmp/c' >/dev/null && cat '$tmp/c/report.html'"
check "the same baselines twice" 2 "both score door/panda version 2" \
  "$report" "$r/scratch_door_ur5e_s0" --baselines "$r/baselines_task_v2.jsonl" \
  --baselines "$r/baselines_task_v2.jsonl" --out "$tmp/d"
check "unversioned runs: the one version given, said" 0 "scored against version 2" \
  cat "$tmp/a/report.html"
# The grids of task versions 2 and 3 (their task.yaml): SAC compared across them, each version
# scored by its own baselines; the version-3 run's snapshot evaluations drawn.
check "two task versions compared" 0 "5.8</td><td>1</td><td>22000 (1/1 reached)" \
  sh -c "'$report' '$r/experiment_ur5e/door_sac_s0' '$r/experiment_ur5e_v3/door_sac_s0' \
    --baselines '$r/baselines_task_v2.jsonl' --baselines '$r/baselines_task_v3.jsonl' \
    --resamples 200 --out '$tmp/v' >/dev/null && cat '$tmp/v/report.html'"
check "snapshots: the 100k snapshot over 20 episodes" 0 "100000,snapshot_final,95.8357,last snapshot over 20 episodes" \
  grep "^run,door v3,ur5e,sac,door_sac_s0,0," "$tmp/v/report.csv"
# Scored on the training episodes' returns instead: Door SAC seed 1 reaches 90 at the end.
check "--curve: another column scored" 0 "100000,reached" \
  sh -c "'$report' '$r/experiment_ur5e_v3/door_sac_s1' --curve rollout/ep_rew_mean --resamples 200 \
    --out '$tmp/c2' >/dev/null && grep '^run,door v3,ur5e,sac,door_sac_s1,1,,steps_to_paper_threshold,' '$tmp/c2/report.csv'"
check "--curve: a column the runs lack" 2 "has no train/nope values" \
  "$report" "$r/experiment_ur5e_v3/door_sac_s1" --curve train/nope --out "$tmp/c3"
check "no runs" 2 "no run directories" "$report" --out "$tmp/d"
check "no --out" 2 "--out DIR is required" "$report" "$r/scratch_door_ur5e_s0"
check "not a run directory" 2 "config.yaml' not found" "$report" "$tmp" --out "$tmp/d"
check "bad option" 2 "--nope" "$report" --nope
check "bad resamples" 2 "--resamples" "$report" "$r/scratch_door_ur5e_s0" --resamples 0 --out "$tmp/d"
check "help" 0 "usage: qavatar report" "$report" --help
check "scaling page" 0 "21 scaling measurements" "$report" --scaling "$r/scaling/scaling.jsonl" --out "$tmp/s"
check "scaling svg written" 0 "" test -s "$tmp/s/scaling.svg"
check "scaling: arms served" 0 "sac 4; qavatar_cpu 1; qavatar_paper 0" cat "$tmp/s/scaling.html"
check "scaling with runs" 2 "--scaling takes no run directories" \
  "$report" "$r/scratch_door_ur5e_s0" --scaling "$r/scaling/scaling.jsonl" --out "$tmp/s"
check "scaling: not bench lines" 2 "baselines_task_v2.jsonl:1:" \
  "$report" --scaling "$r/baselines_task_v2.jsonl" --out "$tmp/s"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
