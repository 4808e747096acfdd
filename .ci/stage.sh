# Sourced by .ci/setup, .ci/sanitizers and .ci/test: `stage NAME` prints "stage: NAME WALL CPU", the
# seconds since the previous stage (or since sourcing) on the clock and the CPU-seconds every process
# of the machine spent in them (/proc/stat: user, nice, system, irq, softirq, steal). CPU / (cores ·
# WALL) says how busy the stage kept the machine: what a faster stage can still gain from overlap.
busy_cpu_seconds() {
  local _cpu user nice system _idle _iowait irq softirq steal _rest
  read -r _cpu user nice system _idle _iowait irq softirq steal _rest < /proc/stat
  echo $(( (user + nice + system + irq + softirq + steal) / $(getconf CLK_TCK) ))
}
stage_t0=$(date +%s)
stage_c0=$(busy_cpu_seconds)
stage() {
  local now cpu
  now=$(date +%s); cpu=$(busy_cpu_seconds)
  echo "stage: $1 $(( now - stage_t0 )) $(( cpu - stage_c0 ))"
  stage_t0=$now; stage_c0=$cpu
}
