# A single-node Slurm for the tests, sourced by bash scripts (tests/cli_slurm.sh,
# the study backend's tests).  docs/slurm-harness.md tells what it starts and why.
#
#   slurm_start [TIMEOUT]   start munged, slurmctld and slurmd of a cluster of our
#                           own in a new temporary folder; wait (TIMEOUT s, 60 by
#                           default) until the node is idle.  Exports SLURM_CONF
#                           (the client commands sbatch, squeue, ... then talk to
#                           this cluster) and UK_SLURM_DIR (the folder: slurm.conf,
#                           logs, state, job-completion log jobcomp.txt).  Sets a
#                           trap on EXIT that calls slurm_stop, then the EXIT trap
#                           set before (tests/support/cli.sh's), if any.  On
#                           failure it says which daemon failed, prints the last
#                           lines of its log, stops what it started, returns 1.
#   slurm_stop              cancel every job, stop the daemons (TERM, then KILL),
#                           kill whatever of the jobs is left, remove the folder.
#                           Safe to call twice, and from a trap.
#   slurm_wait_idle [TIMEOUT]          the node idle (no job on it) within TIMEOUT s
#   slurm_wait_job JOBID [TIMEOUT]     the job (all its array tasks) left the queue
#   slurm_job_state JOBID[_TASK]       prints the state of a job or array task
#                           (COMPLETED, FAILED, ...): scontrol while the controller
#                           remembers it, else the job-completion log
#   slurm_task_states JOBID            prints "TASK STATE" for each task of array
#                           job JOBID, by task (same sources)
#   slurm_task_pids JOBID TASK         prints the pids of the processes of a
#                           running array task (its batch script and children)
#   slurm_kill_task JOBID TASK         kill -9 of them (the task then ends FAILED);
#                           prints their pids, returns 1 if none was running
#   slurm_leftovers         prints the processes of this cluster still alive
#                           (daemons, job steps, job processes); empty when none
#
# The cluster's processes are known by the folder: the daemons have it on their
# command line, the job steps (slurmstepd) and slurmctld's slurmscriptd have a
# log in the folder open, the jobs have SLURM_JOB_ID and
# SLURM_CONF=folder/slurm.conf in their environment.  Nothing is read or written in /etc/slurm or /etc/munge, and the
# ports are chosen free, so two harnesses on one machine do not meet; still,
# tests that use it are run one at a time (ctest RESOURCE_LOCK slurm).

_slurm_log() { echo "slurm harness: $*" >&2; }

