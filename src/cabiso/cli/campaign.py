"""``cabiso campaign plan|run|merge``: a grid of seismic runs, split into shards.

``plan FILE`` shows the grid of a campaign file (:mod:`cabiso.campaign`), its number of
cases, an estimate of the work and a suggested number of shards. ``run FILE --shard K/N
--out DIR`` runs shard K of N (default 1/1: everything) and writes
``DIR/shard-K-of-N.csv`` and its sidecar ``.json``; shards are independent processes
that may run on different machines writing into one shared folder (see
:mod:`cabiso.campaign` for a SLURM job array and GNU parallel). ``merge FILE DIR``
checks every shard of the folder against the campaign file (hash, case ids, parameter
values, each CSV's SHA-256) and that it holds every case exactly once, and prints the summary
(worst peak displacement, fraction of cases over the stroke, best and worst
acceleration ratio, peak displacement range per varied parameter); ``--out FILE.csv``
writes the merged table (outside the runs folder). ``--force`` replaces files of the
same names that cabiso did not write.

Each shard writes only its own two files (atomically), never the whole folder, so
shards running at the same time cannot disturb one another.

Running on many machines
------------------------
The shards are independent processes that share nothing but the output folder.
A SLURM job array, 1-based to match ``--shard K/N``::

    #!/bin/sh
    #SBATCH --array=1-20
    #SBATCH --cpus-per-task=8
    cabiso campaign run design.toml --shard $SLURM_ARRAY_TASK_ID/20 --out /shared/runs

then, once all have finished, ``cabiso campaign merge design.toml /shared/runs --out
table.csv`` (a missing, failed or edited shard is named). Several workstations sharing
a folder, with GNU parallel::

    parallel -S host1,host2,host3 --workdir /shared/study \\
        cabiso campaign run design.toml --shard {}/12 --out runs ::: $(seq 12)

or on one machine, one process per shard and one thread each::

    seq 4 | xargs -P 4 -I{} cabiso campaign run design.toml --shard {}/4 --workers 1 --out runs

A shard that failed is simply run again with the same ``--shard K/N``; its files are
replaced whole. ``cabiso campaign plan`` tells the number of cases and suggests N.

On a Dask cluster
-----------------
With ``cabiso[dask]`` installed, ``--dask local:N`` runs the cases on a LocalCluster of
N worker processes on this machine, ``--dask tcp://HOST:PORT`` on the cluster of that
scheduler and ``--dask-scheduler-file FILE`` on the one of a scheduler file, so one
campaign runs on a laptop, on a pool of workstations (``dask scheduler`` on one,
``dask worker tcp://HOST:8786`` on each) or on a cluster started by dask-jobqueue,
dask-mpi or Kubernetes::

    dask scheduler --scheduler-file /shared/sched.json &      # or a jobqueue cluster
    srun dask worker --scheduler-file /shared/sched.json &
    cabiso campaign run design.toml --dask-scheduler-file /shared/sched.json --out runs

Dask schedules, balances and retries the batches (:mod:`cabiso.campaign.cluster`); the
workers need cabiso and the same Python packages, not the record files. A scheduler
that does not answer within 5 s ends the command with one line (status 2).

Resuming
--------
Either way, the rows of a running shard are kept in ``DIR/shard-K-of-N.partial.csv``
as they come; a run that was stopped or died is resumed by the same command, which
runs only the cases not yet there (:mod:`cabiso.campaign.journal`). The shard's CSV
is the same, byte for byte, however it was run.
"""

from __future__ import annotations

import re
import sys
import time
from pathlib import Path

from . import common


def _shard(text: str):
    """argparse type: ``K/N`` -> (K, N), 1 <= K <= N."""
    import argparse

    match = re.fullmatch(r"\s*(\d+)\s*/\s*(\d+)\s*", text)
    if not match:
        raise argparse.ArgumentTypeError(f"must be K/N with whole numbers (e.g. 2/8), "
                                         f"got {text!r}")
    k, n = int(match[1]), int(match[2])
    if not 1 <= k <= n:
        raise argparse.ArgumentTypeError(f"need 1 <= K <= N (K counts from 1), got {text}")
    return k, n


