"""md.batch: denoise many files, serially, on N threads, or one task per file on a Dask cluster.

Every file is read, denoised and written with the library, losslessly as `meshdenoise batch`
(attributes and polygons written through, stored normals recomputed; outputs are written to a
temporary file and renamed, so an output that exists is complete), then a sidecar OUTPUT.json
records the method, parameters and result. On a re-run a file whose output and sidecar exist with
the same method and parameters is skipped (resume). A file that fails is reported with its error and the
others go on. The summary (per file status plus counts) is returned and written to
OUTPUT_DIR/batch-summary.json.
"""
from __future__ import annotations

import json
import os
import time
from typing import Any, Callable, Dict, Iterable, List, Optional, Union

NATIVE = (".obj", ".off", ".ply", ".stl")
SUMMARY = "batch-summary.json"


def _inputs(inputs) -> List[str]:
    """A directory (its mesh files, sorted), a text file listing paths (one a line, relative to
    the list's folder), or an iterable of paths."""
    if isinstance(inputs, (str, os.PathLike)):
        path = os.fspath(inputs)
        if os.path.isdir(path):
            return sorted(os.path.join(path, n) for n in os.listdir(path)
                          if os.path.splitext(n)[1].lower() in NATIVE
                          and os.path.isfile(os.path.join(path, n)))
        if os.path.splitext(path)[1].lower() in NATIVE:
            return [path]
        base = os.path.dirname(path)
        with open(path, encoding="utf-8") as f:
            lines = [line.strip() for line in f]
        return [line if os.path.isabs(line) else os.path.join(base, line)
                for line in lines if line and not line.startswith("#")]
    return [os.fspath(p) for p in inputs]


def _sidecar(output):
    return output + ".json"


def _finished(output, method, parameters):
    try:
        with open(_sidecar(output), encoding="utf-8") as f:
            previous = json.load(f)
    except (OSError, ValueError):
        return False
    return (os.path.exists(output) and previous.get("method") == method
            and previous.get("parameters") == parameters)


def run_one(source: str, output: str, method: str, preset: Optional[str], params: Dict[str, Any],
            parameters: Dict[str, Any], binary: bool = False, resume: bool = True) -> Dict[str, Any]:
    """Denoises one file; never raises for the file's own problems (status "failed" with the
    error). Module-level so that Dask can ship it to workers by reference."""
    import meshdenoise as md

    status: Dict[str, Any] = {"input": source, "output": output}
    if resume and _finished(output, method, parameters):
        status["status"] = "skipped"
        return status
    t0 = time.perf_counter()
    try:
        mesh = md.read(source)
        r = md.denoise(mesh.V, mesh.F, method=method, preset=preset, **params)
        # Lossless as the CLI's batch: attributes and polygons go through, normals recomputed.
        dropped = md._write(output, mesh.with_vertices(r.V), None, binary, False)
        record = {"input": source, "output": output, "method": r.method, "preset": r.preset,
                  "parameters": r.parameters, "vertices": int(len(r.V)), "faces": int(len(mesh.F)),
                  "iterations": r.iterations, "residual": r.residual, "seconds": r.seconds}
        tmp = _sidecar(output) + f".tmp{os.getpid()}"
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(record, f)
        os.replace(tmp, _sidecar(output))
        status.update(status="done", iterations=r.iterations, residual=r.residual,
                      seconds=r.seconds, dropped="; ".join(dropped))
    except Exception as e:  # per-file failure: reported, the batch goes on
        status.update(status="failed", error=f"{type(e).__name__}: {e}")
    status["wall_seconds"] = time.perf_counter() - t0
    return status


def _line(s):
    if s["status"] == "done":
        return f"done     {s['input']} -> {s['output']} ({s['iterations']} iterations, {s['seconds']:.2f} s)"
    if s["status"] == "skipped":
        return f"skipped  {s['input']} ({s['output']} is up to date)"
    return f"FAILED   {s['input']}: {s['error']}"