# a TCP port nobody listens on (the listening sockets, state 0A, of
# /proc/net/tcp and tcp6; their local address is ADDR:PORT in hex)
_slurm_free_port() {
  local -A used=()
  local _sl local _rem st _rest port
  while read -r _sl local _rem st _rest; do
    [ "$st" = 0A ] && used[$((16#${local##*:}))]=1
  done < <(cat /proc/net/tcp /proc/net/tcp6 2> /dev/null)
  for _ in $(seq 50); do
    port=$((20000 + RANDOM % 20000))
    [ -z "${used[$port]:-}" ] && { echo "$port"; return 0; }
  done
  return 1
}

# _slurm_fail DAEMON REASON LOG: the message, the log's tail, then stop
_slurm_fail() {
  _slurm_log "$1 did not start: $2"
  if [ -s "$3" ]; then
    _slurm_log "last lines of $3:"
    tail -n 15 "$3" | sed 's/^/    /' >&2
  else
    _slurm_log "($3 is empty or missing)"
  fi
  slurm_stop
  return 1
}

# _slurm_exit_trap: _SLURM_TRAP := the command of the EXIT trap now set ('' when
# none).  In a subshell, trap -p shows the parent's trap, which is not set
# there (only the subshell's own _slurm_on_exit is).
_slurm_exit_trap() {
  local t
  _SLURM_TRAP=
  t=$(trap -p EXIT)
  [ -n "$t" ] || return 0
  eval "set -- $t"
  if [ "$BASHPID" = "$$" ] || [ "$3" = _slurm_on_exit ]; then _SLURM_TRAP=$3; fi
}
_slurm_on_exit() {
  local prev=${_SLURM_PREV_TRAP:-}
  slurm_stop
  eval "$prev"
}

_slurm_alive() { [ -n "${1:-}" ] && kill -0 "$1" 2> /dev/null; }

slurm_start() {
  local timeout=${1:-60} d host cpus mem line ctld_port slurmd_port t
  local need
  for need in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
    command -v "$need" > /dev/null || { _slurm_log "$need not found (scripts/install-deps.sh installs slurm-wlm and munge)"; return 1; }
  done
  if [ "$(id -u)" -ne 0 ]; then
    _slurm_log "must run as root (slurmd runs jobs as their users; SlurmUser=root)"
    return 1
  fi
  if [ -n "${UK_SLURM_DIR:-}" ] && [ -d "$UK_SLURM_DIR" ]; then
    _slurm_log "a cluster of this shell is running already ($UK_SLURM_DIR): slurm_stop first"
    return 1
  fi
  # munged's socket path must fit a Unix socket's 108 bytes: a long TMPDIR is not used
  local base=${TMPDIR:-/tmp}
  [ ${#base} -le 60 ] || base=/tmp
  d=$(mktemp -d "$base/uk-slurm.XXXXXX") || return 1
  # munged wants its socket's folders searchable by all, its key folder private
  chmod 711 "$d"
  mkdir -m 700 "$d/munge-key" "$d/state" "$d/spool"
  mkdir -m 755 "$d/munge" "$d/log"
  export UK_SLURM_DIR=$d
  _SLURM_DAEMONS=()
  # on exit: stop the cluster, then whatever the EXIT trap did before
  _slurm_exit_trap
  _SLURM_PREV_TRAP=$_SLURM_TRAP
  trap '_slurm_on_exit' EXIT
  # and should this shell be killed (SIGKILL, no trap), a watchdog in a session
  # of its own stops the cluster within a second or two
  _SLURM_WATCHDOG=
  local me=$BASHPID
  setsid bash -c 'while kill -0 "$1" 2> /dev/null && [ -d "$2" ]; do sleep 1; done
    [ -d "$2" ] || exit 0
    source "$3"; UK_SLURM_DIR=$2
    for _ in 1 2 3; do left=$(slurm_leftovers | cut -d" " -f1); [ -n "$left" ] || break; kill -KILL $left; sleep 0.5; done
    rm -rf "$2"' uk-slurm-watchdog "$me" "$d" "$(realpath "${BASH_SOURCE[0]}")" < /dev/null > /dev/null 2>&1 &
  _SLURM_WATCHDOG=$!

  # munge: its own key, socket, pid, seed and log in the folder
  mungekey --create --keyfile="$d/munge-key/munge.key" 2> "$d/log/mungekey.log" ||
    { _slurm_fail mungekey "could not create a key" "$d/log/mungekey.log"; return 1; }
  munged --key-file="$d/munge-key/munge.key" --socket="$d/munge/munge.socket" \
    --pid-file="$d/munge/munged.pid" --seed-file="$d/munge-key/munged.seed" \
    --log-file="$d/log/munged.log" 2>> "$d/log/munged.log" ||
    { _slurm_fail munged "exit status $?" "$d/log/munged.log"; return 1; }
  _SLURM_DAEMONS+=("$(cat "$d/munge/munged.pid")")
  munge -S "$d/munge/munge.socket" -n 2>> "$d/log/munged.log" | unmunge -S "$d/munge/munge.socket" > /dev/null 2>> "$d/log/munged.log" ||
    { _slurm_fail munged "a credential does not round-trip through its socket" "$d/log/munged.log"; return 1; }

  # the node as slurmd sees it (CPUs, sockets, cores, threads, memory)
  host=$(hostname -s 2> /dev/null || uname -n)
  line=$(slurmd -C 2> /dev/null | sed -n 's/^NodeName=[^ ]* //p')
  if [ -z "$line" ]; then
    cpus=$(nproc)
    mem=$(awk '/^MemTotal:/ { print int($2 / 1024) }' /proc/meminfo)
    line="CPUs=$cpus RealMemory=$mem"
  fi
  cpus=$(sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' <<< "$line")
  mem=$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<< "$line")
  ctld_port=$(_slurm_free_port) && slurmd_port=$(_slurm_free_port) && [ "$ctld_port" != "$slurmd_port" ] ||
    { _slurm_fail slurmctld "no free TCP port found" /dev/null; return 1; }
  export SLURM_CONF=$d/slurm.conf
  cat > "$SLURM_CONF" <<EOF
# written by tests/support/slurm.sh: a one-node cluster for the tests
ClusterName=ukiyane-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/munge/munge.socket
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$d/jobcomp.txt
MpiDefault=none
SwitchType=switch/none
MailProg=/bin/true
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_interval=1,bf_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
DefMemPerCPU=$((mem / cpus))
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
MessageTimeout=10
InactiveLimit=0
KillWait=5
MinJobAge=600
MaxArraySize=10001
NodeName=$host NodeAddr=127.0.0.1 $line State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

  # the daemons in the foreground of a background job: their pids are ours; the
  # folder on their command line (-f) tells them from any other Slurm
  slurmctld -D -i -f "$SLURM_CONF" < /dev/null > "$d/log/slurmctld.out" 2>&1 &
  _SLURM_DAEMONS+=($!)
  for ((t = SECONDS + timeout; SECONDS < t; )); do
    _slurm_alive "${_SLURM_DAEMONS[1]}" ||
      { cat "$d/log/slurmctld.out" >> "$d/log/slurmctld.log" 2> /dev/null; _slurm_fail slurmctld "it exited" "$d/log/slurmctld.log"; return 1; }
    scontrol ping 2> /dev/null | grep -q 'is UP' && break
    sleep 0.2
  done
  scontrol ping 2> /dev/null | grep -q 'is UP' ||
    { _slurm_fail slurmctld "no answer to scontrol ping within $timeout s" "$d/log/slurmctld.log"; return 1; }

  slurmd -D -f "$SLURM_CONF" < /dev/null > "$d/log/slurmd.out" 2>&1 &
  _SLURM_DAEMONS+=($!)
  for ((t = SECONDS + timeout; SECONDS < t; )); do
    _slurm_alive "${_SLURM_DAEMONS[2]}" ||
      { cat "$d/log/slurmd.out" >> "$d/log/slurmd.log" 2> /dev/null; _slurm_fail slurmd "it exited" "$d/log/slurmd.log"; return 1; }
    [ "$(sinfo -h -N -o %T 2> /dev/null)" = idle ] && return 0
    sleep 0.2
  done
  _slurm_fail slurmd "the node is not idle within $timeout s (sinfo: $(sinfo -h -N -o '%T %E' 2>&1))" "$d/log/slurmd.log"
  return 1
}

slurm_leftovers() {
  local d=${UK_SLURM_DIR:-} p comm fd mine
  local -a cmd env
  [ -n "$d" ] || return 0
  # bash builtins only: a fork per process would make a pass over /proc slow
  for p in /proc/[0-9]*; do
    { read -r comm < "$p/comm"; } 2> /dev/null || continue
    cmd=() env=() mine=
    { mapfile -d '' cmd < "$p/cmdline"; } 2> /dev/null
    case $comm in
      munged | slurmctld | slurmd)
        [[ "${cmd[*]}" == *"$d/"* ]] && mine=1 ;;
      slurmstepd | slurmscriptd)
        # forked off by slurmd and slurmctld, they keep their logs open
        for fd in "$p"/fd/*; do
          [[ "$(readlink "$fd" 2> /dev/null)" == "$d/"* ]] && { mine=1; break; }
        done ;;
      *)
        { mapfile -d '' env < "$p/environ"; } 2> /dev/null
        [[ " ${env[*]} " == *" SLURM_CONF=$d/slurm.conf "* && " ${env[*]}" == *" SLURM_JOB_ID="* ]] && mine=1 ;;
    esac
    [ -n "$mine" ] && echo "${p#/proc/} $comm ${cmd[*]}"
  done
  return 0
}

slurm_stop() {
  local d=${UK_SLURM_DIR:-} pid t left
  [ -n "$d" ] || return 0
  _slurm_exit_trap
  if [ "$_SLURM_TRAP" = _slurm_on_exit ]; then
    if [ -n "${_SLURM_PREV_TRAP:-}" ]; then trap -- "$_SLURM_PREV_TRAP" EXIT; else trap - EXIT; fi
  fi
  if [ -n "${SLURM_CONF:-}" ] && _slurm_alive "${_SLURM_DAEMONS[1]:-}"; then
    scancel --full --quiet --user="$(id -un)" 2> /dev/null
    for ((t = SECONDS + 10; SECONDS < t; )); do
      [ -z "$(squeue -h -o %i 2> /dev/null)" ] && break
      sleep 0.2
    done
  fi
  # slurmd, slurmctld, munged: TERM, then KILL after 10 s
  for ((pid = ${#_SLURM_DAEMONS[@]} - 1; pid >= 0; pid--)); do
    kill -TERM "${_SLURM_DAEMONS[pid]}" 2> /dev/null
    for ((t = SECONDS + 10; SECONDS < t; )); do
      _slurm_alive "${_SLURM_DAEMONS[pid]}" || break
      sleep 0.2
    done
    kill -KILL "${_SLURM_DAEMONS[pid]}" 2> /dev/null
    wait "${_SLURM_DAEMONS[pid]}" 2> /dev/null
  done
  # job steps (slurmstepd outlives slurmd by design) and job processes
  for ((t = 0; t < 3; t++)); do
    left=$(slurm_leftovers | awk '{ print $1 }')
    [ -n "$left" ] || break
    kill -KILL $left 2> /dev/null
    sleep 0.5
  done
  rm -rf "$d"
  [ -n "${_SLURM_WATCHDOG:-}" ] && { kill "$_SLURM_WATCHDOG" 2> /dev/null; wait "$_SLURM_WATCHDOG" 2> /dev/null; }
  _SLURM_DAEMONS=() _SLURM_WATCHDOG=
  unset UK_SLURM_DIR SLURM_CONF
  return 0
}

slurm_wait_idle() {
  local timeout=${1:-60} t
  for ((t = SECONDS + timeout; SECONDS < t; )); do
    [ "$(sinfo -h -N -o %T 2> /dev/null)" = idle ] && return 0
    sleep 0.2
  done
  _slurm_log "node not idle after $timeout s: $(sinfo -h -N -o '%T %E' 2>&1)"
  return 1
}

slurm_wait_job() {
  local job=$1 timeout=${2:-120} t out
  for ((t = SECONDS + timeout; SECONDS < t; )); do
    out=$(squeue -h -j "$job" -o %i 2>&1) || { grep -q 'Invalid job id' <<< "$out" && return 0; }
    [ -z "$out" ] && return 0
    sleep 0.2
  done
  _slurm_log "job $job still queued after $timeout s: $(squeue -j "$job" 2>&1)"
  return 1
}

slurm_job_state() {
  local id=$1 state job task
  state=$(scontrol -o show job "$id" 2> /dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -1)
  if [ -z "$state" ] && [ -s "$UK_SLURM_DIR/jobcomp.txt" ]; then
    job=${id%%_*}
    task=; [ "$job" != "$id" ] && task=${id#*_}
    if [ -n "$task" ]; then
      state=$(grep -E "ArrayJobId=$job ArrayTaskId=$task " "$UK_SLURM_DIR/jobcomp.txt" | tail -1 | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
    else
      state=$(grep -E "^JobId=$job " "$UK_SLURM_DIR/jobcomp.txt" | tail -1 | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
    fi
  fi
  [ -n "$state" ] && echo "$state"
}

slurm_task_states() {
  local job=$1 out
  out=$(scontrol -o show job "$job" 2> /dev/null |
    sed -n 's/.* ArrayTaskId=\([0-9]*\) .* JobState=\([A-Z_]*\) .*/\1 \2/p')
  if [ -z "$out" ] && [ -s "${UK_SLURM_DIR:-}/jobcomp.txt" ]; then
    out=$(sed -n "s/.* JobState=\([A-Z_]*\) .* ArrayJobId=$job ArrayTaskId=\([0-9]*\) .*/\2 \1/p" "$UK_SLURM_DIR/jobcomp.txt")
  fi
  [ -n "$out" ] && sort -n -u <<< "$out"
}

slurm_task_pids() {
  local job=$1 task=$2 d=${UK_SLURM_DIR:-} p e
  local -a env
  [ -n "$d" ] || return 1
  for p in /proc/[0-9]*; do
    env=()
    { mapfile -d '' env < "$p/environ"; } 2> /dev/null
    e=" ${env[*]} "
    [[ $e == *" SLURM_CONF=$d/slurm.conf "* && $e == *" SLURM_ARRAY_JOB_ID=$job "* &&
       $e == *" SLURM_ARRAY_TASK_ID=$task "* ]] && echo "${p#/proc/}"
  done
  return 0
}

slurm_kill_task() {
  local pids
  pids=$(slurm_task_pids "$1" "$2")
  [ -n "$pids" ] || { _slurm_log "no process of array task $1_$2 is running"; return 1; }
  kill -KILL $pids 2> /dev/null
  echo $pids
}