def _dask(text: str):
    """argparse type: ``local``, ``local:N`` -> ("local", N or None); ``SCHEME://...`` ->
    ("address", text)."""
    import argparse

    match = re.fullmatch(r"local(?::(\d+))?", text.strip())
    if match:
        workers = int(match[1]) if match[1] else None
        if workers is not None and not 1 <= workers <= common.WORKERS.high:
            raise argparse.ArgumentTypeError(f"local:N needs 1 <= N <= "
                                             f"{common.WORKERS.high:g}, got {text}")
        return "local", workers
    if re.fullmatch(r"[a-z][a-z0-9+.-]*://\S+", text.strip()):
        return "address", text.strip()
    raise argparse.ArgumentTypeError(f"must be local, local:N or a scheduler address such "
                                     f"as tcp://HOST:8786, got {text!r}")


#: What ``cabiso campaign --help`` says of the command.
DESCRIPTION = ("A campaign file describes a grid of seismic runs (cabinet/isolator variants "
               "x records x scale factors). Plan it, run it whole or as shards on many "
               "machines, and merge the shards into one table.")


def add_parser(subparsers):
    p = subparsers.add_parser("campaign", description=DESCRIPTION,
                              help="many cabinets x records x scale factors, in shards")
    actions = p.add_subparsers(dest="action", metavar="ACTION", required=True)

    plan = _action(actions, "plan", run_plan, "the grid, the number of cases, a shard count",
                   "Read and check a campaign file and show its grid (cabinet variants x "
                   "records x scale factors), the number of cases, an estimate of the work "
                   "in core-seconds and a suggested number of shards.")
    common.add_json(plan)

    run = _action(actions, "run", run_shard, "run one shard (default: all cases)",
                  "Run the cases of shard K of N (case i belongs to shard i mod N + 1) and "
                  "write DIR/shard-K-of-N.csv and its sidecar .json, each atomically; shards "
                  "are independent processes that may share DIR.")
    run.add_argument("--shard", type=_shard, default=(1, 1), metavar="K/N",
                     help="run shard K of N, 1 <= K <= N (default 1/1); case i goes to "
                          "shard i mod N + 1")
    run.add_argument("--workers", type=common.WORKERS, metavar="N",
                     help="threads (default: all CPUs); not with --dask")
    dask = run.add_mutually_exclusive_group()
    dask.add_argument("--dask", type=_dask, metavar="local[:N]|tcp://HOST:PORT",
                      help="run on Dask (cabiso[dask]): a LocalCluster of N worker "
                           "processes (default: one per CPU), or the cluster of that "
                           "scheduler")
    dask.add_argument("--dask-scheduler-file", metavar="FILE",
                      help="run on the Dask cluster of this scheduler file (as "
                           "dask-jobqueue or dask scheduler --scheduler-file write it)")
    run.add_argument("--out", metavar="DIR", required=True,
                     help="folder shared by the shards: writes shard-K-of-N.csv and .json")
    common.add_json(run)
    common.add_force(run)

    merge = _action(actions, "merge", run_merge,
                    "merge the shards of a folder, checked against the campaign file",
                    "Check every shard of DIR against the campaign FILE (its hash, case ids "
                    "and parameter values, recomputed from FILE, and each CSV's SHA-256 "
                    "recorded in its sidecar), then print a summary and optionally write "
                    "the merged table.", file_help="the campaign file (TOML) the shards ran")
    merge.add_argument("folder", metavar="DIR", help="folder of shard-K-of-N files")
    merge.add_argument("--out", metavar="FILE.csv",
                       help="write the merged table there (outside DIR)")
    common.add_json(merge)
    common.add_force(merge)


def _action(actions, name, func, summary, description, file_help="campaign file (TOML)"):
    """The parser of one action, with its campaign file argument."""
    parser = actions.add_parser(name, help=summary, description=description)
    parser.add_argument("file", metavar="FILE", help=file_help)
    parser.set_defaults(func=func)
    return parser


