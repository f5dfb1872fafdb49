# Sourced by the command-line tests: check NAME EXPECTED_CODE EXPECTED_SUBSTRING cmd...
# runs cmd and counts a pass when it exits with the code and prints the substring.
pass=0 fail=0
check() {
  local name=$1 code=$2 want=$3; shift 3
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [ "$rc" -eq "$code" ] && [[ "$out" == *"$want"* ]]; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1)); echo "FAIL $name: rc=$rc out=$out"
  fi
}
