#!/usr/bin/env bash
# Tests `qavatar tabular`: exit codes, the toy's losses in its JSON, run's JSON.
set -u
verb=$1
. "$(dirname "$0")/check.sh"
check "help" 0 "usage: qavatar tabular" "$verb" --help
check "no subcommand" 2 "subcommand is required" "$verb"
check "unknown subcommand" 2 "unknown subcommand 'nope'" "$verb" nope
check "toy table" 0 "onto Traj-B" "$verb" toy
check "unknown flag" 2 "--bogus" "$verb" toy --bogus
check "bad method" 2 "method" "$verb" run --method ppo
check "bad source kind" 2 "unknown MDP pair kind 'evil'" "$verb" run --sources evil
check "branching above states" 2 "branching" "$verb" run --states 3 --branching 5
check "run table" 0 "bound (a)+(b)" "$verb" run --iterations 5
# The JSON parses, and holds the figures the appendix states (A: both losses 0; B: cycle 0,
# Bellman > 0, the missed +1 end reward as its largest residual).
json_check() {  # json_check NAME PYTHON_ASSERTIONS cmd...
  local name=$1 expr=$2; shift 2
  if "$@" | python3 -c "import json,sys; d=json.load(sys.stdin); assert $expr" 2>/dev/null; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1)); echo "FAIL $name"
  fi
}
json_check "toy json" "d['mappings']['traj_a']['bellman_loss']==0 and d['mappings']['traj_a']['cycle_loss']==0 and d['mappings']['traj_b']['cycle_loss']==0 and abs(d['mappings']['traj_b']['max_abs_residual']-1)<1e-9" \
  "$verb" toy --json
json_check "run json" "[m['method'] for m in d['methods']]==['qnpg','dqt','qavatar'] and len(d['methods'][2]['iterations'])==7" \
  "$verb" run --iterations 7 --json
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