def run_plan(args) -> int:
    from ..campaign.file import load_campaign

    plan = load_campaign(args.file).plan()
    scale_to = plan.get("scale_to")
    levels = (common.counted(plan["runs_per_record"], "target") + f" of {scale_to['column']}"
              if scale_to else common.counted(plan["runs_per_record"], "scale factor"))
    lines = [f"campaign {plan['campaign']!r} ({args.file}, hash {plan['campaign_hash'][:12]})",
             (f"{common.counted(plan['cases'], 'case')} = "
              f"{common.counted(plan['variants'], 'cabinet variant')} x "
              f"{common.counted(plan['records'], 'record')} x {levels}")]
    for name, values in plan["vary"].items():
        lines.append(f"  {name}: {', '.join(f'{v:g}' for v in values)}")
    lines.append(f"  records: {', '.join(plan['record_labels'])}")
    if scale_to:
        lines.append(f"  {scale_to['column']}: "
                     f"{', '.join(f'{v:g}' for v in scale_to['targets'])}")
    else:
        lines.append(f"  scales: {', '.join(f'{v:g}' for v in plan['scales'])}")
    if "sa_period_s" in plan:
        period = plan["sa_period_s"]
        where = f"{period:g} s" if not isinstance(period, str) \
            else "each variant's effective period at its stroke"
        lines.append(f"  SA (true absolute, not pseudo) at {where}, "
                     f"{100 * plan['sa_damping']:g} % damping")
    synthesis = plan["estimated_synthesis_core_s"]
    lines.append(f"work: {plan['samples']:.3g} samples, about {plan['estimated_core_s']:.3g} "
                 "core-seconds"
                 + (f" ({synthesis:.3g} of them synthesising the motions)" if synthesis else "")
                 + f"; suggested shards: {plan['suggested_shards']} "
                 f"(cabiso campaign run {args.file} --shard K/{plan['suggested_shards']} "
                 "--out DIR)")
    common.emit(args, plan, "\n".join(lines))
    return 0


def _client(args):
    """The Dask client of ``--dask``/``--dask-scheduler-file``."""
    from ..campaign.cluster import dask_client
    from ..parallel import default_workers

    if args.dask_scheduler_file is not None:
        return dask_client(scheduler_file=args.dask_scheduler_file)
    kind, value = args.dask
    if kind == "local":
        return dask_client(local_workers=value or default_workers())
    return dask_client(address=value)


def run_shard(args) -> int:
    import contextlib

    from ..campaign.file import load_campaign
    from ..campaign.run import check_shard_files

    k, n = args.shard
    on_dask = args.dask is not None or args.dask_scheduler_file is not None
    if on_dask and args.workers is not None:
        from ..errors import InputError
        raise InputError("--workers is for a run in this process; with --dask the "
                         "cluster's workers run the cases")
    out = common.check_output_folder(args.out)
    with common.force_advice():
        if out.is_dir():
            check_shard_files(out, k, n, force=args.force)
    with contextlib.ExitStack() as stack:
        client = warm = None
        if on_dask:
            from ..campaign.cluster import warm_up
            client = stack.enter_context(_client(args))
            warm = warm_up(client)   # the workers start while the campaign is read
        return _run_shard(args, load_campaign(args.file), client, warm)


def _run_shard(args, campaign, client, warm) -> int:
    """Shard K/N of ``campaign`` run, in this process or on the cluster of ``client``."""
    from ..campaign.journal import Journal
    from ..campaign.run import run_cases

    k, n = args.shard
    journal = Journal(args.out, campaign, k, n)
    cases = journal.cases
    pairs = len({(c.variant, c.record) for c in cases})
    common.message(f"campaign {campaign.name!r}: shard {k}/{n}, {len(cases)} of "
                   f"{common.counted(len(campaign.cases()), 'case')} "
                   f"({common.counted(pairs, 'cabinet-record run')})")
    if journal.discarded:
        common.message(f"{journal.path}: from another campaign (or an edited one): "
                       "replaced, all cases run")
    if journal.resumed:
        common.message(f"resuming: {common.counted(journal.resumed, 'case')} already in {journal.path}, "
                       f"{len(journal.remaining)} to run")
    label = f"shard {k}/{n}"
    start = time.perf_counter()
    dask_run = None
    try:
        journal.lock()
        if client is not None:
            dask_run = run_on_dask(client, campaign, journal, label, warm)
        else:
            run_cases(campaign, journal.remaining, workers=args.workers, progress=label,
                      on_rows=journal.append)
    except KeyboardInterrupt as exc:
        kept = journal.abandon()
        if not kept:
            raise
        import signal
        signum = exc.args[0] if exc.args and isinstance(exc.args[0], int) else signal.SIGINT
        print(f"{args.prog}: interrupted ({signal.Signals(signum).name}); {kept} of "
              f"{common.counted(len(cases), 'case')} kept in {journal.path}: the same command resumes",
              file=sys.stderr)
        return 128 + signum
    except Exception as exc:
        from ..campaign.cluster import ClusterError
        if not isinstance(exc, ClusterError):
            journal.discard()
            raise
        kept = journal.abandon()
        print(f"{args.prog}: error: {exc}; {kept} of {common.counted(len(cases), 'case')} kept"
              + (f" in {journal.path}: the same command resumes" if kept else ""),
              file=sys.stderr)
        return 1
    except BaseException:
        journal.abandon()
        raise
    elapsed = time.perf_counter() - start
    with common.force_advice():
        path = journal.finish(elapsed_s=elapsed, force=args.force)
    ran = len(cases) - journal.resumed
    common.message(f"shard {k}/{n}: {common.counted(ran, 'case')} in {elapsed:.2f} s"
                   + (f" ({journal.resumed} resumed)" if journal.resumed else ""))
    data = {"campaign": campaign.name, "campaign_hash": campaign.campaign_hash,
            "shard": k, "shards": n, "cases": len(cases), "elapsed_s": elapsed,
            "csv": str(path), "sidecar": str(path.with_suffix(".json"))}
    if journal.resumed:
        data["resumed_cases"] = journal.resumed
    if dask_run is not None:
        data["dask"] = dask_run.to_dict()
    common.emit(args, data, f"wrote {path} and {path.with_suffix('.json').name} "
                            f"({common.counted(len(cases), 'case')}, {elapsed:.2f} s)")
    return 0


