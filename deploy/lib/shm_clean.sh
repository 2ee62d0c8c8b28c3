# Sourced by deploy/test.sh and deploy/demo.sh. Fast DDS leaves its shared-memory segments,
# port queues and semaphores in /dev/shm when a participant dies without cleaning up (every
# SIGKILL of the fault tests). A file that no live process has open or mapped belongs to a dead
# participant: remove it. Files of running participants (a demo beside the tests) are kept.
mrac_clean_shm() {
  local -A in_use=()
  local path pid
  for pid in /proc/[0-9]*; do
    while read -r path; do
      in_use["$path"]=1
    done < <( { grep -o '/dev/shm/[^ ]*' "$pid/maps" 2>/dev/null; \
                find "$pid/fd" -maxdepth 1 -type l -printf '%l\n' 2>/dev/null | grep '^/dev/shm/'; } )
  done
  local removed=0
  for path in /dev/shm/fastrtps_* /dev/shm/fast_datasharing_* /dev/shm/sem.fastrtps_*; do
    [[ -e "$path" && -z "${in_use[$path]:-}" ]] || continue
    rm -f -- "$path" && removed=$((removed + 1))
  done
  echo "mrac-arm: removed $removed stale Fast DDS file(s) from /dev/shm"
}
