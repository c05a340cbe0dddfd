"""A sweep on a Slurm cluster through dask-jobqueue (pip install dask-jobqueue): each Slurm
job is one Dask worker of 1 process x CORES threads; the client (this script, e.g. on the
login node) writes OUT as the cases finish, so rerunning it with the same OUT resumes.

    python dask_slurm.py sweeps/fault-1000.toml /scratch/sweep --jobs 16 --cores 8
"""

import argparse

import ftc

try:
    from dask.distributed import Client
    from dask_jobqueue import SLURMCluster
except ImportError as e:  # not needed for the rest of the package
    raise SystemExit(f"dask_slurm.py needs dask-jobqueue and distributed: pip install dask-jobqueue ({e})")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("sweep")
    p.add_argument("out")
    p.add_argument("--jobs", type=int, default=4)
    p.add_argument("--cores", type=int, default=8)
    p.add_argument("--walltime", default="01:00:00")
    a = p.parse_args()
    # Threads, not processes: the Rust runner releases the GIL, so one process per job suffices.
    cluster = SLURMCluster(cores=a.cores, processes=1, memory=f"{a.cores}GB", walltime=a.walltime, job_extra_directives=["--requeue"])
    cluster.scale(jobs=a.jobs)
    with Client(cluster) as client:
        client.wait_for_workers(1)
        table = ftc.sweep(a.sweep, client=client, out=a.out, resume=True)
        print(f"{table.num_rows} cases in {a.out}/results.csv")


if __name__ == "__main__":
    main()
