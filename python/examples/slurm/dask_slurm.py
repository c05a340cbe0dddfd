"""A sweep or a detection campaign on a Slurm cluster through dask-jobqueue (pip install
dask-jobqueue): each Slurm job is one Dask worker of 1 process x CORES threads; the client
(this script, e.g. on the login node) writes OUT as the cases finish, so rerunning it with the
same OUT resumes.

    python dask_slurm.py sweeps/fault-1000.toml --out /scratch/sweep --jobs 16 --cores 8
    python dask_slurm.py campaigns/paper-robust.toml --evaluate --out /scratch/pr --jobs 16

The worker jobs run this same Python (sys.executable), so it and OUT must be on a shared
filesystem, and the ftc package installed there. They are cancelled when the sweep ends.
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
    p.add_argument("sweep", help="the sweep file (with --evaluate: the campaign file)")
    p.add_argument("--evaluate", action="store_true", help="the file is a detection campaign: ftc evaluate's files and report")
    p.add_argument("--out", required=True, help="the output folder (as ftc sweep --out); an unfinished one is resumed")
    p.add_argument("--jobs", type=int, default=4, help="worker jobs (default 4)")
    p.add_argument("--cores", type=int, default=8, help="cores per job, one worker thread each (default 8)")
    p.add_argument("--memory", help="memory per job, e.g. 16GB (default: 1GB per core)")
    p.add_argument("--walltime", default="01:00:00", help="time limit per job (default 01:00:00)")
    p.add_argument("--partition", help="sbatch --partition (default: the cluster's default)")
    p.add_argument("--account", help="sbatch --account")
    p.add_argument("--log-directory", help="folder for the worker jobs' Slurm output (default: the current folder)")
    a = p.parse_args()
    # Threads, not processes: the Rust runner releases the GIL, so one process per job suffices.
    cluster = SLURMCluster(
        cores=a.cores,
        processes=1,
        memory=a.memory or f"{a.cores}GB",
        walltime=a.walltime,
        queue=a.partition,
        account=a.account,
        log_directory=a.log_directory,
        job_extra_directives=["--requeue"],
    )
    with cluster, Client(cluster) as client:  # leaving it cancels the worker jobs
        cluster.scale(jobs=a.jobs)
        client.wait_for_workers(1)  # as long as Slurm keeps the jobs queued
        if a.evaluate:
            report = ftc.evaluate(a.sweep, a.out, client=client, resume=True, progress=False)
            print(f"{report['runs']} runs in {a.out}/runs.csv; report in {a.out}/report.md")
        else:
            table = ftc.sweep(a.sweep, client=client, out=a.out, resume=True)
            print(f"{table.num_rows} cases in {a.out}/results.csv")


if __name__ == "__main__":
    main()