def batch(inputs: Union[str, os.PathLike, Iterable[Union[str, os.PathLike]]],
          output_dir: Union[str, os.PathLike], method: str = "aso", preset: Optional[str] = None,
          jobs: int = 1, client: Any = None, extension: Optional[str] = None, binary: bool = False,
          resume: bool = True, status: Optional[Callable[[str], Any]] = None,
          **params) -> Dict[str, Any]:
    """Denoise many mesh files into `output_dir` with one method and one set of parameters.

    inputs: a directory (its .obj/.off/.ply/.stl files), a text file listing paths, or paths.
    Outputs are OUTPUT_DIR/<input name>, or with `extension` (".ply") instead of the input's.
    jobs: files denoised at once on threads of this process (the GIL is released while each one
    computes). client: a dask.distributed.Client: one task per file on its cluster instead (the
    workers need `import meshdenoise` and access to the paths). resume: skip files whose output
    and OUTPUT.json sidecar exist with the same method and parameters. status: called with one
    line per file as it finishes (e.g. print). Other keywords are the method's parameters, as
    for denoise(), checked before any file is touched.

    Returns {"files": [per-file status dicts: input, output, status ("done", "skipped" or
    "failed"), error, iterations, residual, seconds, dropped (what the output format could not
    hold, "; "-separated)], "done": n, "skipped": n, "failed": n,
    "seconds": wall time, "method", "parameters", "interrupted"}, also written to
    OUTPUT_DIR/batch-summary.json. On Ctrl-C the files not started are cancelled, those running
    finish, and the summary of what was done ("interrupted": True) is written before
    KeyboardInterrupt propagates; a re-run with resume=True takes up the rest.
    """
    from . import _core

    t0 = time.perf_counter()
    parameters = _core.options(method, preset, params)  # raises before any work
    sources = _inputs(inputs)
    output_dir = os.fspath(output_dir)
    os.makedirs(output_dir, exist_ok=True)
    outputs = []
    for s in sources:
        name = os.path.basename(s)
        if extension:
            name = os.path.splitext(name)[0] + (extension if extension.startswith(".") else "." + extension)
        outputs.append(os.path.join(output_dir, name))
    seen: Dict[str, str] = {}
    for s, o in zip(sources, outputs):
        if o in seen:
            raise ValueError(f"inputs {seen[o]} and {s} would both be written to {o}")
        seen[o] = s
    if jobs < 1:
        raise ValueError(f"jobs = {jobs} must be at least 1")

    args = [(s, o, method, preset, dict(params), parameters, binary, resume)
            for s, o in zip(sources, outputs)]
    results: List[Optional[Dict[str, Any]]] = [None] * len(args)

    def finished(i, r):
        results[i] = r
        if status is not None:
            status(_line(r))

    interrupted = False
    try:
        if client is not None:
            from distributed import as_completed
            futures = {client.submit(run_one, *a, pure=False, key=f"meshdenoise-{i}-{os.path.basename(a[0])}"): i
                       for i, a in enumerate(args)}
            for future in as_completed(list(futures)):
                i = futures[future]
                try:
                    finished(i, future.result())
                except Exception as e:  # the task itself died (worker lost, unpicklable, ...)
                    finished(i, {"input": args[i][0], "output": args[i][1], "status": "failed",
                                 "error": f"{type(e).__name__}: {e}"})
        elif jobs == 1:
            for i, a in enumerate(args):
                finished(i, run_one(*a))
        else:
            _run_in_threads(args, jobs, finished)
    except KeyboardInterrupt:
        interrupted = True  # the files finished so far go into the summary, then it propagates

    files = [r for r in results if r is not None]
    summary = {"method": method, "preset": preset, "parameters": parameters, "files": files,
               "done": sum(r["status"] == "done" for r in files),
               "skipped": sum(r["status"] == "skipped" for r in files),
               "failed": sum(r["status"] == "failed" for r in files),
               "seconds": time.perf_counter() - t0, "interrupted": interrupted}
    tmp = os.path.join(output_dir, SUMMARY + f".tmp{os.getpid()}")
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=1)
    os.replace(tmp, os.path.join(output_dir, SUMMARY))
    if interrupted:
        raise KeyboardInterrupt
    return summary


def _run_in_threads(args, jobs, finished):
    """run_one over args on `jobs` threads. On Ctrl-C the files not started are cancelled and
    those running are waited for (a worker thread's run cannot be interrupted) and recorded."""
    from concurrent.futures import ThreadPoolExecutor, as_completed
    pool = ThreadPoolExecutor(max_workers=jobs)
    futures = {pool.submit(run_one, *a): i for i, a in enumerate(args)}
    recorded = set()
    try:
        for future in as_completed(futures):
            finished(futures[future], future.result())
            recorded.add(future)
    except KeyboardInterrupt:
        pool.shutdown(wait=True, cancel_futures=True)
        for future, i in futures.items():
            if future not in recorded and future.done() and not future.cancelled():
                finished(i, future.result())
        raise
    pool.shutdown(wait=True)
