#!/bin/bash
# Example batch job (Slurm) for an ensemble on a cluster: 48 members (3 velocities x 16 seeds) of
# a paper case spread over the ranks of 2 nodes; rank 0 hands out members as ranks free up and
# writes the aggregate. Every rank runs one member at a time as a child `run` process, so ask for
# one task per core. The ensemble folder must be on a file system all nodes see (members write
# there directly). Submit with: sbatch scripts/ensemble_job.slurm
# PBS / LSF: the same mpirun line under their resource requests (e.g. #PBS -l nodes=2:ppn=24).
#SBATCH --job-name=afloc-ensemble
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=24
#SBATCH --time=12:00:00
#SBATCH --output=afloc-ensemble-%j.log
set -euo pipefail
exe=${AFLOC_EXE:-$HOME/asphaltene-floc/build/bin/asphaltene-floc}
case_file=${AFLOC_CASE:-$HOME/asphaltene-floc/cases/paper_u075.nml}
out=${AFLOC_ENSEMBLE:-$PWD/ensembles/velocity-$SLURM_JOB_ID}
# Checkpoints every 10 us of simulated time: a job that hits its time limit loses at most that.
if [ -d "$out" ]; then
  # a resubmitted job resumes: finished members are kept, the others continue from checkpoints
  mpirun "$exe" ensemble --restart "$out"
else
  mpirun "$exe" ensemble "$case_file" --seeds 16 --ensemble-seed 2026 \
    --set fluid.bulk_velocity_m_per_s=0.5,0.75,1.0 --set checkpoint.interval_s=1e-5 \
    --output "$out"
fi
"$exe" sweep "$out" --out "$out/sweep"
