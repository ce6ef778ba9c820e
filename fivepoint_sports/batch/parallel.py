"""Chunks run in local processes or on a Dask cluster, each yielded as it finishes."""

from __future__ import annotations

import os
from collections.abc import Iterator
from typing import Any, NamedTuple

import cv2

from ..courts.model import Court
from ..frames.result import FrameRecord
from .plan import Chunk
from .run import RunOptions, error_message, run_chunk


class ParallelError(RuntimeError):
    """A parallel run cannot start or go on (no dask, no scheduler, a worker process died)."""


class ChunkOutcome(NamedTuple):
    """A finished chunk: its position in the plan, its records and, where its calibration raised,
    the error (the records are those of the frames before it)."""

    position: int
    chunk: Chunk
    records: list[FrameRecord]
    error: str | None = None


#: how often (s) a worker looks whether the process that started it is still there
PARENT_POLL_S = 1.0


def _init_worker() -> None:  # pragma: no cover - runs in the worker processes
    import signal
    import threading

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and stops us
    cv2.setNumThreads(1)  # one process per core
    parent = os.getppid()
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True).start()


def _exit_with_parent(parent: int) -> None:  # pragma: no cover - runs in the worker processes
    """Exit this worker once its parent is gone (killed, even by SIGKILL, which it cannot
    handle): an orphaned worker would otherwise wait for tasks for ever."""
    import time

    while os.getppid() == parent:
        time.sleep(PARENT_POLL_S)
    os._exit(1)


class ParallelRunner:
    """Runs chunks in local processes (``workers``; 0 or None: one per CPU core) or, with
    ``scheduler`` (``tcp://host:port``), on a Dask distributed cluster, yielding each chunk as
    it finishes (any order)::

        with ParallelRunner(workers=4) as runner:
            for outcome in runner.run(plan_chunks(inputs, 500), court):
                ...

    Dask workers need fivepoint_sports installed and must read the inputs at the same
    (absolute) paths. :meth:`start` (or entering) raises :class:`ParallelError` when dask is
    not installed or the scheduler cannot be reached; leaving on an exception cancels the
    chunks not done and stops the local worker processes.
    """

    def __init__(self, workers: int | None = None, scheduler: str | None = None,
                 connect_timeout_s: float = 10.0) -> None:
        self.workers = workers or os.cpu_count() or 1
        self.scheduler = scheduler
        self.connect_timeout_s = connect_timeout_s
        self._pool: Any = None
        self._client: Any = None
        self._futures: set[Any] = set()  # submitted, not yet yielded

    def start(self) -> ParallelRunner:
        if self._pool is not None or self._client is not None:
            return self
        if self.scheduler is None:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            self._pool = ProcessPoolExecutor(self.workers,
                                             mp_context=multiprocessing.get_context("spawn"),
                                             initializer=_init_worker)
            return self
        try:
            import distributed
        except ImportError:
            raise ParallelError("--scheduler needs dask: pip install 'dask[distributed]' (or "
                                "the fivepoint-sports[dask] extra)") from None
        try:
            self._client = distributed.Client(self.scheduler,
                                              timeout=f"{self.connect_timeout_s}s")
        except Exception as exc:  # OSError, TimeoutError, ValueError (bad address), ...
            raise ParallelError(f"cannot reach the Dask scheduler at {self.scheduler}: "
                                f"{exc}") from None
        return self

    def __enter__(self) -> ParallelRunner:
        return self.start()

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> None:
        self.close(abort=exc_type is not None)

    def run(self, chunks: list[Chunk], court: Court | str, options: RunOptions | None = None,
            ) -> Iterator[ChunkOutcome]:
        """Submit every chunk, yield each as it completes. A chunk whose calibration raised
        comes with ``error`` and the records of its frames before it (the others stay undone: a
        resumed run does them)."""
        self.start()
        options = options or RunOptions()
        if self._client is not None:
            yield from self._run_dask(chunks, court, options)
            return
        from concurrent.futures import as_completed
        from concurrent.futures.process import BrokenProcessPool

        position = {}
        for i, chunk in enumerate(chunks):
            fut = self._pool.submit(run_chunk, chunk, court, options)
            position[fut] = i
            self._futures.add(fut)
        for fut in as_completed(position):
            i = position.pop(fut)
            self._futures.discard(fut)  # its records are the caller's now
            try:
                records, error = fut.result()
            except BrokenProcessPool as exc:
                raise ParallelError(f"a worker process died ({exc})") from None
            except Exception as exc:  # the task could not run or return (a pickling error)
                yield ChunkOutcome(i, chunks[i], [], error_message(exc))
                continue
            yield ChunkOutcome(i, chunks[i], records, error)

    def _run_dask(self, chunks: list[Chunk], court: Court | str,
                  options: RunOptions) -> Iterator[ChunkOutcome]:
        import distributed

        client = self._client
        court_data = client.scatter(court, broadcast=True, hash=False)
        position, futures = {}, []
        for i, chunk in enumerate(chunks):
            fut = client.submit(run_chunk, chunk, court_data, options, pure=False)
            position[fut.key] = i
            futures.append(fut)
        self._futures.update(futures)
        for fut in distributed.as_completed(futures):
            i = position[fut.key]
            self._futures.discard(fut)
            try:
                records, error = fut.result()
            except Exception as exc:  # KilledWorker, a lost connection, ...
                if client.status != "running":  # the scheduler is gone: no chunk can finish
                    raise ParallelError(f"lost the Dask scheduler at {self.scheduler} "
                                        f"({type(exc).__name__})") from None
                yield ChunkOutcome(i, chunks[i], [], error_message(exc))
                continue
            finally:
                fut.release()
            yield ChunkOutcome(i, chunks[i], records, error)

    def close(self, abort: bool = False) -> None:
        """Shut down; with ``abort``, first cancel the chunks not done and stop the workers."""
        if self._pool is not None:
            pool, self._pool = self._pool, None
            if abort:
                for fut in self._futures:
                    fut.cancel()
                for process in list((getattr(pool, "_processes", None) or {}).values()):
                    if process.is_alive():
                        process.terminate()
            pool.shutdown(wait=True, cancel_futures=True)
        if self._client is not None:
            client, self._client = self._client, None
            try:
                if abort and self._futures:
                    client.cancel(list(self._futures))
            finally:
                client.close()
        self._futures = set()