def run_on_dask(client, campaign, journal, label, warm):
    """The journal's remaining cases run on the cluster of ``client``."""
    from ..campaign.cluster import run_on_dask as run

    def started(info):
        common.message(f"dask: {info.workers} workers ({info.threads} threads) at "
                       f"{client.scheduler.address}; per-task overhead "
                       f"{1e3 * info.overhead_s:.2f} ms, {info.batches} tasks of up to "
                       f"{common.counted(info.batch_size, 'case')}")

    return run(client, campaign, journal.remaining, on_rows=journal.append,
               progress=label, on_start=started, warm=warm)


def _check_table_out(out: str, folder: str, force: bool) -> Path:
    """The merged table's path, checked: writable, not cabiso's to refuse, not in DIR."""
    import os

    from ..errors import InputError
    from ..io.guard import check_output_file
    if out.strip() and Path(os.path.realpath(out)).is_relative_to(os.path.realpath(folder)):
        raise InputError(f"--out {out}: inside the runs folder {folder}, where it could "
                         "replace a shard; write the table elsewhere")
    with common.force_advice():
        return check_output_file(out, force=force)


def run_merge(args) -> int:
    from ..campaign.file import load_campaign
    from ..campaign.table import merge, table_columns, table_text
    from ..io.guard import output_files

    out = _check_table_out(args.out, args.folder, args.force) if args.out is not None else None
    campaign = load_campaign(args.file)
    table = merge(campaign, args.folder)
    summary = table.to_dict()
    if out is not None:
        with common.force_advice(), output_files([args.out], force=args.force) as (tmp,):
            tmp.write_text(table_text(list(table.rows), table_columns(campaign)),
                           encoding="utf-8")
        summary["out"] = str(args.out)
    common.emit(args, summary, _human(summary))
    return 0


def _case(c) -> str:
    params = ", ".join(f"{k} {c[k]:g}" for k in c
                       if k not in ("case_id", "record", "scale", "acceleration_ratio",
                                    "peak_relative_displacement_m"))
    return f"{c['case_id']} ({params + ', ' if params else ''}{c['record']}, SF {c['scale']:g})"


def _human(s) -> str:
    w = s["worst_peak_displacement"]
    lines = [(f"campaign {s['campaign']!r}: {common.counted(s['cases'], 'case')} from "
              f"{common.counted(s['shards'], 'shard')}, complete"),
             f"worst peak displacement {1e3 * w['peak_relative_displacement_m']:.2f} mm: "
             + _case(w),
             (f"stroke exceeded in {s['stroke_exceeded_cases']} of {common.counted(s['cases'], 'case')} "
              f"({100 * s['stroke_exceeded_fraction']:.1f} %)")]
    for tag in ("best", "worst"):
        c = s[f"{tag}_acceleration_ratio"]
        if c is not None:
            lines.append(f"{tag} acceleration ratio (peak ground / peak cabinet) "
                         f"{c['acceleration_ratio']:.3f}: {_case(c)}")
    lines.append(f"largest energy balance error {s['max_energy_balance_error']:.1e}")
    lines.append("peak displacement [mm], min-max, per value:")
    for name, entries in s["by_parameter"].items():
        cells = [f"{e['value']:g}" if not isinstance(e["value"], str) else e["value"]
                 for e in entries]
        lines.append(f"  {name}: " + "; ".join(
            f"{c}: {1e3 * e['min_peak_relative_displacement_m']:.2f}-"
            f"{1e3 * e['max_peak_relative_displacement_m']:.2f}"
            for c, e in zip(cells, entries)))
    if "out" in s:
        lines.append(f"wrote {s['out']}")
    return "\n".join(lines)
