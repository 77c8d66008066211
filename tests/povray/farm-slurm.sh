#!/bin/sh
# farm-slurm.sh - make check-farm: povray-farm --engine slurm on a one-node
# Slurm cluster started here (munged, slurmctld, slurmd on localhost, as
# root; Debian's slurm-wlm and munge are installed if missing), 3 and 7
# strips as job arrays with the reduce and stitch steps as dependent jobs,
# each stitched image against the one-machine frame-mode render, and an
# animation of 2 frames as one array task per frame; the daemons are
# stopped again at the end.
. "$(dirname "$0")/common.sh"

require_patched
require_tool idiff "openimageio-tools"
require_tool oiiotool "openimageio-tools"
[ "$(id -u)" = 0 ] || skip "needs root (installs and starts munged, slurmctld and slurmd)"

if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
	echo "installing slurm-wlm and munge"
	DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >apt.log 2>&1 ||
		{ tail -n 20 apt.log; hard_error "cannot install slurm-wlm and munge"; }
fi

farm=$(dirname "$POVRAY_PATCHED")/povray-farm
POVRAY=$POVRAY_PATCHED
export POVRAY

# the cluster's files all live in the scratch directory; the test's output
# too, which the jobs (running as root on this node) share with it
node=$(hostname -s)
mkdir -p munge spool state log
chmod 700 munge
key=munge/munge.key
dd if=/dev/urandom of=$key bs=1024 count=1 2>/dev/null
chmod 400 $key
cat >slurm.conf <<EOF
ClusterName=flipaa-check
SlurmctldHost=$node
AuthType=auth/munge
AuthInfo=socket=$scratch/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/slurmctld.pid
SlurmdPidFile=$scratch/slurmd.pid
SlurmctldLogFile=$scratch/log/slurmctld.log
SlurmdLogFile=$scratch/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=$node CPUs=$(nproc) State=UNKNOWN
PartitionName=farm Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
SLURM_CONF=$scratch/slurm.conf
export SLURM_CONF

stop_cluster() {
	for f in slurmd.pid slurmctld.pid munge/munged.pid; do
		if [ -f "$scratch/$f" ]; then
			kill "$(cat "$scratch/$f")" 2>/dev/null
		fi
	done
	sleep 1
	rm -rf "$scratch"
}
trap stop_cluster EXIT

munged --force --socket="$scratch/munge/munge.socket" --key-file="$scratch/$key" \
	--pid-file="$scratch/munge/munged.pid" --log-file="$scratch/log/munged.log" \
	--seed-file="$scratch/munge/seed" || hard_error "munged did not start"
slurmctld -f "$SLURM_CONF" || hard_error "slurmctld did not start (log/slurmctld.log)"
slurmd -f "$SLURM_CONF" || hard_error "slurmd did not start (log/slurmd.log)"
# wait for the node to come up
up=no
for _ in $(seq 1 60); do
	if sinfo -h -o '%t' 2>/dev/null | grep -q '^idle'; then up=yes; break; fi
	sleep 1
done
if [ "$up" != yes ]; then
	sinfo; tail -n 20 log/slurmctld.log log/slurmd.log
	hard_error "the Slurm node did not become idle"
fi
pass "one-node Slurm up: $(sinfo -h -o '%P %D %t %N')"

scene=$TEST_SCENES/edges.pov
for preset in fast high; do
	ref=ref-$preset
	render "$POVRAY_PATCHED" $ref.log +I"$scene" +W96 +H72 +A0.3 +AM4 +AP$preset +WT1 +O$ref.png ||
		{ fail "$ref: render failed"; continue; }
	for strips in 3 7; do
		out=slurm-$preset-$strips
		if "$farm" --strips $strips --engine slurm --jobs 4 -- +I"$scene" +W96 +H72 +A0.3 +AM4 +AP$preset +WT1 \
			+O$out.png >$out.log 2>&1 && same_pixels $ref.png $out.png; then
			pass "slurm $preset: $strips strips = one machine ($(grep -c 'done in' $out.log) jobs reported done)"
		else
			fail "slurm $preset: $strips strips"
			cat $out.log
		fi
	done
done
grep -h 'slurm jobs' slurm-*.log | head -n 1

# an animation: one array task per frame
check_farm_animation "$farm" slurm 2 +A0.3 +AM4
finish
